// The modal analysis's access to the beam's internals (beam_access: the eigenproblem, its
// eigensolvers declared, the modes assembled from them).
#pragma once

#include "azimuth/detail/intrinsics.hpp"  // before Eigen: GCC 12's AVX-512 warnings off

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "azimuth/blade/hodges_beam/modal.hpp"

namespace azimuth::detail::beam {

struct beam_access {
  using beam_mode = blade::beam_mode;
  using hodges_beam = blade::hodges_beam;
  using cvec = Eigen::VectorXcd;

  /// Ritz (or exact) eigenpairs mu of A = (K + sigma M)^-1 M, largest |mu| first.
  struct eigenpairs {
    std::vector<std::complex<double>> mu;
    Eigen::MatrixXcd vectors;  ///< columns in the full (scaled) unknown space
  };

  /// Eigenvalues and eigenvectors of a dense real matrix (Eigen's EigenSolver; its own
  /// translation unit under separate compilation). Throws divergence_error naming `who`.
  static void dense_eigen(const matx& a, Eigen::VectorXcd& values, Eigen::MatrixXcd& vectors,
                          const char* who);

  static eigenpairs dense(const hodges_beam& beam, hodges_beam::workspace& ws, const sparse& m);

  static eigenpairs arnoldi(const hodges_beam& beam, hodges_beam::workspace& ws, const sparse& m,
                            int wanted);

  static std::vector<beam_mode> modes(const hodges_beam& beam, const hodges_beam::state& s,
                                      hodges_beam::workspace& ws, int count,
                                      blade::modal_method method) {
    require(count >= 1, "modes", "must be >= 1");
    const auto& sys = beam.sys_;
    const auto in = beam.input(beam.drive(s.load_factor));
    const int n = sys.size();
    ws.xd1_.setZero();
    sparse k = sys.pattern, m = sys.pattern;
    jacobian_coefficients ck, cm;
    for (auto& c : cm.c) c = {0.0, 1.0};
    beam.assemble(in, s.x, ws.xd1_, ws.r_, k.valuePtr(), ck, ws);
    beam.assemble(in, s.x, ws.xd1_, ws.r_, m.valuePtr(), cm, ws);
    // Shift-invert about sigma (0, or a small real shift when K is singular: a free rigid-body
    // motion); lambda = sigma - 1/mu for each eigenvalue mu of (K + sigma M)^-1 M.
    const double rate_ref = sys.velocity_ref / sys.length_ref;
    double sigma = 0;
    bool factored = false;
    for (int attempt = 0; attempt < 2 && !factored; ++attempt) {
      sigma = attempt == 0 ? 0.0 : 0.1 * rate_ref;
      ws.jac_ = k + sigma * m;
      ws.analyzed_ = false;
      factored = beam.factorize(ws);
      if (factored) {
        vecx probe = vecx::Ones(n);
        probe = ws.lu_->solve(probe);
        // A singular K (a free rigid motion: a lag hinge at the rotation axis) may factorize
        // with a round-off pivot: its solutions are then huge (1e21 in the scaled unknowns,
        // against 1e7 for the stiff hinged blade of case D), and the eigenvalues garbage.
        factored = probe.allFinite() && probe.cwiseAbs().maxCoeff() <= 1e12;
      }
    }
    if (!factored)
      throw divergence_error(
          "hodges_beam modes: the linearized system is singular (an "
          "under-constrained beam?)");
    int nd = 0;
    for (int j = 0; j < n; ++j) nd += sys.cclass[j] != col_algebraic;
    const bool use_dense = method == blade::modal_method::dense ||
                           (method == blade::modal_method::automatic && nd <= 240);
    const eigenpairs ep = use_dense ? dense(beam, ws, m) : arnoldi(beam, ws, m, count);
    ws.jac_ = sys.pattern;  // the workspace's own matrix and LU are rebuilt on next use
    ws.analyzed_ = false;
    if (ep.mu.empty())
      throw divergence_error("hodges_beam modes: the eigensolver found no eigenvalue (" +
                             std::to_string(nd) +
                             " differential unknowns); try method = \"dense\" or more elements");
    const double mu_max = std::abs(ep.mu.front());
    const double tol = 1e-6 * rate_ref;
    struct cand {
      std::complex<double> lambda;
      int index;
      bool rigid;
    };
    std::vector<cand> cands;
    for (int i = 0; i < static_cast<int>(ep.mu.size()); ++i) {
      if (!std::isfinite(std::abs(ep.mu[i])))
        throw divergence_error("hodges_beam modes: the eigensolver returned a non-finite value");
      if (std::abs(ep.mu[i]) <= 1e-12 * mu_max) continue;  // infinite eigenvalue
      const std::complex<double> lam = sigma - 1.0 / ep.mu[i];
      if (std::abs(lam) <= tol)
        cands.push_back({lam, i, true});  // zero: a free rigid motion
      else if (lam.imag() > tol || std::abs(lam.imag()) <= tol)
        cands.push_back({lam, i, false});  // one of each conjugate pair, and real ones
    }
    std::stable_sort(cands.begin(), cands.end(), [](const cand& x, const cand& y) {
      if (x.rigid != y.rigid) return x.rigid;
      const double fx = std::abs(x.lambda.imag()), fy = std::abs(y.lambda.imag());
      if (std::abs(fx - fy) > 1e-12 * std::abs(y.lambda)) return fx < fy;
      return std::abs(x.lambda) < std::abs(y.lambda);
    });
    std::vector<beam_mode> out;
    int elastic = 0;
    std::vector<cvec> rigid_shapes;
    for (const auto& c : cands) {
      if (!c.rigid && elastic >= count) break;
      beam_mode md;
      cvec full = ep.vectors.col(c.index);
      for (int j = 0; j < n; ++j) full[j] *= sys.col_ref[j];
      double bigu = 0, bigc = 0;
      std::complex<double> bu = 0, bc = 0;
      for (int i = 0; i < sys.node_count(); ++i) {
        const auto& nc = sys.nodes[i];
        Eigen::Matrix<std::complex<double>, 6, 1> sl = full.segment<6>(sys.node_offset(i));
        for (int q = 0; q < 6; ++q)
          if (nc.prescribed[q]) sl[q] = 0;
        const Eigen::Matrix<std::complex<double>, 6, 1> uc =
            nc.kin.cast<std::complex<double>>() * sl;
        md.displacement.push_back(uc.head<3>());
        md.rotation.push_back(uc.tail<3>());
        for (int q = 0; q < 3; ++q) {
          if (std::abs(uc[q]) > bigu) bigu = std::abs(uc[q]), bu = uc[q];
          if (std::abs(uc[3 + q]) > bigc) bigc = std::abs(uc[3 + q]), bc = uc[3 + q];
        }
      }
      const std::complex<double> big = bigu > 1e-6 * bigc * sys.length_ref ? bu : bc;
      if (std::abs(big) > 0)
        for (int i = 0; i < sys.node_count(); ++i) {
          md.displacement[i] /= big;
          md.rotation[i] /= big;
        }
      if (c.rigid) {
        // A rigid motion is a zero eigenvalue, often defective (a free rotation and its rate):
        // the eigensolver may return it more than once with one shape. Report it once.
        cvec shape(6 * sys.node_count());
        for (int i = 0; i < sys.node_count(); ++i) {
          shape.segment<3>(6 * i) = md.displacement[i] / sys.length_ref;
          shape.segment<3>(6 * i + 3) = md.rotation[i];
        }
        shape.normalize();
        bool seen = false;
        for (const auto& r : rigid_shapes) seen = seen || std::abs(r.dot(shape)) > 0.99;
        if (seen) continue;
        rigid_shapes.push_back(shape);
        md.kind = blade::mode_kind::rigid;
        md.eigenvalue = 0;
        md.frequency = 0;
        md.damping_ratio = 0;
      } else {
        md.kind = blade::mode_kind::elastic;
        md.eigenvalue = c.lambda;
        md.frequency = std::abs(c.lambda.imag()) > tol ? std::abs(c.lambda.imag()) : 0.0;
        md.damping_ratio = -c.lambda.real() / std::abs(c.lambda);
        ++elastic;
      }
      classify(beam, md);
      out.push_back(std::move(md));
    }
    if (elastic == 0 && out.empty())
      throw divergence_error("hodges_beam modes: no mode found among " +
                             std::to_string(ep.mu.size()) +
                             " eigenvalues (all infinite?); try method = \"dense\"");
    return out;
  }

  /// The kinetic-energy shares of flap, lag, torsion and axial motion of a mode and the largest
  /// one: per element, the mode's midpoint displacement and rotation in the element's section
  /// axes (1, 2, 3), weighted by the element's mass per length m (translations) and its
  /// rotary inertia i1, i2, i3 (rotations, the diagonal of the section mass matrix) times its
  /// length; flap = u3 and theta2, lag = u2 and theta3, torsion = theta1, axial = u1. A massless
  /// beam (statics only) leaves the shares equal.
  static void classify(const hodges_beam& beam, beam_mode& md) {
    const auto& sys = beam.sys_;
    std::array<double, 4> e{};
    for (int k = 0; k < sys.element_count(); ++k) {
      const auto& ed = sys.elements[k];
      const Eigen::Vector3cd u = 0.5 * (md.displacement[k] + md.displacement[k + 1]);
      const Eigen::Vector3cd th = 0.5 * (md.rotation[k] + md.rotation[k + 1]);
      const Eigen::Vector3cd ul = ed.cab.transpose().cast<std::complex<double>>() * u;
      const Eigen::Vector3cd tl = ed.cab.transpose().cast<std::complex<double>>() * th;
      const double m = ed.mass(0, 0) * ed.length;
      const auto in = [&](int q) { return ed.mass(3 + q, 3 + q) * ed.length; };
      e[0] += m * std::norm(ul[2]) + in(1) * std::norm(tl[1]);  // flap
      e[1] += m * std::norm(ul[1]) + in(2) * std::norm(tl[2]);  // lag
      e[2] += in(0) * std::norm(tl[0]);                         // torsion
      e[3] += m * std::norm(ul[0]);                             // axial
    }
    const double total = e[0] + e[1] + e[2] + e[3];
    int best = 0;
    for (int q = 0; q < 4; ++q) {
      md.energy_share[q] = total > 0 ? e[q] / total : 0.25;
      if (md.energy_share[q] > md.energy_share[best]) best = q;
    }
    md.dominant = static_cast<blade::mode_direction>(best);
  }
};

}  // namespace azimuth::detail::beam

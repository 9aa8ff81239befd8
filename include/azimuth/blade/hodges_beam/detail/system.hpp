// Global layout, sparsity pattern and assembly of the beam's residual and Jacobians.
#pragma once

#include "azimuth/detail/intrinsics.hpp"  // before Eigen: GCC 12's AVX-512 warnings off

#include <Eigen/SparseCore>
#include <algorithm>
#include <array>
#include <vector>

#include "azimuth/blade/hodges_beam/detail/kernels.hpp"
#include "azimuth/blade/hodges_beam/detail/reference_line.hpp"
#include "azimuth/detail/config.hpp"

namespace azimuth::detail::beam {

using sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

/// Kind of each unknown (its unit, for scaling and convergence) and of each column (for the
/// time scheme: free kinematic slot, velocity, algebraic).
enum class unknown : unsigned char {
  displacement,
  rotation,
  velocity,
  angular_velocity,
  force,
  moment
};
enum column_class : int { col_slot = 0, col_velocity = 1, col_algebraic = 2 };

/// Coefficients a_x, a_v by column class: J = a_x dR/dx + a_v dR/dx_dot.
struct jacobian_coefficients {
  std::array<std::array<double, 2>, 3> c{{{1, 0}, {1, 0}, {1, 0}}};
};

/// Time-dependent inputs of one residual evaluation.
struct eval_input {
  vec3 omega = vec3::Zero(), omega_dot = vec3::Zero(), gravity = vec3::Zero();
  double load_factor = 1;  ///< factor on the model's own loads
  std::array<double, 6> root_value{}, root_rate{}, tip_value{}, tip_rate{};
  const std::vector<element_loads>* extra = nullptr;  ///< extra dead loads per element
};

/// Scratch of one assembly (sized once, reused).
struct assembly_scratch {
  std::vector<node_values> nv;
  std::vector<vec3> u_dot, c_dot;
  std::vector<vec6> ext;
  element_eval ee;
  node_eval ne;
  void resize(int nodes) {
    nv.resize(nodes);
    u_dot.resize(nodes);
    c_dot.resize(nodes);
    ext.resize(nodes);
  }
};

/// The beam as a discrete system (immutable).
class beam_system {
 public:
  reference_line line;
  std::vector<element_data> elements;
  std::vector<node_condition> nodes;  ///< one per node (interior ones are identity)
  /// Lumped mass of each node: half of each adjacent element's, (L/2) diag(C0) mu diag(C0)^T
  /// (rotating-frame axes of the undeformed beam, about the node).
  std::vector<mat6> node_mass;
  std::vector<unsigned char> node_has_mass;
  std::vector<element_loads> loads;   ///< the model's distributed loads, lumped (factor 1)
  std::vector<node_loads> point;      ///< the model's point loads per node (factor 1)
  vecx row_ref, col_ref;              ///< scales of residual rows and unknowns
  std::vector<unknown> kind;          ///< unit of each unknown
  std::vector<unsigned char> cclass;  ///< column class of each unknown
  double length_ref = 1, force_ref = 1, velocity_ref = 1;
  sparse pattern;  ///< the Jacobian's structure (values zero)
  std::vector<std::array<int, 18 * 30>> element_pos;
  std::vector<std::array<int, 12 * 12>> node_pos;

  int element_count() const { return static_cast<int>(elements.size()); }
  int node_count() const { return static_cast<int>(nodes.size()); }
  int size() const { return 18 * element_count() + 12; }
  static int node_offset(int i) { return 18 * i; }
  static int element_offset(int e) { return 18 * e + 12; }

  /// Prescribed values and rates of node i (zero for interior nodes).
  const std::array<double, 6>* values(const eval_input& in, int i) const {
    if (i == 0) return &in.root_value;
    if (i == node_count() - 1) return &in.tip_value;
    return nullptr;
  }
  const std::array<double, 6>* rates(const eval_input& in, int i) const {
    if (i == 0) return &in.root_rate;
    if (i == node_count() - 1) return &in.tip_rate;
    return nullptr;
  }

  /// Physical values of node i and its slot rates mapped to (u_dot, c_dot).
  void node_state(const eval_input& in, int i, const vecx& x, const vecx& xd, node_values& nv,
                  vec3& u_dot, vec3& c_dot) const {
    const int o = node_offset(i);
    const node_condition& nc = nodes[i];
    const vec6 s = x.segment<6>(o), sd = xd.segment<6>(o);
    vec6 uc, ucd;
    if (nc.interior) {
      uc = s;
      ucd = sd;
    } else {
      uc = nc.kin * s;
      ucd = nc.kin * sd;
      const auto* v = values(in, i);
      const auto* vr = rates(in, i);
      vec6 pv, pr;
      for (int k = 0; k < 6; ++k) {
        pv[k] = (*v)[k];
        pr[k] = (*vr)[k];
      }
      uc += nc.fixed * pv;
      ucd += nc.fixed * pr;
    }
    nv.u = uc.head<3>();
    nv.c = uc.tail<3>();
    nv.v = x.segment<3>(o + 6);
    nv.w = x.segment<3>(o + 9);
    nv.v_dot = xd.segment<3>(o + 6);
    nv.w_dot = xd.segment<3>(o + 9);
    u_dot = ucd.head<3>();
    c_dot = ucd.tail<3>();
  }

  /// Physical (u, c) of node i.
  void node_uc(const eval_input& in, int i, const vecx& x, vec3& u, vec3& c) const {
    node_values nv;
    vec3 a, b;
    node_state(in, i, x, x, nv, a, b);
    u = nv.u;
    c = nv.c;
  }

  /// Dead loads of element e at this evaluation (model loads times the factor plus extra).
  element_loads element_load(const eval_input& in, int e) const {
    element_loads ld = loads[e];
    const double f = in.load_factor;
    ld.f1 *= f, ld.m1 *= f, ld.f2 *= f, ld.m2 *= f;
    ld.ff1 *= f, ld.mf1 *= f, ld.ff2 *= f, ld.mf2 *= f;
    if (in.extra) {
      const auto& x = (*in.extra)[e];
      ld.f1 += x.f1, ld.m1 += x.m1, ld.f2 += x.f2, ld.m2 += x.m2;
    }
    return ld;
  }
  node_loads node_load(const eval_input& in, int i) const {
    node_loads ld = point[i];
    ld.f *= in.load_factor, ld.m *= in.load_factor;
    ld.ff *= in.load_factor, ld.mf *= in.load_factor;
    return ld;
  }

  /// Residual r(x, xd) and, when `values` is given, the Jacobian values a_x K + a_v M in the
  /// pattern's order, each multiplied by `value_scale` (if not null). `initial_rates`: the
  /// kinematic rows are replaced by the consistent-initial-rate rows (docs/theory_beam.md §6).
  void assemble(const eval_input& in, const vecx& x, const vecx& xd, vecx& r, double* values,
                const jacobian_coefficients& cf, assembly_scratch& sc,
                const double* value_scale = nullptr, bool initial_rates = false) const;

  /// Kinetic and strain energy of a state.
  double kinetic_energy(const eval_input& in, const vecx& x) const {
    double t = 0;
    node_values a;
    vec3 d1, d2;
    for (int i = 0; i < node_count(); ++i) {
      if (!node_has_mass[i]) continue;
      node_state(in, i, x, x, a, d1, d2);
      t += node_kinetic_energy(node_mass[i], a);
    }
    return t;
  }
  double strain_energy(const vecx& x) const {
    double u = 0;
    for (int e = 0; e < element_count(); ++e) {
      const int o = element_offset(e);
      u += element_strain_energy(elements[e], x.segment<3>(o), x.segment<3>(o + 3));
    }
    return u;
  }

  /// Power of the external forces (loads, gravity and support reactions) on the inertial
  /// velocities of the nodes: sum of F . V + M . Omega [W].
  double external_power(const eval_input& in, const vecx& x, assembly_scratch& sc) const {
    double pw = 0;
    node_values nv;
    vec3 d1, d2;
    sc.resize(node_count());
    auto& ext = sc.ext;
    for (auto& v : ext) v.setZero();
    for (int e = 0; e < element_count(); ++e) {
      node_values a, b;
      node_state(in, e, x, x, a, d1, d2);
      node_state(in, e + 1, x, x, b, d1, d2);
      const auto mt = wm::match(b.c, a.c);
      const mat3 rot = wm::rotation(0.5 * (a.c + mt.c));
      const element_loads ld = element_load(in, e);
      ext[e].head<3>() += ld.f1 + rot * ld.ff1;
      ext[e].tail<3>() += ld.m1 + rot * ld.mf1;
      ext[e + 1].head<3>() += ld.f2 + rot * ld.ff2;
      ext[e + 1].tail<3>() += ld.m2 + rot * ld.mf2;
    }
    for (int i = 0; i < node_count(); ++i) {
      node_state(in, i, x, x, nv, d1, d2);
      const node_loads ld = node_load(in, i);
      const mat3 rot = wm::rotation(nv.c);
      vec6 f;
      f << ld.f + rot * ld.ff, ld.m + rot * ld.mf;
      f += nodes[i].reaction * x.segment<6>(node_offset(i));
      f += ext[i];
      if (node_has_mass[i] && !in.gravity.isZero(0)) {  // the weight of the lumped mass
        vec6 gb;
        gb << rot.transpose() * in.gravity, vec3::Zero();
        const vec6 fb = node_mass[i] * gb;
        f.head<3>() += rot * fb.head<3>();
        f.tail<3>() += rot * fb.tail<3>();
      }
      pw += f.head<3>().dot(nv.v) + f.tail<3>().dot(nv.w);
    }
    return pw;
  }

  /// Lumps the elements' mass matrices at the nodes.
  void build_masses() {
    node_mass.assign(node_count(), mat6::Zero());
    for (int e = 0; e < element_count(); ++e) {
      const auto& ed = elements[e];
      mat6 b = mat6::Zero();
      b.topLeftCorner<3, 3>() = ed.cab;
      b.bottomRightCorner<3, 3>() = ed.cab;
      const mat6 me = 0.5 * ed.length * b * ed.mass * b.transpose();
      node_mass[e] += me;
      node_mass[e + 1] += me;
    }
    node_has_mass.assign(node_count(), 0);
    for (int i = 0; i < node_count(); ++i) node_has_mass[i] = !node_mass[i].isZero(0);
  }

  /// Builds the sparsity pattern, position tables and the unknowns' kinds.
  void build_structure() {
    const int n = size();
    std::vector<Eigen::Triplet<double, int>> t;
    const int n_el = element_count();
    auto erow = [&](int e, int lr) {
      return lr < 6    ? element_offset(e) + lr
             : lr < 12 ? node_offset(e) + lr - 6
                       : node_offset(e + 1) + lr - 12;
    };
    auto ecol = [&](int e, int lc) {
      return lc < 12   ? node_offset(e) + lc
             : lc < 24 ? node_offset(e + 1) + lc - 12
                       : element_offset(e) + lc - 24;
    };
    for (int e = 0; e < n_el; ++e)
      for (int lr = 0; lr < 18; ++lr)
        for (int lc = 0; lc < 30; ++lc) t.emplace_back(erow(e, lr), ecol(e, lc), 0.0);
    for (int i = 0; i < node_count(); ++i)
      for (int lr = 0; lr < 12; ++lr)
        for (int lc = 0; lc < 12; ++lc)
          t.emplace_back(node_offset(i) + lr, node_offset(i) + lc, 0.0);
    pattern.resize(n, n);
    pattern.setFromTriplets(t.begin(), t.end());
    pattern.makeCompressed();
    auto find = [&](int row, int col) {
      const int* inner = pattern.innerIndexPtr();
      const int b = pattern.outerIndexPtr()[col], en = pattern.outerIndexPtr()[col + 1];
      return static_cast<int>(std::lower_bound(inner + b, inner + en, row) - inner);
    };
    element_pos.resize(n_el);
    for (int e = 0; e < n_el; ++e)
      for (int lr = 0; lr < 18; ++lr)
        for (int lc = 0; lc < 30; ++lc)
          element_pos[e][lr * 30 + lc] = find(erow(e, lr), ecol(e, lc));
    node_pos.resize(node_count());
    for (int i = 0; i < node_count(); ++i)
      for (int lr = 0; lr < 12; ++lr)
        for (int lc = 0; lc < 12; ++lc)
          node_pos[i][lr * 12 + lc] = find(node_offset(i) + lr, node_offset(i) + lc);
    kind.assign(n, unknown::displacement);
    cclass.assign(n, col_slot);
    for (int i = 0; i < node_count(); ++i) {
      const int o = node_offset(i);
      for (int k = 0; k < 6; ++k) {
        const bool p = nodes[i].prescribed[k];
        kind[o + k] = k < 3 ? (p ? unknown::force : unknown::displacement)
                            : (p ? unknown::moment : unknown::rotation);
        cclass[o + k] = p ? col_algebraic : col_slot;
      }
      for (int k = 0; k < 3; ++k) {
        kind[o + 6 + k] = unknown::velocity;
        kind[o + 9 + k] = unknown::angular_velocity;
        cclass[o + 6 + k] = col_velocity;
        cclass[o + 9 + k] = col_velocity;
      }
    }
    for (int e = 0; e < n_el; ++e) {
      const int o = element_offset(e);
      for (int k = 0; k < 3; ++k) {
        kind[o + k] = unknown::force;
        kind[o + 3 + k] = unknown::moment;
        cclass[o + k] = col_algebraic;
        cclass[o + 3 + k] = col_algebraic;
      }
    }
  }

  /// Reference magnitudes of unknowns and residual rows from the model (length, bending
  /// stiffness, mass, rotation speed): scale of the linear solve and of the convergence test.
  void build_scales(double omega_norm) {
    length_ref = line.length;
    double ei = 0, m = 0;
    for (const auto& ed : elements) {
      for (int k = 3; k < 6; ++k)
        if (ed.compliance(k, k) > 0) ei = std::max(ei, 1.0 / ed.compliance(k, k));
      m = std::max(m, ed.mass(0, 0));
    }
    if (!(ei > 0)) ei = 1;
    force_ref = ei / (length_ref * length_ref);
    double rate = 0;
    if (m > 0) rate = std::sqrt(ei / (m * std::pow(length_ref, 4)));
    rate = std::max(rate, omega_norm);
    if (!(rate > 0)) rate = 1;
    velocity_ref = length_ref * rate;
    const int n = size();
    col_ref.resize(n);
    row_ref.resize(n);
    auto ref = [&](unknown u) {
      switch (u) {
        case unknown::displacement:
          return length_ref;
        case unknown::rotation:
          return 1.0;
        case unknown::velocity:
          return velocity_ref;
        case unknown::angular_velocity:
          return velocity_ref / length_ref;
        case unknown::force:
          return force_ref;
        case unknown::moment:
          return force_ref * length_ref;
      }
      return 1.0;
    };
    for (int j = 0; j < n; ++j) col_ref[j] = ref(kind[j]);
    for (int i = 0; i < node_count(); ++i) {
      const int o = node_offset(i);
      for (int k = 0; k < 3; ++k) {
        row_ref[o + k] = force_ref;
        row_ref[o + 3 + k] = force_ref * length_ref;
        row_ref[o + 6 + k] = velocity_ref;
        row_ref[o + 9 + k] = velocity_ref / length_ref;
      }
    }
    for (int e = 0; e < element_count(); ++e) {
      const int o = element_offset(e);
      for (int k = 0; k < 3; ++k) {
        row_ref[o + k] = length_ref;
        row_ref[o + 3 + k] = 1.0;
      }
    }
  }
};

}  // namespace azimuth::detail::beam

#if !defined(AZIMUTH_BEAM_SEPARATE_COMPILATION)
#include "azimuth/blade/hodges_beam/detail/system.hxx"
#endif

// Loads of every station of a snapshot: one wake evaluation over all stations, strip theory,
// and the relaxed fixed point on Gamma for circulation-coupled wakes (shared by rotor_solver and
// drivers that move lifting lines themselves, e.g. a fixed wing).
#pragma once

#include "azimuth/detail/intrinsics.hpp"  // before Eigen: GCC 12's AVX-512 warnings off

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "azimuth/aero/blade_element.hpp"
#include "azimuth/airfoil/concepts.hpp"
#include "azimuth/core/error.hpp"
#include "azimuth/core/stage_types.hpp"
#include "azimuth/wake/concepts.hpp"

namespace azimuth {

/// How the circulation of a circulation-coupled wake is solved.
enum class coupling_method {
  /// Newton's method with the wake's influence matrix (wake::linear_bound_wake) where the wake
  /// offers it, else the relaxed fixed point.
  automatic,
  fixed_point,  ///< relaxed fixed point Gamma <- Gamma + relaxation (G(Gamma) - Gamma)
};

/// Settings of the circulation solve (circulation-coupled wakes).
struct coupling_settings {
  int iterations = 30;      ///< max iterations (fixed point or Newton)
  double tolerance = 1e-6;  ///< on max |Gamma - G(Gamma)| / max |G(Gamma)|
  double relaxation = 0.5;  ///< under-relaxation of Gamma in the fixed point, in (0, 1]
  coupling_method method = coupling_method::automatic;  ///< Newton where available

  /// Throws parameter_error naming `<prefix>.<member>`.
  void validate(const std::string& prefix = "coupling_settings") const {
    require(iterations >= 2 && iterations <= 100000, prefix + ".iterations",
            "must be in [2, 100000] (one evaluation and at least one correction of the "
            "circulation), got ",
            iterations);
    require_positive(tolerance, prefix + ".tolerance");
    require(relaxation > 0 && relaxation <= 1, prefix + ".relaxation", "must be in (0, 1], got ",
            relaxation);
  }
};

/// How the circulation fixed point went (zero for wakes that are not circulation-coupled).
struct coupling_report {
  long evaluations = 0;     ///< load evaluations (Runge-Kutta stages, snapshots)
  long iterations = 0;      ///< fixed-point iterations summed over those evaluations
  int max_iterations = 0;   ///< most iterations one evaluation needed
  double max_residual = 0;  ///< largest final max |dGamma| / max |Gamma| of an evaluation
  long unconverged = 0;     ///< evaluations that hit coupling_settings::iterations

  /// Adds one evaluation that took `iter` iterations and ended at relative residual `residual`
  /// (unconverged when above `tolerance`).
  void add(int iter, double residual, double tolerance) {
    ++evaluations;
    iterations += iter;
    max_iterations = std::max(max_iterations, iter);
    max_residual = std::max(max_residual, residual);
    if (residual > tolerance) ++unconverged;
  }
};

/// Scratch of `evaluate_section_loads` (reused, no allocation once sized).
struct section_loads_workspace {
  std::vector<vec3> points, induced, free, bound;
  matx influence, jacobian;  ///< Newton: the wake's influence matrix, I - dG/dGamma
  vecx offset, gamma, residual, step, w;
  std::vector<section_load> trial;
};

namespace detail {
/// Newton solve of Gamma = G(Gamma) for a wake whose bound velocity is b + A Gamma: G is the
/// strip theory's Kutta-Joukowski circulation at the induced velocity free + b + A Gamma; the
/// Jacobian I - D A uses the sections' dGamma/du by central differences; each step is halved
/// until the largest residual decreases (at most 8 times: stall makes G strongly nonlinear).
template <class Wake, class LoadAt>
void solve_circulation_newton(const Wake& wake, const typename Wake::state& wst,
                              typename Wake::workspace& wws, rotor_snapshot& s,
                              const coupling_settings& cs, coupling_report& report,
                              section_loads_workspace& ws, LoadAt&& load_at) {
  const std::size_t m = ws.points.size();
  const auto mi = static_cast<Eigen::Index>(m);
  const std::span<const vec3> pts(ws.points);
  wake.bound_influence(wst, wws, s, pts, ws.influence, ws.offset);
  std::vector<const section_pose*> pose(m);
  std::vector<section_load*> load(m);
  ws.gamma.resize(mi);
  {
    std::size_t j = 0;
    for (auto& b : s.blades)
      for (std::size_t i = 0; i < b.poses.size(); ++i, ++j) {
        pose[j] = &b.poses[i];
        load[j] = &b.loads[i];
        ws.gamma[static_cast<Eigen::Index>(j)] = b.loads[i].gamma;
      }
  }
  ws.trial.resize(m);
  ws.residual.resize(mi);
  // G at ws.gamma into ws.trial / ws.induced, residual Gamma - G; returns max |residual| and
  // sets scale = max |G|
  auto evaluate = [&](double& scale) {
    ws.w = ws.offset + ws.influence * ws.gamma;
    double worst = 0;
    scale = 0;
    for (std::size_t j = 0; j < m; ++j) {
      const auto r = static_cast<Eigen::Index>(3 * j);
      ws.induced[j] = ws.free[j] + vec3(ws.w[r], ws.w[r + 1], ws.w[r + 2]);
      ws.trial[j] = load_at(*pose[j], ws.induced[j]);
      const double res = ws.gamma[static_cast<Eigen::Index>(j)] - ws.trial[j].gamma;
      ws.residual[static_cast<Eigen::Index>(j)] = res;
      scale = std::max(scale, std::abs(ws.trial[j].gamma));
      worst = std::max(worst, std::abs(res));
    }
    return worst;
  };
  int iterations = 1;
  double scale = 0;
  double worst = evaluate(scale);
  while (worst > cs.tolerance * scale && iterations < cs.iterations) {
    // Jacobian of the residual Gamma - G(Gamma): I - D A, D_j = dG_j / du_j (1 x 3)
    ws.jacobian.setIdentity(mi, mi);
    for (std::size_t j = 0; j < m; ++j) {
      const double h =
          1e-6 * std::max(1.0, (s.freestream + ws.induced[j] - pose[j]->velocity).norm());
      const auto r = static_cast<Eigen::Index>(3 * j);
      for (int c = 0; c < 3; ++c) {
        vec3 e = vec3::Zero();
        e[c] = h;
        const double d = (load_at(*pose[j], ws.induced[j] + e).gamma -
                          load_at(*pose[j], ws.induced[j] - e).gamma) /
                         (2 * h);
        if (d != 0) ws.jacobian.row(static_cast<Eigen::Index>(j)) -= d * ws.influence.row(r + c);
      }
    }
    ws.step = ws.jacobian.partialPivLu().solve(-ws.residual);
    if (!ws.step.allFinite())
      throw divergence_error(
          "circulation solve: the Newton step is not finite (singular "
          "Jacobian) at t = " +
          azimuth::detail::fmt(s.time) + " s");
    // backtracking: halve the step until the largest residual decreases
    double lambda = 1;
    for (int halving = 0;; ++halving) {
      ws.gamma += lambda * ws.step;
      double trial_scale = 0;
      const double trial = evaluate(trial_scale);
      ++iterations;
      if (trial < worst || halving == 8 || iterations >= cs.iterations) {
        worst = trial;
        scale = trial_scale;
        break;
      }
      ws.gamma -= lambda * ws.step;
      lambda *= 0.5;
    }
  }
  for (std::size_t j = 0; j < m; ++j) {
    *load[j] = ws.trial[j];
    load[j]->induced = ws.induced[j];
  }
  report.add(iterations, scale > 0 ? worst / scale : 0.0, cs.tolerance);
}
}  // namespace detail

/// Fills s.blades[k].loads for the poses in s (air density s.density, free stream s.freestream,
/// hub frame H) with the wake in state `wst` (scratch `wws`): one wake evaluation over all
/// stations, then the strip aerodynamics.
/// Circulation-coupled wakes: one `free_velocity` call, then `bound_velocity` and the strip loads
/// iterated to the relaxed fixed point on Gamma, starting from the Gamma in s (the first
/// iterate is not relaxed). Each load's `induced` is the velocity it was computed with.
template <wake::wake_model Wake, airfoil::section_airfoil_model Airfoil>
void evaluate_section_loads(const Wake& wake, const typename Wake::state& wst,
                            typename Wake::workspace& wws, rotor_snapshot& s,
                            const Airfoil& airfoil, double speed_of_sound,
                            const aero::blade_element_options& aero_opt,
                            const coupling_settings& cs, coupling_report& report,
                            section_loads_workspace& ws) {
  std::size_t m = 0;
  for (const auto& b : s.blades) m += b.poses.size();
  ws.points.resize(m);
  ws.induced.resize(m);
  m = 0;
  for (auto& b : s.blades) {
    b.loads.resize(b.poses.size());
    for (const auto& p : b.poses) ws.points[m++] = p.position;
  }
  const std::span<const vec3> pts(ws.points);
  auto load_at = [&](const section_pose& pose, const vec3& induced) {
    section_load l = aero::section_loads(pose, s.freestream + induced, s.density, speed_of_sound,
                                         airfoil, aero_opt);
    l.induced = induced;
    return l;
  };
  if constexpr (!Wake::circulation_coupled) {
    wake.induced_velocity(wst, wws, s, pts, std::span<vec3>(ws.induced));
    std::size_t j = 0;
    for (auto& b : s.blades)
      for (std::size_t i = 0; i < b.poses.size(); ++i, ++j)
        b.loads[i] = load_at(b.poses[i], ws.induced[j]);
  } else {
    static_assert(wake::circulation_coupled_wake<Wake>,
                  "a circulation-coupled wake must offer free_velocity and bound_velocity");
    ws.free.resize(m);
    ws.bound.resize(m);
    wake.free_velocity(wst, wws, s, pts, std::span<vec3>(ws.free));
    if constexpr (wake::linear_bound_wake<Wake>) {
      if (cs.method == coupling_method::automatic) {
        detail::solve_circulation_newton(wake, wst, wws, s, cs, report, ws, load_at);
        return;
      }
    }
    int iterations = 0;
    double residual = 0;
    for (int it = 0; it < cs.iterations; ++it) {
      iterations = it + 1;
      wake.bound_velocity(wst, wws, s, pts, std::span<vec3>(ws.bound));
      double change = 0, scale = 0;
      std::size_t j = 0;
      for (auto& b : s.blades)
        for (std::size_t i = 0; i < b.poses.size(); ++i, ++j) {
          const double old = b.loads[i].gamma;
          section_load l = load_at(b.poses[i], ws.free[j] + ws.bound[j]);
          if (it > 0) l.gamma = old + cs.relaxation * (l.gamma - old);
          change = std::max(change, std::abs(l.gamma - old));
          scale = std::max(scale, std::abs(l.gamma));
          b.loads[i] = l;
        }
      residual = scale > 0 ? change / scale : 0.0;
      if (change <= cs.tolerance * scale) break;
    }
    report.add(iterations, residual, cs.tolerance);
  }
}

}  // namespace azimuth

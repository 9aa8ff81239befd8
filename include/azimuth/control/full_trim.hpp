// Full trim: collective and both cyclics to thrust, flapping or hub-moment targets by a Newton
// iteration on the periodic solution (finite-difference Jacobian, Broyden updates between stalls).
#pragma once

#include "azimuth/detail/intrinsics.hpp"  // before Eigen: GCC 12's AVX-512 warnings off

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "azimuth/analysis/revolution.hpp"
#include "azimuth/control/controls.hpp"
#include "azimuth/control/trim.hpp"
#include "azimuth/core/error.hpp"
#include "azimuth/geometry/planform.hpp"

namespace azimuth {

/// What the full trim drives the controls to.
enum class trim_target {
  none,                   ///< fly the given controls; run to the periodic state only
  thrust,                 ///< collective to CT (or CT/sigma)
  thrust_and_flapping,    ///< collective, A1, B1 to CT and the first-harmonic flapping a1, b1
  thrust_and_hub_moments  ///< collective, A1, B1 to CT and the mean hub roll and pitch moments
};

/// Names of the trim targets as spelled in case files and on command lines.
inline constexpr std::array<std::pair<trim_target, std::string_view>, 4> trim_target_names{{
    {trim_target::none, "none"},
    {trim_target::thrust, "thrust"},
    {trim_target::thrust_and_flapping, "thrust_and_flapping"},
    {trim_target::thrust_and_hub_moments, "thrust_and_hub_moments"},
}};

/// The name of a target.
inline std::string_view to_string(trim_target t) {
  for (const auto& [k, n] : trim_target_names)
    if (k == t) return n;
  return "?";
}
/// The target of that name, or empty.
inline std::optional<trim_target> parse_trim_target(std::string_view name) {
  for (const auto& [k, n] : trim_target_names)
    if (n == name) return k;
  return std::nullopt;
}
/// Number of controls a target moves: 0 (none), 1 (collective) or 3 (collective, A1, B1).
inline int trim_control_count(trim_target t) {
  return t == trim_target::none ? 0 : t == trim_target::thrust ? 1 : 3;
}

/// Options of `full_trim`.
struct full_trim_options {
  trim_target target = trim_target::none;
  std::optional<double> ct_over_sigma;  ///< thrust target CT/sigma (sigma of the planform)
  std::optional<double> ct;             ///< or the thrust target as CT (exactly one of the two)
  double a1 = 0;      ///< thrust_and_flapping: longitudinal flapping a1 [rad] (Harris convention)
  double b1 = 0;      ///< thrust_and_flapping: lateral flapping b1 [rad]
  double hub_mx = 0;  ///< thrust_and_hub_moments: mean hub moment about x_H (roll) [N m]
  double hub_my = 0;  ///< thrust_and_hub_moments: mean hub moment about y_H (pitch) [N m]
  /// Each periodic solve at fixed controls: run_to_periodic with these options (max_revolutions
  /// is per solve; its target_ct_over_sigma must be empty: the thrust is trimmed here).
  trim_options periodic{};
  int max_iterations = 15;                        ///< Newton updates of the controls
  double ct_tolerance = 2e-5;                     ///< on |CT/sigma - target| [-]
  double flapping_tolerance = deg_to_rad(0.005);  ///< on |a1 - target|, |b1 - target| [rad]
  /// On |CM/sigma - target| of the hub roll and pitch moments, CM = M / (rho pi R^3 (Omega R)^2).
  double moment_tolerance = 2e-5;
  double perturbation = deg_to_rad(0.2);  ///< finite-difference step of each control [rad]
  double max_step = deg_to_rad(3.0);      ///< bound on a Newton update of any control [rad]
  /// A Newton step that does not bring the residual norm below stall_ratio times the previous
  /// one is a stall: the Jacobian is then recomputed by finite differences (otherwise it is
  /// updated by Broyden's rank-one formula, at no cost).
  double stall_ratio = 0.5;

  /// Throws parameter_error naming the member ("trim.<member>").
  void validate() const {
    if (target != trim_target::none) {
      require(ct_over_sigma.has_value() != ct.has_value(), "trim.ct_over_sigma",
              "a thrust target needs exactly one of ct_over_sigma and ct");
      if (ct_over_sigma) require_finite(*ct_over_sigma, "trim.ct_over_sigma");
      if (ct) require_finite(*ct, "trim.ct");
    }
    require_finite(a1, "trim.a1");
    require_finite(b1, "trim.b1");
    require_finite(hub_mx, "trim.hub_mx");
    require_finite(hub_my, "trim.hub_my");
    require(!periodic.target_ct_over_sigma, "trim.periodic.target_ct_over_sigma",
            "must be empty: full_trim trims the thrust itself");
    require(max_iterations >= 0, "trim.max_iterations", "must be >= 0");
    require_positive(ct_tolerance, "trim.ct_tolerance");
    require_positive(flapping_tolerance, "trim.flapping_tolerance");
    require_positive(moment_tolerance, "trim.moment_tolerance");
    require_positive(perturbation, "trim.perturbation");
    require_positive(max_step, "trim.max_step");
    require(stall_ratio > 0 && stall_ratio < 1, "trim.stall_ratio",
            "must be in (0, 1), got " + azimuth::detail::fmt(stall_ratio));
  }
};

/// What `full_trim` reports after each revolution (to its on_revolution callback).
struct trim_revolution {
  const analysis::revolution_summary& summary;  ///< `revolution` counts over the whole trim
  const controls& control;                      ///< controls flown in that revolution
  int solve = 0;                                ///< periodic solve (1-based)
  int iteration = 0;        ///< Newton iteration the solve belongs to (0: the initial solve)
  int jacobian_column = 0;  ///< j > 0: the solve perturbs control j for the Jacobian
  bool periodic = false;    ///< this revolution ends a periodic solve that converged
  bool converged = false;   ///< ... and the trim converged with it (the run stops here)
};

/// Result of `full_trim`.
struct full_trim_result {
  analysis::revolution_summary last;  ///< the last revolution
  controls control;                   ///< controls flown in the last revolution
  int iterations = 0;                 ///< Newton updates of the controls
  int jacobians = 0;                  ///< finite-difference Jacobians computed
  int periodic_solves = 0;            ///< periodic solves (each run_to_periodic call)
  int revolutions = 0;                ///< revolutions over the whole trim
  bool periodic = false;              ///< the last periodic solve converged
  bool trimmed = false;               ///< every target within its tolerance (true for none)
  bool converged = false;             ///< periodic and trimmed
  /// Residuals of the last solve in units of their tolerances (|r_i| <= 1 is trimmed): thrust,
  /// then a1 and b1 or the hub roll and pitch moments.
  std::vector<double> residual;
};

/// What a full trim leaves behind for a run that resumes it (restart files): the revolutions
/// run so far (the count continues), the last revolution (so the resumed periodic solve can judge
/// its first revolution), and the Jacobian of the targets with respect to the controls (so the
/// resumed trim does not recompute it). Filled by `full_trim`; given back to continue.
struct trim_memory {
  int revolutions = 0;                               ///< revolutions run over all trims
  std::optional<analysis::revolution_summary> last;  ///< the last revolution, if any
  Eigen::MatrixXd jacobian;  ///< d residual / d controls of the last trim (empty: none)
};

/// Saves or restores a trim_memory (core/archive.hpp).
template <class Ar>
void serialize(Ar& ar, trim_memory& m) {
  ar("revolutions", m.revolutions);
  ar("last", m.last);
  ar("jacobian", m.jacobian);
}

namespace detail {

// The target residuals of a revolution, scaled by their tolerances.
inline Eigen::VectorXd trim_residual(const full_trim_options& o,
                                     const analysis::revolution_summary& s, double sigma,
                                     double moment_scale) {
  const int n = trim_control_count(o.target);
  Eigen::VectorXd r(n);
  if (n == 0) return r;
  const double target_cts = o.ct_over_sigma ? *o.ct_over_sigma : *o.ct / sigma;
  r(0) = (s.ct_over_sigma - target_cts) / o.ct_tolerance;
  if (o.target == trim_target::thrust_and_flapping) {
    r(1) = (s.flap().a1 - o.a1) / o.flapping_tolerance;
    r(2) = (s.flap().b1 - o.b1) / o.flapping_tolerance;
  } else if (o.target == trim_target::thrust_and_hub_moments) {
    r(1) = (s.hub_moment.x() - o.hub_mx) / moment_scale / o.moment_tolerance;
    r(2) = (s.hub_moment.y() - o.hub_my) / moment_scale / o.moment_tolerance;
  }
  return r;
}

inline Eigen::VectorXd control_vector(const controls& c, int n) {
  Eigen::VectorXd u(n);
  const double all[3] = {c.collective, c.a1_cyclic, c.b1_cyclic};
  for (int i = 0; i < n; ++i) u(i) = all[i];
  return u;
}

inline controls with_controls(controls c, const Eigen::VectorXd& u) {
  if (u.size() > 0) c.collective = u(0);
  if (u.size() > 2) {
    c.a1_cyclic = u(1);
    c.b1_cyclic = u(2);
  }
  return c;
}

// The Newton update -J^-1 r; parameter_error when a target does not respond to the controls
// (even a step of max_step would not move it by one tolerance) or two targets respond alike.
inline Eigen::VectorXd newton_step(const Eigen::MatrixXd& jac, const Eigen::VectorXd& r,
                                   const full_trim_options& opt) {
  const auto n = jac.rows();
  static constexpr const char* names[3] = {"the thrust", "the first target after the thrust",
                                           "the second target after the thrust"};
  auto fail = [&](const std::string& why) {
    throw parameter_error("trim.target",
                          "'" + std::string(to_string(opt.target)) + "': " + why +
                              " (singular Jacobian; e.g. the mean hub moments of a rotor with "
                              "no hinge offset and no spring do not depend on the cyclic)");
  };
  Eigen::MatrixXd scaled = jac;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double row = jac.row(i).cwiseAbs().maxCoeff();
    if (!(row * opt.max_step >= 1.0))
      fail(std::string(names[std::min<Eigen::Index>(i, 2)]) + " does not respond to the controls");
    scaled.row(i) /= row;
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(scaled);
  lu.setThreshold(1e-8);
  if (lu.rank() < n) fail("the controls do not move the targets independently");
  Eigen::VectorXd rs = r;
  for (Eigen::Index i = 0; i < n; ++i) rs(i) /= jac.row(i).cwiseAbs().maxCoeff();
  return lu.solve(-rs);
}

}  // namespace detail

/// Trims a rotor solver to `opt.target` by a Newton iteration on the periodic solution.
///
/// Each evaluation sets the controls (`set_controls`) and runs `run_to_periodic` (opt.periodic)
/// from the current state: the residual is that periodic revolution's CT/sigma (and a1, b1 or
/// the mean hub moments about x_H and y_H) minus the targets, each divided by its tolerance.
/// The Jacobian with respect to (collective, A1, B1) [rad] is computed by forward differences
/// (one periodic solve per control, step opt.perturbation) at the start and after every stall;
/// between stalls Broyden's rank-one update keeps it current. Each Newton update is bounded by
/// opt.max_step. Converged when the last periodic solve converged and every |residual| <= 1.
///
/// Generic over the solver: it needs `control()`, `set_controls`, `flight()`, `blade()` (the
/// planform), `number_of_blades()` and what run_to_periodic needs, so it works with every blade
/// and wake model. `on_revolution(const trim_revolution&)` is called after each revolution
/// (its `periodic` flag needs the next revolution or the end of the solve, so each call comes
/// one revolution late, and at the latest when the solve ends or throws); `on_step(solver)` after
/// each step. Throws parameter_error for invalid options or when the controls cannot move the
/// targets (singular Jacobian), divergence_error from the solver.
///
/// `memory` continues a trim (trim_memory: revolution count, last revolution, Jacobian) and
/// receives what this one leaves.
template <class Solver, class OnRevolution = no_observer, class OnStep = no_observer>
full_trim_result full_trim(Solver& solver, const full_trim_options& opt, trim_memory& memory,
                           OnRevolution&& on_revolution = {}, OnStep&& on_step = {}) {
  opt.validate();
  const int n = trim_control_count(opt.target);
  const auto& planform = solver.blade().planform();
  const double sigma = geometry::solidity(planform, solver.number_of_blades());
  const double omega = solver.control().omega, radius = planform.radius;
  // the hub moment [N m] of CM/sigma = 1
  const double moment_scale =
      sigma / analysis::torque_coefficient(1.0, solver.flight().density, omega, radius);
  full_trim_result res;
  res.revolutions = memory.revolutions;
  int phase_iteration = 0, phase_column = 0;
  std::optional<analysis::revolution_summary> previous = memory.last;

  // One periodic solve at the current controls, reporting each revolution one late (so that
  // the periodic flag of the solve's last revolution is known).
  auto solve = [&](bool last_possible) {
    ++res.periodic_solves;
    std::optional<analysis::revolution_summary> pending;
    const controls flown = solver.control();
    auto emit = [&](bool periodic, bool converged) {
      if (!pending) return;
      on_revolution(trim_revolution{*pending, flown, res.periodic_solves, phase_iteration,
                                    phase_column, periodic, converged});
      pending.reset();
    };
    trim_result tr;
    try {
      tr = run_to_periodic(
          solver, opt.periodic,
          [&](const analysis::revolution_summary& s) {
            emit(false, false);
            pending = s;
            pending->revolution = ++res.revolutions;
          },
          on_step, previous ? &*previous : nullptr);
    } catch (...) {
      emit(false, false);
      throw;
    }
    previous.reset();
    res.last = tr.last;
    res.last.revolution = res.revolutions;
    res.control = flown;
    res.periodic = tr.converged;
    const Eigen::VectorXd r = detail::trim_residual(opt, res.last, sigma, moment_scale);
    res.residual.assign(r.data(), r.data() + r.size());
    res.trimmed = r.size() == 0 || r.cwiseAbs().maxCoeff() <= 1.0;
    res.converged = res.periodic && res.trimmed;
    // the run stops at a converged solve unless it is a Jacobian column
    emit(tr.converged, res.converged && last_possible);
    return r;
  };
  auto evaluate = [&](const Eigen::VectorXd& u, bool last_possible) {
    solver.set_controls(detail::with_controls(solver.control(), u));
    return solve(last_possible);
  };

  auto remember = [&](const Eigen::MatrixXd& jac) {
    memory.revolutions = res.revolutions;
    memory.last = res.last;
    memory.jacobian = jac;
  };
  Eigen::VectorXd u = detail::control_vector(solver.control(), n);
  Eigen::VectorXd r = solve(true);
  const bool resumed = memory.jacobian.rows() == n && memory.jacobian.cols() == n && n > 0;
  Eigen::MatrixXd jac = resumed ? memory.jacobian : Eigen::MatrixXd(n, n);
  if (n == 0) {
    remember(Eigen::MatrixXd());
    return res;
  }
  bool fresh_needed = !resumed;
  for (int it = 1; it <= opt.max_iterations && !res.converged; ++it) {
    if (fresh_needed) {
      phase_iteration = it;
      for (int j = 0; j < n; ++j) {
        phase_column = j + 1;
        Eigen::VectorXd uj = u;
        uj(j) += opt.perturbation;
        jac.col(j) = (evaluate(uj, false) - r) / opt.perturbation;
      }
      phase_column = 0;
      ++res.jacobians;
      fresh_needed = false;
    }
    Eigen::VectorXd du = detail::newton_step(jac, r, opt);
    const double biggest = du.cwiseAbs().maxCoeff();
    if (biggest > opt.max_step) du *= opt.max_step / biggest;
    phase_iteration = it;
    const Eigen::VectorXd r1 = evaluate(u + du, true);
    res.iterations = it;
    // Broyden's (good) rank-one update, then a fresh Jacobian if the step made too little progress
    jac += ((r1 - r) - jac * du) * du.transpose() / du.squaredNorm();
    if (r1.norm() > opt.stall_ratio * r.norm()) fresh_needed = true;
    u += du;
    r = r1;
  }
  remember(res.jacobians > 0 || resumed ? jac : Eigen::MatrixXd());
  return res;
}

/// full_trim from scratch (no memory of an earlier trim).
template <class Solver, class OnRevolution = no_observer, class OnStep = no_observer>
full_trim_result full_trim(Solver& solver, const full_trim_options& opt,
                           OnRevolution&& on_revolution = {}, OnStep&& on_step = {}) {
  trim_memory memory;
  return full_trim(solver, opt, memory, std::forward<OnRevolution>(on_revolution),
                   std::forward<OnStep>(on_step));
}

}  // namespace azimuth

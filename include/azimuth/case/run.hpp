// Running a rotor case: compose, start (or resume from a restart file), trim, report, check the
// result's physics, and save the whole state for a later resume.
#pragma once

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "azimuth/analysis/revolution.hpp"
#include "azimuth/blade/rigid_hinged_start.hpp"
#include "azimuth/case/rotor_case.hpp"
#include "azimuth/case/rotor_view.hpp"
#include "azimuth/control/full_trim.hpp"
#include "azimuth/control/trim.hpp"
#include "azimuth/core/archive.hpp"
#include "azimuth/core/error.hpp"
#include "azimuth/detail/config.hpp"

namespace azimuth {

/// How a case is run (what it is stays in rotor_case).
struct run_options {
  /// Called after each revolution (full_trim's trim_revolution: the summary, the controls flown,
  /// which solve it belongs to, whether it ended a periodic or converged solve).
  std::function<void(const trim_revolution&)> on_revolution;
  /// Called after each time step with a view of the running rotor.
  std::function<void(const rotor_view&)> on_step;
  /// Revolutions run after the trim at its final controls (on_step sees them, with
  /// rotor_view::after_trim() true); they are not part of the trim's result.
  int extra_revolutions = 0;
  /// Start from this restart file instead of the case's start (empty: none): time, revolution
  /// count, controls, blades, wake and the trim's memory as saved. Refused (file_error naming
  /// the key) when it was written by a case whose model differs.
  std::string restart_from;
  /// Write the whole state to this file at the end (empty: none): what `restart_from` reads.
  std::string restart_to;
};

/// A physical check of a result that failed: what, and the values.
struct result_check {
  std::string what;  ///< e.g. "figure of merit 3.75 > 1 in hover"
};

/// What `run_rotor_case` reports.
struct rotor_case_result {
  full_trim_result trim;  ///< the trim's result (the periodic revolution, the controls)
  double solidity = 0;    ///< N_b c(0.75 R) / (pi R)
  /// Windowed periodicity (numerics.averaging_revolutions > 1, march method): the revolutions
  /// `trim.last` averages and their standard deviations, field by field.
  int averaged_revolutions = 1;
  analysis::revolution_summary scatter;
  long steps = 0;             ///< time steps at the end (including a resumed run's)
  std::size_t particles = 0;  ///< free wake: particles at the end
  /// Physical checks the result failed (empty: all passed). A result that fails one is not
  /// converged (`converged` false), whatever the trim says.
  std::vector<result_check> failed_checks;
  bool converged = false;  ///< trim converged and every check passed
};

namespace detail {

// The case's structural facts and model keys, as a restart file records them.
inline std::vector<std::pair<std::string, std::string>> restart_keys(const rotor_case& c) {
  std::vector<std::pair<std::string, std::string>> k{
      {"rotor.blades", std::to_string(c.blades)},
      {"rotor.radius", azimuth::detail::fmt(c.blade.planform().radius)},
      {"rotor.stations", std::to_string(c.blade.planform().stations)},
      {"blade.model", std::string(to_string(c.blade.kind()))},
      {"wake.model", std::string(info(c.wake.kind).name)},
      {"wake.precision", c.wake.double_precision ? "double" : "float"},
      {"numerics.steps_per_revolution", std::to_string(c.settings.steps_per_revolution)},
      {"operating.omega", azimuth::detail::fmt(c.control.omega)}};
  for (const auto& kv : c.model_keys) {
    bool dup = false;
    for (const auto& e : k) dup = dup || e.first == kv.first;
    if (!dup) k.push_back(kv);
  }
  return k;
}

// Throws file_error naming the first key whose value differs between the restart file and the
// case (or that one of them lacks).
inline void check_restart_keys(archive_reader& ar, const rotor_case& c) {
  std::vector<std::pair<std::string, std::string>> saved;
  ar("case", saved);
  const auto now = restart_keys(c);
  auto find = [](const auto& v, const std::string& key) -> const std::string* {
    for (const auto& [k, val] : v)
      if (k == key) return &val;
    return nullptr;
  };
  for (const auto& [key, value] : now) {
    const std::string* s = find(saved, key);
    if (!s)
      ar.fail("case", "written by another case: its model has no key " + key +
                          " (this case: " + key + " = " + value + ")");
    if (*s != value)
      ar.fail("case", "written by another case: " + key + " = " + *s + " in the restart file, " +
                          value + " in this case");
  }
  for (const auto& [key, value] : saved)
    if (!find(now, key))
      ar.fail("case", "written by another case: " + key + " = " + value +
                          " in the restart file, not set in this case");
}

// The physical checks of a periodic revolution: the figure of merit and induced power in
// hover, the thrust against what the blades can lift (airfoils with stall only).
inline std::vector<result_check> check_result(const rotor_case& c,
                                              const analysis::revolution_summary& s,
                                              double solidity) {
  std::vector<result_check> out;
  const double mu = c.flight.advance_ratio(c.control.omega, c.blade.planform().radius);
  const double vtip = c.control.omega * c.blade.planform().radius;
  const double lambda_fs = -c.flight.freestream().z() / vtip;
  char buf[240];
  if (mu < 0.01 && std::abs(lambda_fs) < 0.01 && s.ct > 0 && s.cp > 0) {
    // ideal (actuator disc) induced power CP_i = CT^1.5 / sqrt 2: FM = CP_i / CP <= 1
    if (s.figure_of_merit > 1) {
      std::snprintf(buf, sizeof buf,
                    "figure of merit %.4g > 1 in hover: the power CP = %.4g is below the ideal "
                    "induced power CT^1.5/sqrt(2) = %.4g (a wake that induces too little inflow: "
                    "particles removed too close to the disc, or too short a run)",
                    s.figure_of_merit, s.cp, std::pow(s.ct, 1.5) / std::sqrt(2.0));
      out.push_back({buf});
    }
  }
  // what the blades can lift: uniform lift at the airfoils' largest lift coefficient gives
  // CT/sigma = cl_max / 6 in hover, (cl_max / 6)(1 + 3/2 mu^2) in forward flight; a margin of
  // 1.5 covers twist and planform
  double cl_max = 0;
  bool stalls = true;
  const auto& pf = c.blade.planform();
  for (std::size_t i = 0; i < c.airfoil.size(); ++i) {
    const auto& a = c.airfoil.section(i);
    if (!a.tabulated()) {
      stalls = false;  // the thin airfoil does not stall: no bound
      break;
    }
    const double r = std::max(c.airfoil.start(i), pf.root_cutout);
    const double mach =
        std::min(0.3, c.control.omega * std::max(r, 0.5 * pf.radius) / c.flight.speed_of_sound);
    for (int d = -30; d <= 30; ++d)
      cl_max = std::max(cl_max, std::abs(a.coefficients(deg_to_rad(d), mach).cl));
  }
  if (stalls && cl_max > 0) {
    const double bound = 1.5 * cl_max / 6 * (1 + 1.5 * mu * mu);
    if (std::abs(s.ct_over_sigma) > bound) {
      std::snprintf(buf, sizeof buf,
                    "|CT/sigma| = %.4g exceeds what the blades can lift (%.4g: 1.5 cl_max (1 + "
                    "1.5 mu^2) / 6 with the airfoils' cl_max = %.3g)",
                    std::abs(s.ct_over_sigma), bound, cl_max);
      out.push_back({buf});
    }
  }
  (void)solidity;
  return out;
}

// The case's run on its composed solver.
template <class Solver>
rotor_case_result run_on(Solver& solver, const rotor_case& c, const run_options& o) {
  rotor_case_result out;
  out.solidity = geometry::solidity(solver.blade().planform(), c.blades);
  trim_memory memory;
  const trim_options march = march_options(c);
  if (!o.restart_from.empty()) {
    archive_reader ar(o.restart_from);
    check_restart_keys(ar, c);
    auto st = solver.save_state();
    ar("rotor", st);
    ar("trim", memory);
    solver.restore(st);
  } else if constexpr (blade::hinge_equilibrium_model<typename Solver::blade_type>) {
    quasi_static_start(solver, march);
  }
  rotor_view_of<Solver> view(solver);
  auto on_step = [&](const Solver&) {
    if (o.on_step) o.on_step(view);
  };
  auto on_revolution = [&](const trim_revolution& r) {
    if (o.on_revolution) o.on_revolution(r);
  };
  if (c.method == trim_method::march) {
    // the collective corrected once per revolution (or window) during one periodic solve; each
    // revolution reported one late, so that the last one knows whether the solve converged
    int count = memory.revolutions;
    std::optional<analysis::revolution_summary> pending;
    controls pending_controls;
    auto emit = [&](bool converged) {
      if (!pending) return;
      on_revolution(trim_revolution{*pending, pending_controls, 1, 0, 0, converged, converged});
      pending.reset();
    };
    trim_result tr;
    try {
      tr = run_to_periodic(
          solver, march,
          [&](const analysis::revolution_summary& s) {
            emit(false);
            pending = s;
            pending->revolution = ++count;
            pending_controls = solver.control();  // updated only after this call
          },
          on_step, memory.last ? &*memory.last : nullptr);
    } catch (...) {
      emit(false);
      throw;
    }
    emit(tr.converged);
    auto& t = out.trim;
    t.last = tr.last;
    t.last.revolution = count;
    t.control = solver.control();
    t.revolutions = count;
    t.periodic_solves = 1;
    t.periodic = tr.converged;
    t.trimmed = !march.target_ct_over_sigma ||
                std::abs(tr.last.ct_over_sigma - *march.target_ct_over_sigma) <= march.ct_tolerance;
    if (march.target_ct_over_sigma)
      t.residual = {(tr.last.ct_over_sigma - *march.target_ct_over_sigma) / march.ct_tolerance};
    t.converged = tr.converged;
    out.averaged_revolutions = tr.averaged_revolutions;
    out.scatter = tr.scatter;
    memory.revolutions = count;
    memory.last = t.last;
  } else {
    out.trim = full_trim(solver, c.trim, memory, on_revolution, on_step);
  }
  if (o.extra_revolutions > 0) {
    view.set_after_trim(true);
    const long n = static_cast<long>(o.extra_revolutions) * solver.settings().steps_per_revolution;
    for (long i = 0; i < n; ++i) {
      solver.step();
      on_step(solver);
    }
  }
  out.steps = solver.step_index();
  out.particles = view.particle_count();
  out.failed_checks = check_result(c, out.trim.last, out.solidity);
  out.converged = out.trim.converged && out.failed_checks.empty();
  if (!o.restart_to.empty()) {
    archive_writer ar;
    ar("case", restart_keys(c));
    ar("rotor", solver.save_state());
    ar("trim", memory);
    ar.save(o.restart_to);
  }
  return out;
}

}  // namespace detail

/// Runs a case: composes its solver (with_solver: rotor_solver<blade, wake, radial airfoils,
/// RK4 or generalized-alpha>), starts it (the hinge equilibrium of a rigid blade, with the
/// collective corrected toward a thrust target; or the state of `o.restart_from`), trims it
/// (full_trim, or the march of run_to_periodic with trim_method::march), runs
/// `o.extra_revolutions` more, checks the result's physics, and writes `o.restart_to`. The
/// solvers are compiled once per program whatever the observers (they are called through
/// std::function), and once for all programs with azimuth::compiled
/// (AZIMUTH_CASE_SEPARATE_COMPILATION, detail/config.hpp). Throws parameter_error for invalid
/// parameters, file_error for a bad restart file, divergence_error when the run blows up.
#if AZIMUTH_CASE_DECLARATION_ONLY
rotor_case_result run_rotor_case(const rotor_case& c, const run_options& o = {});
#else
#if defined(AZIMUTH_CASE_IMPLEMENTATION)
rotor_case_result run_rotor_case(const rotor_case& c, const run_options& o) {
#else
inline rotor_case_result run_rotor_case(const rotor_case& c, const run_options& o = {}) {
#endif
  return with_solver(c, [&](auto& solver) { return detail::run_on(solver, c, o); });
}
#endif

/// The same with a revolution observer (a callable taking `const trim_revolution&`).
template <class OnRevolution>
requires std::is_invocable_v<OnRevolution&, const trim_revolution&> rotor_case_result
run_rotor_case(const rotor_case& c, OnRevolution&& on_revolution) {
  run_options o;
  o.on_revolution = [&on_revolution](const trim_revolution& r) { on_revolution(r); };
  return run_rotor_case(c, o);
}

}  // namespace azimuth

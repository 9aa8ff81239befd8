// Trim: march a rotor solver to a periodic state, optionally trimming collective to a CT/sigma.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "azimuth/analysis/revolution.hpp"
#include "azimuth/core/error.hpp"
#include "azimuth/core/stage_types.hpp"

namespace azimuth {

/// Options of `run_to_periodic`.
struct trim_options {
  std::optional<double>
      target_ct_over_sigma;  ///< trim collective to this CT/sigma; empty = no trim
  int max_revolutions = 80;  ///< stop (unconverged) after this many revolutions
  int min_revolutions = 3;   ///< never stop before this many
  /// Periodicity: max change between revolutions of the mean and first harmonics of every
  /// observable of the blade model (flap and lag angles of a hinged blade) [rad, or fraction of R].
  double harmonic_tolerance = deg_to_rad(0.002);
  /// Periodicity: max change between revolutions of CT/sigma and of CQ/sigma [-].
  double load_tolerance = 2e-5;
  double ct_tolerance = 2e-5;  ///< trim: |CT/sigma - target| [-]
  double lift_slope = 2 * pi;  ///< section lift slope a [1/rad] for the Newton slope estimate
  double gain = 0.8;           ///< under-relaxation of each collective update
  double max_collective_step = deg_to_rad(2.0);  ///< bound on one update [rad]
  bool progress = false;                         ///< one line per revolution on stderr
  /// Periodicity on the means of windows of this many revolutions (1, the default: revolution
  /// against revolution). For a flow that never repeats exactly, such as a free wake in hover
  /// (the tip vortices' mutual induction makes the wake below the disc aperiodic), consecutive
  /// windows of N revolutions are compared, the collective is updated once per window from the
  /// window's mean thrust, and each tolerance is widened to `statistical_z` standard errors of
  /// the difference of the two means when the flow's own scatter is larger. The result then
  /// reports the last window's means and scatter (trim_result::last, ::scatter).
  int averaging_revolutions = 1;
  /// With averaging_revolutions > 1: the standard errors a tolerance is widened to [-].
  double statistical_z = 2.0;
};

/// Result of `run_to_periodic`.
struct trim_result {
  analysis::revolution_summary last;  ///< the last revolution
  int revolutions = 0;                ///< revolutions run
  bool converged = false;             ///< periodic (and trimmed, if asked) within tolerance
  double collective = 0;              ///< collective at the end [rad] (controls' reference)
  /// Windowed periodicity (trim_options::averaging_revolutions > 1): the sample standard
  /// deviations over the last window's revolutions, field by field (`last` holds the means); all
  /// zero otherwise.
  analysis::revolution_summary scatter;
  int averaged_revolutions = 1;  ///< revolutions `last` averages (the window; 1: one revolution)
};

namespace detail {
/// Blade-element/momentum slope d(CT/sigma)/d(theta) [1/rad] for lift slope a, solidity sigma,
/// advance ratio mu and thrust coefficient ct: (a/6) / (1 + sigma a / (8 sqrt(mu^2 + lambda^2))).
inline double collective_slope(double a, double sigma, double mu, double ct) {
  const double vprime = std::max(std::sqrt(mu * mu + std::abs(ct) / 2), 0.02);
  return (a / 6) / (1 + sigma * a / (8 * vprime));
}

/// The damped Newton update of the collective [rad] for a CT/sigma error err at thrust
/// coefficient ct: gain * err / slope, bounded by max_collective_step.
inline double collective_step(const trim_options& opt, double err, double sigma, double mu,
                              double ct) {
  const double step = opt.gain * err / collective_slope(opt.lift_slope, sigma, mu, ct);
  return std::clamp(step, -opt.max_collective_step, opt.max_collective_step);
}
}  // namespace detail

namespace detail {
/// The progress line of one revolution (run_to_periodic, trim_options::progress).
/// The first observable's mean and first harmonics as text ("flap 3.412 cos -0.710 sin -0.051
/// deg"), in degrees for angles, fractions of R otherwise.
inline std::string first_harmonics_text(const analysis::revolution_summary& sum) {
  if (sum.observables.empty()) return "";
  const auto& o = sum.observables.front();
  const double k = o.angle ? rad_to_deg(1.0) : 1.0;
  char buf[120];
  std::snprintf(buf, sizeof buf, "%s %.3f cos %.3f sin %.3f %s", o.name.c_str(), k * o.h.mean,
                k * o.h.cos, k * o.h.sin, o.angle ? "deg" : "R");
  return buf;
}

template <class Solver>
void print_revolution(const Solver& solver, const trim_options& opt,
                      const analysis::revolution_summary& sum, int rev,
                      std::chrono::steady_clock::time_point t0, const char* changes) {
  const int n = solver.settings().steps_per_revolution;
  const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "  rev %3d  step %6ld  CT/sigma %.5f  %s  %s  %.3f ms/step  ETA <= %.2f s\n",
               rev, static_cast<long>(solver.step_index()), sum.ct_over_sigma,
               first_harmonics_text(sum).c_str(), changes, 1e3 * el / (rev * n),
               el / rev * (opt.max_revolutions - rev));
}

/// Windowed periodicity (trim_options::averaging_revolutions > 1): collects the revolution; at the
/// end of a window compares its statistics with the previous window's, updates the collective
/// from the window's mean thrust and fills res. Returns true when converged.
template <class Solver>
bool window_revolution(Solver& solver, const trim_options& opt,
                       const analysis::revolution_summary& sum, double sigma, double mu, int rev,
                       std::chrono::steady_clock::time_point t0,
                       std::vector<analysis::revolution_summary>& window,
                       std::optional<analysis::revolution_statistics>& prev_window,
                       trim_result& res) {
  const int w = opt.averaging_revolutions;
  window.push_back(sum);
  res.revolutions = rev;
  if (static_cast<int>(window.size()) < w) {
    if (opt.progress) print_revolution(solver, opt, sum, rev, t0, "(window)");
    return false;
  }
  const auto st = analysis::window_statistics(window);
  window.clear();
  res.last = st.mean;
  res.scatter = st.stddev;
  res.averaged_revolutions = st.revolutions;
  const double root_w = std::sqrt(static_cast<double>(w));
  bool trimmed = true;
  double step = 0;
  if (opt.target_ct_over_sigma) {
    const double err = *opt.target_ct_over_sigma - st.mean.ct_over_sigma;
    trimmed = std::abs(err) <=
              std::max(opt.ct_tolerance, opt.statistical_z * st.stddev.ct_over_sigma / root_w);
    step = collective_step(opt, err, sigma, mu, st.mean.ct);
  }
  const double ratio =
      prev_window ? analysis::window_change_ratio(*prev_window, st, opt.harmonic_tolerance,
                                                  opt.load_tolerance, sigma, opt.statistical_z)
                  : 1e300;
  if (opt.progress) {
    char changes[240];
    std::snprintf(changes, sizeof changes, "window of %d: scatter %s, change/bound %.2f%s", w,
                  first_harmonics_text(st.stddev).c_str(), prev_window ? ratio : 0.0,
                  prev_window ? "" : " (first window)");
    print_revolution(solver, opt, st.mean, rev, t0, changes);
  }
  prev_window = st;
  if (rev >= opt.min_revolutions && ratio <= 1 && trimmed) {
    res.converged = true;  // the window's collective stands: no update
    return true;
  }
  auto c = solver.control();
  c.collective += step;
  solver.set_controls(c);
  return false;
}
}  // namespace detail

/// Observer that does nothing (the default of run_to_periodic's callbacks).
struct no_observer {
  template <class... T>
  void operator()(const T&...) const noexcept {}
};

/// Runs whole revolutions until the harmonics of every blade observable and the rotor loads
/// (CT/sigma, CQ/sigma) of consecutive revolutions agree within tolerance (and, when a target is
/// given, CT/sigma is on target), updating collective once per revolution by a damped Newton
/// step with the blade-element/momentum slope
/// d(CT/sigma)/d(theta) = (a/6) / (1 + sigma a / (8 sqrt(mu^2 + lambda^2))).
/// `on_revolution(summary)` is called after each revolution, `on_step(solver)` after each step;
/// both take any callable (e.g. a lambda, a time_history_writer or progress_reporter of
/// solver/observers.hpp).
///
/// `previous`: the revolution before the first one run here (a resumed run's last revolution),
/// so that the first revolution can already be judged periodic; nullptr: none.
template <class Solver, class OnRevolution = no_observer, class OnStep = no_observer>
trim_result run_to_periodic(Solver& solver, const trim_options& opt,
                            OnRevolution&& on_revolution = {}, OnStep&& on_step = {},
                            const analysis::revolution_summary* previous = nullptr) {
  require(opt.max_revolutions >= 1, "trim_options.max_revolutions", "must be >= 1, got ",
          opt.max_revolutions);
  require_positive(opt.lift_slope, "trim_options.lift_slope");
  require(opt.gain > 0 && opt.gain <= 1.5, "trim_options.gain", "must be in (0, 1.5], got ",
          opt.gain);
  require_positive(opt.harmonic_tolerance, "trim_options.harmonic_tolerance");
  require_positive(opt.load_tolerance, "trim_options.load_tolerance");
  require(opt.averaging_revolutions >= 1, "trim_options.averaging_revolutions",
          "must be >= 1, got ", opt.averaging_revolutions);
  require_positive(opt.statistical_z, "trim_options.statistical_z");
  using blade_t = typename Solver::blade_type;
  const int n = solver.settings().steps_per_revolution, nb = solver.number_of_blades();
  const auto& planform = solver.blade().planform();
  const double sigma = geometry::solidity(planform, nb);
  const double omega = solver.control().omega;
  const double mu = solver.flight().advance_ratio(omega, planform.radius);
  analysis::revolution_accumulator acc(n, nb, blade_t::observables);
  trim_result res;
  std::optional<analysis::revolution_summary> prev;
  if (previous) prev = *previous;
  std::vector<analysis::revolution_summary> window;  // averaging_revolutions > 1
  std::optional<analysis::revolution_statistics> prev_window;
  double last_update = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int rev = 1; rev <= opt.max_revolutions; ++rev) {
    const double collective = solver.control().collective;
    for (int i = 0; i < n; ++i) {
      solver.step();
      on_step(std::as_const(solver));
      for (int k = 0; k < nb; ++k) {
        const auto v = solver.observe(k);
        acc.add_blade(k, solver.blade_azimuth(k), v);
      }
      const auto& l = solver.loads();
      acc.end_sample(l.thrust, l.torque, l.force, l.moment);
    }
    auto sum = acc.finish(solver.flight().density, omega, planform, collective, solver.time());
    on_revolution(std::as_const(sum));
    if (opt.averaging_revolutions > 1) {
      if (detail::window_revolution(solver, opt, sum, sigma, mu, rev, t0, window, prev_window, res))
        break;
      continue;
    }
    res.last = sum;
    res.revolutions = rev;
    bool trimmed = true;
    if (opt.target_ct_over_sigma) {
      const double err = *opt.target_ct_over_sigma - sum.ct_over_sigma;
      trimmed = std::abs(err) <= opt.ct_tolerance && std::abs(last_update) < deg_to_rad(0.01);
      const double step = detail::collective_step(opt, err, sigma, mu, sum.ct);
      last_update = step;
      auto c = solver.control();
      c.collective += step;
      solver.set_controls(c);
    }
    const double change = prev ? analysis::observable_change(*prev, sum) : 1e300;
    const double load_change =
        prev ? std::max(std::abs(prev->ct - sum.ct), std::abs(prev->cq - sum.cq)) / sigma : 1e300;
    if (opt.progress) {
      char changes[64] = "change -";  // nothing to compare with in the first revolution
      if (prev)
        std::snprintf(changes, sizeof changes, "change %.2e deg, loads %.1e", rad_to_deg(change),
                      load_change);
      detail::print_revolution(solver, opt, sum, rev, t0, changes);
    }
    prev = sum;
    if (rev >= opt.min_revolutions && change <= opt.harmonic_tolerance &&
        load_change <= opt.load_tolerance && trimmed) {
      res.converged = true;
      break;
    }
  }
  res.collective = solver.control().collective;
  return res;
}

}  // namespace azimuth

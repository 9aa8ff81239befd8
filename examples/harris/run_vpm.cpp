// harris driver: the runners of the free vortex particle wake (rigid and elastic blades), in a
// translation unit of their own (the solver types they instantiate compile beside main.cpp).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>

#include "azimuth/solver/observers.hpp"
#include "azimuth/wake/free_wake_vtk.hpp"
#include "driver.hpp"

namespace harris_driver {

namespace {

// One test point with the free wake: rigid hinged blades (RK4) or, when Beam, elastic hinged
// blades on the Hodges beam (generalized-alpha); progress line (revolution, step, particles, ms
// per step, ETA), optional VTK output.
template <bool Beam, class S, class Evaluator>
point run_vpm_case(const harris::test_case& c, const options& o, const airfoil::table& foil) {
  harris::run_settings rs;
  rs.stations = o.stations;
  rs.steps_per_revolution = static_cast<int>(std::lround(360.0 / o.deg_per_step));
  rs.density_ramp_revs = o.density_ramp_revs;
  auto wp = o.vpm;
  wp.removal_distance = o.removal_radii * harris::radius;
  wp.inboard_cutoff_radius = o.inboard_cutoff_radii * harris::radius;
  wp.inboard_cutoff_steps = std::lround(o.inboard_cutoff_revs * rs.steps_per_revolution);
  auto solver = [&] {
    if constexpr (Beam)
      return harris::make_beam_vpm_solver<S, Evaluator>(c, foil, rs, wp, o.beam_stiffness_scale,
                                                        o.beam_elements);
    else
      return harris::make_vpm_solver<S, Evaluator>(c, foil, rs, wp);
  }();
  using blade_type = typename decltype(solver)::blade_type;
  trim_options to = harris::trim_for(c, solver.blade().planform(), o.trim == "thrust");
  to.max_revolutions = o.revs;
  to.harmonic_tolerance = deg_to_rad(o.tolerance_deg > 0 ? o.tolerance_deg : 0.02);
  to.progress = o.progress;
  to.load_tolerance = 2e-4;
  // hover: the free wake below the disc never repeats exactly (docs/free_wake.md, All 17 points)
  to.averaging_revolutions = o.average_revs > 0 ? o.average_revs : (c.mu < 0.01 ? 5 : 1);
  std::optional<time_history_writer> th;
  if (!o.time_history.empty())
    th.emplace(time_history_writer::for_blade<blade_type>(
        o.time_history + "_" + c.sweep + "_" + std::to_string(c.index) + ".csv", harris::blades));
  std::optional<io::vtk_series> vtk;
  if (!o.vtk.empty()) vtk.emplace(o.vtk, "harris_" + c.sweep + "_" + std::to_string(c.index));
  const int n = rs.steps_per_revolution;
  const long total = static_cast<long>(o.revs + 1) * n;
  const auto t0 = std::chrono::steady_clock::now();
  auto on_step = [&](const auto& s) {
    if (th) (*th)(s);
    if (vtk && o.vtk_every > 0 && s.step_index() % o.vtk_every == 0)
      io::write_wake_vtk(*vtk, s.time(), s.snapshot(), s.wake().field());
    if (o.progress && s.step_index() % std::max(1, n / 4) == 0) {
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double per = el / static_cast<double>(s.step_index());
      std::fprintf(stderr,
                   "%s:%d  rev %ld  step %ld  particles %zu  %.1f ms/step  ETA <= %.0f s  "
                   "(circulation: %.1f iterations per solve, %ld unconverged)\n",
                   c.sweep.c_str(), c.index, s.step_index() / n + 1, s.step_index(),
                   s.wake().field().size(), 1e3 * per,
                   per * static_cast<double>(total - s.step_index()),
                   s.coupling().evaluations
                       ? double(s.coupling().iterations) / double(s.coupling().evaluations)
                       : 0.0,
                   s.coupling().unconverged);
    }
  };
  auto r = harris::run_point(solver, c, to, on_step);
  r.particles = solver.wake().field().size();
  r.steps = solver.step_index();
  return r;
}

}  // namespace

runner free_wake_runner(const options& o) {
  const bool direct = o.evaluator == "direct";
  if (o.blade == "beam")
    return direct ? &run_vpm_case<true, float, vpm::simd_evaluator>
                  : &run_vpm_case<true, float, vpm::tree_evaluator>;
  if (direct)
    return o.vpm_double ? &run_vpm_case<false, double, vpm::simd_evaluator>
                        : &run_vpm_case<false, float, vpm::simd_evaluator>;
  return o.vpm_double ? &run_vpm_case<false, double, vpm::tree_evaluator>
                      : &run_vpm_case<false, float, vpm::tree_evaluator>;
}

}  // namespace harris_driver

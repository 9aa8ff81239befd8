// The composition: rotor_solver<Blade, Wake, Airfoil, Integrator> marching the rotor in time.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "azimuth/aero/blade_element.hpp"
#include "azimuth/airfoil/concepts.hpp"
#include "azimuth/blade/concepts.hpp"
#include "azimuth/control/controls.hpp"
#include "azimuth/core/error.hpp"
#include "azimuth/core/stage_types.hpp"
#include "azimuth/integrate/concepts.hpp"
#include "azimuth/solver/section_loads.hpp"
#include "azimuth/wake/concepts.hpp"

namespace azimuth {

/// Time-step and coupling settings of a rotor solver.
struct solver_settings {
  int steps_per_revolution = 72;       ///< time step dt = 2 pi / (Omega N) [s]; integer so that
                                       ///< revolutions are whole numbers of steps
  aero::blade_element_options aero{};  ///< strip-theory options
  coupling_settings coupling{};        ///< circulation fixed point (circulation-coupled wakes)

  void validate() const {
    require(steps_per_revolution >= 8 && steps_per_revolution <= 1000000,
            "solver_settings.steps_per_revolution", "must be in [8, 1000000], got ",
            steps_per_revolution);
    coupling.validate("solver_settings.coupling");
  }
};

/// Rotor loads integrated over all blades at one instant (hub frame H).
struct rotor_loads {
  double thrust = 0;           ///< along +z_H [N]
  double torque = 0;           ///< aerodynamic torque opposing the rotation, about +z_H [N m]
  vec3 force = vec3::Zero();   ///< total aerodynamic force [N]
  vec3 moment = vec3::Zero();  ///< total aerodynamic moment about the hub centre [N m]
};

/// Everything that changes while a rotor runs (a value): time, step count, controls, every
/// blade's state and the wake's. `rotor_solver::state()` copies it out, `restore` puts it back,
/// and `serialize` (core/archive.hpp) saves it to a restart file and reads it back bit for bit.
template <class BladeState, class WakeState>
struct rotor_state {
  double time = 0;                 ///< [s]
  long step = 0;                   ///< steps since the start of the run
  controls control;                ///< the controls flown from now on
  std::vector<BladeState> blades;  ///< one per blade
  WakeState wake;                  ///< the wake's state
  /// The snapshot at `time` (poses and loads: what the wake advances with and the next step
  /// starts from, evaluated with the controls of that instant) and every blade's loads of the
  /// last evaluation inside a step (the circulation solve's first guess at the next stages), so
  /// that a restored run repeats the uninterrupted one to round-off.
  rotor_snapshot snapshot;
  std::vector<std::vector<section_load>> warm_start;
};

/// Saves or restores a rotor_state (core/archive.hpp).
template <class Ar, class B, class W>
void serialize(Ar& ar, rotor_state<B, W>& s) {
  ar("time", s.time);
  ar("step", s.step);
  ar("control", s.control);
  ar("blades", s.blades);
  ar("wake", s.wake);
  ar("snapshot", s.snapshot);
  ar("warm_start", s.warm_start);
}

/// A rotor: N_b identical blades of model Blade in a wake Wake, with sections of airfoil Airfoil,
/// advanced by Integrator (of the kind the blade model declares). Each step (design.md §3):
///  1. the blade model advances all blades together; at every stage it asks for the loads of all
///     blades at once: the poses of all N_b x N_s stations go to the wake in one
///     `induced_velocity` call (circulation-coupled wakes: one `free_velocity` call, then the
///     relaxed fixed point on Gamma with `bound_velocity`), then the strip aerodynamics
///     (evaluate_section_loads);
///  2. the wake advances with the snapshots of the step's start and end (`advance(dt, start,
///     end)`, end = poses at t + dt);
///  3. the snapshot at t + dt is evaluated with the moved wake; it is what observers see, and it
///     is the first stage of the next step (reused, not recomputed, when the poses agree).
template <blade::blade_model Blade, wake::wake_model Wake, airfoil::section_airfoil_model Airfoil,
          class Integrator>
requires integrate::integrator_of_kind<Integrator, typename Blade::integrator_kind>
class rotor_solver {
 public:
  using blade_type = Blade;
  using wake_type = Wake;
  using airfoil_type = Airfoil;
  using blade_state = typename Blade::state;
  using wake_state_type = typename Wake::state;
  /// The whole running state (time, controls, blades, wake).
  using state_type = rotor_state<blade_state, wake_state_type>;

  /// number_of_blades: N_b >= 1, spaced 2 pi / N_b in azimuth (the one source of the count).
  rotor_solver(Blade blade, Wake wake, Airfoil airfoil, Integrator integrator, int number_of_blades,
               controls ctrl, flight_condition flight, solver_settings settings = {})
      : blade_(std::move(blade)),
        wake_(std::move(wake)),
        airfoil_(std::move(airfoil)),
        integrator_(std::move(integrator)),
        nb_(number_of_blades),
        controls_(ctrl),
        flight_(flight),
        settings_(settings) {
    require(nb_ >= 1, "rotor_solver.number_of_blades", "needs at least one blade, got ", nb_);
    controls_.validate();
    flight_.validate();
    settings_.validate();
    states_.assign(static_cast<std::size_t>(nb_), blade_.initial_state());
    ws_ = blade_.make_workspace(nb_);
    wake_ws_ = wake_.make_workspace();
    reset(0.0);
  }

  /// Restarts at time t [s] from the current blade states (controls may have changed): the wake
  /// starts at the poses (`Wake::initialize`, which may evaluate the rotor's loads in the states
  /// it tries: wake::frozen solves its momentum balance so), then the loads at t are evaluated.
  void reset(double t) {
    t_ = t;
    step_ = 0;
    coupling_ = {};
    build_snapshot(snap_, t_, /*loads=*/false);
    auto evaluate = [this](const wake_state_type& trial) -> const rotor_snapshot& {
      evaluate_loads(snap_, trial);
      integrate_loads(snap_);
      return snap_;
    };
    wake_.initialize(wake_state_, wake_ws_, snap_, evaluate);
    build_snapshot(snap_, t_, true);
  }

  /// A copy of the running state (time, step, controls, blades, wake, loads).
  state_type save_state() const {
    state_type s{t_, step_, controls_, states_, wake_state_, snap_, {}};
    for (const auto& b : stage_.blades) s.warm_start.push_back(b.loads);
    return s;
  }
  /// Continues from a state saved by `save_state()` (or read from a restart file): time, step
  /// count, controls, blades, wake and loads as they were, so the run continues as the
  /// uninterrupted one would have (to round-off). Throws parameter_error if the state is of
  /// another rotor (number of blades or stations, rotor speed).
  void restore(const state_type& s) {
    require(s.blades.size() == static_cast<std::size_t>(nb_), "rotor_state.blades",
            "the state has ", s.blades.size(), " blades, the rotor ", nb_);
    require_finite(s.time, "rotor_state.time");
    require(s.step >= 0, "rotor_state.step", "must be >= 0, got ", s.step);
    require(s.snapshot.blades.size() == s.blades.size() &&
                (s.warm_start.empty() || s.warm_start.size() == s.blades.size()),
            "rotor_state.snapshot", "needs the poses and loads of every blade");
    for (std::size_t k = 0; k < s.blades.size(); ++k)
      require(s.snapshot.blades[k].poses.size() == blade_.section_count() &&
                  s.snapshot.blades[k].loads.size() == blade_.section_count(),
              "rotor_state.snapshot", "blade ", k + 1, " has ", s.snapshot.blades[k].poses.size(),
              " stations in the state, ", blade_.section_count(), " in the rotor");
    set_controls(s.control);
    t_ = s.time;
    step_ = s.step;
    states_ = s.blades;
    wake_state_ = s.wake;
    coupling_ = {};
    snap_ = s.snapshot;
    integrate_loads(snap_);
    stage_.blades.resize(s.warm_start.size());
    for (std::size_t k = 0; k < s.warm_start.size(); ++k) stage_.blades[k].loads = s.warm_start[k];
  }

  /// Advances the rotor by one time step.
  void step() {
    const double dt = time_step();
    auto drive = [this](int k, double tt) { return drive_of(k, tt); };
    auto loads = [this](double tt, std::span<const std::vector<section_pose>> poses,
                        std::span<std::vector<section_load>> out) { stage_loads(tt, poses, out); };
    blade_.advance(std::span<blade_state>(states_), ws_, t_, dt, drive, loads, integrator_);
    check_observables(step_ + 1, t_ + dt);
    build_snapshot(end_, t_ + dt, /*loads=*/false);
    wake_.advance(wake_state_, wake_ws_, dt, snap_, end_);
    t_ += dt;
    ++step_;
    // the start's circulation is the fixed point's first guess at the new time
    for (std::size_t k = 0; k < end_.blades.size(); ++k)
      end_.blades[k].loads = snap_.blades[k].loads;
    std::swap(snap_, end_);
    evaluate(snap_);
    if (!std::isfinite(loads_.thrust) || !std::isfinite(loads_.torque))
      throw divergence_error("rotor_solver: non-finite rotor loads at step " +
                             std::to_string(step_) + " (t = " + azimuth::detail::fmt(t_) + " s)");
  }

  /// Time step [s] at the final rotor speed.
  double time_step() const { return 2 * pi / (controls_.omega * settings_.steps_per_revolution); }
  double time() const noexcept { return t_; }
  long step_index() const noexcept { return step_; }
  int number_of_blades() const noexcept { return nb_; }
  /// Azimuth [rad] of blade k (0-based) at the current time, wrapped into [0, 2 pi).
  double blade_azimuth(int k) const { return wrap_two_pi(drive_of(k, t_).psi); }
  const blade_state& state(int k) const { return states_.at(static_cast<std::size_t>(k)); }
  /// Replaces the state of every blade (e.g. a quasi-static start or a restart).
  void set_states(const blade_state& s) {
    for (auto& x : states_) x = s;
  }
  const std::vector<blade_state>& blade_states() const noexcept { return states_; }
  /// Observables of blade k (Blade::observables: names, kinds and limits).
  auto observe(int k) const { return blade_.observe(state(k)); }
  const Blade& blade() const noexcept { return blade_; }
  /// The wake model (immutable parameters).
  const Wake& wake() const noexcept { return wake_; }
  /// The wake's state at the current time (e.g. the particles of a free wake).
  const wake_state_type& wake_state() const noexcept { return wake_state_; }
  /// The wake's scratch (diagnostics a wake keeps there, e.g. call counts of a test wake).
  const typename Wake::workspace& wake_workspace() const noexcept { return wake_ws_; }
  const Airfoil& airfoil() const noexcept { return airfoil_; }
  const controls& control() const noexcept { return controls_; }
  /// Changes the controls from now on (e.g. by a trim loop).
  void set_controls(const controls& c) {
    c.validate();
    require(c.omega == controls_.omega, "controls.omega",
            "the rotor speed cannot change on a running solver (the time step depends on it)");
    controls_ = c;
  }
  const flight_condition& flight() const noexcept { return flight_; }
  const solver_settings& settings() const noexcept { return settings_; }
  /// Snapshot (poses and loads of every blade) at the current time.
  const rotor_snapshot& snapshot() const noexcept { return snap_; }
  /// Integrated rotor loads at the current time.
  const rotor_loads& loads() const noexcept { return loads_; }
  /// Rotor speed [rad/s] at the current time.
  double rotor_speed() const { return controls_.rotor_speed(t_); }
  /// Fixed-point statistics since the last reset (circulation-coupled wakes).
  const coupling_report& coupling() const noexcept { return coupling_; }

  /// Drive of blade k at time t: azimuth psi_k = psi(t) + 2 pi k / N_b, swashplate pitch.
  blade_drive drive_of(int k, double t) const {
    blade_drive d;
    d.psi = controls_.azimuth(t) + 2 * pi * k / nb_;
    d.omega = controls_.rotor_speed(t);
    d.omega_dot = controls_.rotor_acceleration(t);
    d.pitch = controls_.pitch(blade_.planform(), d.psi);
    d.density_factor = flight_.density_factor(t);
    d.gravity = flight_.gravity;
    return d;
  }

 private:
  // Every blade's observables finite and within their limits (Blade::observables), else a
  // divergence_error naming the blade, the observable and the revolution, with what can cause it
  // (the blade model's `divergence_hint`, when it has one).
  void check_observables(long step, double t) const {
    for (int k = 0; k < nb_; ++k) {
      const auto v = blade_.observe(states_[static_cast<std::size_t>(k)]);
      for (std::size_t i = 0; i < v.size(); ++i) {
        const auto& info = Blade::observables[i];
        if (std::isfinite(v[i]) && std::abs(v[i]) <= info.limit) continue;
        const double shown = info.angle ? rad_to_deg(v[i]) : v[i];
        const double limit = info.angle ? rad_to_deg(info.limit) : info.limit;
        const char* unit = info.angle ? " deg" : " R";
        std::string hint =
            "too long a time step, loads the blade cannot carry (a collective, chord or air "
            "density out of range), or inputs in the wrong unit";
        if constexpr (requires { std::string_view(Blade::divergence_hint); })
          hint = std::string(Blade::divergence_hint) + "; " + hint;
        if (coupling_.unconverged > 0)
          hint += "; the circulation solve did not converge in " +
                  std::to_string(coupling_.unconverged) + " of " +
                  std::to_string(coupling_.evaluations) +
                  " evaluations (coupling_iterations, coupling_tolerance)";
        throw divergence_error(
            "rotor_solver: blade " + std::to_string(k + 1) + " " + info.name + " = " +
            azimuth::detail::fmt(shown) + unit + " is beyond the limit of +-" +
            azimuth::detail::fmt(limit) + unit + " in revolution " +
            std::to_string(step / settings_.steps_per_revolution + 1) + " (step " +
            std::to_string(step) + ", t = " + azimuth::detail::fmt(t) +
            " s): the motion runs away. Possible causes: " + hint);
      }
    }
  }

  // The loads callable of the blade model: every blade's loads for every blade's poses at time
  // t. The first stage of a step is the snapshot already evaluated at the step's start (same
  // time, same poses, same wake): its loads are reused.
  void stage_loads(double t, std::span<const std::vector<section_pose>> poses,
                   std::span<std::vector<section_load>> out) {
    if (t == snap_.time && same_poses(poses, snap_)) {
      for (std::size_t k = 0; k < poses.size(); ++k) out[k] = snap_.blades[k].loads;
      return;
    }
    set_header(stage_, t);
    stage_.blades.resize(poses.size());
    for (std::size_t k = 0; k < poses.size(); ++k) {
      auto& b = stage_.blades[k];
      b.poses.assign(poses[k].begin(), poses[k].end());
      // initial guess of a circulation fixed point: the loads at the step's start
      if (b.loads.size() != b.poses.size()) b.loads = snap_.blades[k].loads;
      b.loads.resize(b.poses.size());
    }
    evaluate_loads(stage_, wake_state_);
    for (std::size_t k = 0; k < poses.size(); ++k) out[k] = stage_.blades[k].loads;
  }

  static bool same_poses(std::span<const std::vector<section_pose>> poses,
                         const rotor_snapshot& s) {
    if (poses.size() != s.blades.size()) return false;
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const auto& a = poses[k];
      const auto& b = s.blades[k].poses;
      if (a.size() != b.size()) return false;
      for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i].position != b[i].position || a[i].velocity != b[i].velocity ||
            a[i].span != b[i].span || a[i].chord != b[i].chord || a[i].normal != b[i].normal ||
            a[i].pitch != b[i].pitch || a[i].chord_length != b[i].chord_length ||
            a[i].width != b[i].width)
          return false;
    }
    return true;
  }

  void set_header(rotor_snapshot& s, double t) const {
    s.time = t;
    s.omega = controls_.rotor_speed(t);
    s.radius = blade_.planform().radius;
    s.number_of_blades = nb_;
    s.density = flight_.density * flight_.density_factor(t);
    s.freestream = flight_.freestream();
  }

  // Poses of every blade at time t from the current states; loads evaluated, or zeroed.
  void build_snapshot(rotor_snapshot& s, double t, bool with_loads) {
    set_header(s, t);
    s.blades.resize(static_cast<std::size_t>(nb_));
    for (int k = 0; k < nb_; ++k) {
      auto& b = s.blades[static_cast<std::size_t>(k)];
      blade_.poses(states_[static_cast<std::size_t>(k)], drive_of(k, t), b.poses);
      b.loads.resize(b.poses.size());
    }
    if (with_loads) {
      evaluate(s);
    } else {
      for (auto& b : s.blades)
        for (auto& l : b.loads) l = section_load{};
      s.thrust = 0;
    }
  }

  // Loads of the snapshot (poses set) and the integrated rotor loads of the current time.
  void evaluate(rotor_snapshot& s) {
    evaluate_loads(s, wake_state_);
    integrate_loads(s);
  }

  void evaluate_loads(rotor_snapshot& s, const wake_state_type& w) {
    evaluate_section_loads(wake_, w, wake_ws_, s, airfoil_, flight_.speed_of_sound, settings_.aero,
                           settings_.coupling, coupling_, loads_ws_);
  }

  void integrate_loads(rotor_snapshot& s) {
    rotor_loads r;
    for (const auto& b : s.blades)
      for (std::size_t i = 0; i < b.poses.size(); ++i) {
        const double w = b.poses[i].width;
        const vec3 f = w * b.loads[i].force;
        r.force += f;
        r.moment += b.poses[i].position.cross(f) + w * b.loads[i].moment;
      }
    r.thrust = r.force.z();
    r.torque = -r.moment.z();
    loads_ = r;
    s.thrust = r.thrust;
  }

  Blade blade_;
  Wake wake_;
  Airfoil airfoil_;
  Integrator integrator_;
  int nb_;
  controls controls_;
  flight_condition flight_;
  solver_settings settings_;
  std::vector<blade_state> states_;
  typename Blade::workspace ws_;
  wake_state_type wake_state_{};
  typename Wake::workspace wake_ws_;
  double t_ = 0;
  long step_ = 0;
  rotor_snapshot snap_;   // at t_: poses, loads, thrust (what observers see)
  rotor_snapshot end_;    // poses at t_ + dt for the wake's advance (scratch)
  rotor_snapshot stage_;  // the Runge-Kutta stage being evaluated (scratch)
  rotor_loads loads_;
  coupling_report coupling_;
  section_loads_workspace loads_ws_;
};

}  // namespace azimuth

// A fixed wing in steady translation through the free vortex particle wake: geometry, the time
// march and its lift and induced drag (shared by examples/wing and the tests).
#pragma once

#include <cmath>
#include <string>
#include <vector>

#include "azimuth/airfoil/thin_airfoil.hpp"
#include "azimuth/core/error.hpp"
#include "azimuth/geometry/planform.hpp"
#include "azimuth/solver/section_loads.hpp"
#include "azimuth/wake/free_wake.hpp"

namespace wing {

using namespace azimuth;

/// A wing case: planform, angle of attack, discretization, run length.
struct wing_case {
  std::string planform = "rectangular";  ///< rectangular | elliptic
  double aspect_ratio = 8;               ///< b^2 / S
  double alpha_deg = 5;                  ///< geometric angle of attack [deg]
  int stations = 40;                     ///< lifting-line strips (cosine spacing)
  double chords = 30;                    ///< distance flown [mean chords]
  int steps_per_chord = 4;               ///< time steps per mean chord of travel
  double speed = 10;                     ///< [m/s]
  double span = 1;                       ///< b [m]
  wake::vortex_particles_params wake{};  ///< free-wake parameters

  void validate() const {
    require(planform == "rectangular" || planform == "elliptic", "planform",
            "must be rectangular or elliptic, got '" + planform + "'");
    require(aspect_ratio >= 1 && aspect_ratio <= 100, "aspect_ratio",
            "must be in [1, 100], got " + azimuth::detail::fmt(aspect_ratio));
    require(std::abs(alpha_deg) < 20, "alpha_deg", "must be within +-20 deg (thin airfoil)");
    require(stations >= 4, "stations", "needs at least 4 strips");
    require_positive(chords, "chords");
    require(steps_per_chord >= 1, "steps_per_chord", "must be >= 1");
    require_positive(speed, "speed");
    require_positive(span, "span");
  }
  /// Mean chord S / b [m].
  double mean_chord() const { return span / aspect_ratio; }
  /// Local chord at spanwise y in [-b/2, b/2] [m].
  double chord(double y) const {
    const double c = mean_chord();
    if (planform == "rectangular") return c;
    const double e = std::max(0.0, 1.0 - sq(2 * y / span));
    return 4.0 / pi * c * std::sqrt(e);
  }
  long steps() const { return std::lround(chords * steps_per_chord); }
  double time_step() const { return mean_chord() / steps_per_chord / speed; }
};

/// One step of the run.
struct wing_sample {
  long step = 0;
  double distance_chords = 0;  ///< travel [mean chords]
  double cl = 0, cdi = 0;      ///< lift and induced drag coefficients on S = b^2 / AR
  std::size_t particles = 0;
};

/// The wing's section poses in its own frame (x downstream, y span, z up): quarter chord on
/// the y axis, cosine strips from tip to tip, the air coming along +x.
inline std::vector<section_pose> wing_poses(const wing_case& w) {
  std::vector<section_pose> out;
  const int n = w.stations;
  auto edge = [&](int i) { return -0.5 * w.span * std::cos(pi * i / n); };
  for (int i = 0; i < n; ++i) {
    const double a = edge(i), b = edge(i + 1), y = 0.5 * (a + b);
    section_pose p;
    p.position = vec3(0, y, 0);
    p.velocity = vec3::Zero();
    p.span = vec3::UnitY();
    p.chord = -vec3::UnitX();  // toward the leading edge, into the wind
    p.normal = vec3::UnitZ();  // span x chord
    p.pitch = deg_to_rad(w.alpha_deg);
    // chord at the strip's mid-point; an elliptic tip strip of zero chord would not lift
    p.chord_length = std::max(w.chord(y), 1e-6 * w.mean_chord());
    p.width = b - a;
    p.radius = y;
    out.push_back(p);
  }
  return out;
}

/// Lift and induced drag coefficients of the loads in s (density, free stream along +x).
inline wing_sample coefficients(const wing_case& w, const rotor_snapshot& s) {
  double lift = 0, drag = 0;
  for (std::size_t i = 0; i < s.blades[0].poses.size(); ++i) {
    const double dy = s.blades[0].poses[i].width;
    lift += dy * s.blades[0].loads[i].force.z();
    drag += dy * s.blades[0].loads[i].force.x();
  }
  const double q = 0.5 * s.density * sq(w.speed), area = sq(w.span) / w.aspect_ratio;
  wing_sample r;
  r.cl = lift / (q * area);
  r.cdi = drag / (q * area);
  return r;
}

/// Runs an impulsively started wing for w.chords mean chords with the free wake; on_step(sample,
/// wake state, snapshot) after every step. Returns the last sample.
template <class Kernel = vpm::winckelmans_leonard, class S = float, class OnStep>
wing_sample run_wing(const wing_case& w, OnStep&& on_step) {
  w.validate();
  airfoil::thin_airfoil foil;  // 2 pi, no drag: the force is lift in the local wind
  rotor_snapshot snap;
  snap.density = 1.225;
  snap.freestream = vec3(w.speed, 0, 0);
  snap.radius = 0.5 * w.span;
  snap.number_of_blades = 1;
  snap.blades.resize(1);
  snap.blades[0].poses = wing_poses(w);
  snap.blades[0].loads.assign(snap.blades[0].poses.size(), section_load{});
  const wake::vortex_particles<Kernel, S> wake(w.wake);
  typename wake::vortex_particles<Kernel, S>::state state;
  auto wws = wake.make_workspace();
  wake.initialize(state, wws, snap, [&](const auto&) -> const rotor_snapshot& { return snap; });
  coupling_settings cs;
  cs.iterations = 200;
  cs.tolerance = 1e-9;
  coupling_report rep;
  section_loads_workspace ws;
  const aero::blade_element_options aero{};
  const double sound = 1e9;  // incompressible
  evaluate_section_loads(wake, state, wws, snap, foil, sound, aero, cs, rep, ws);
  rotor_snapshot end = snap;
  const double dt = w.time_step();
  wing_sample last;
  for (long n = 0; n < w.steps(); ++n) {
    for (auto& l : end.blades[0].loads) l = section_load{};
    end.time = snap.time + dt;
    wake.advance(state, wws, dt, snap, end);
    snap.time += dt;
    evaluate_section_loads(wake, state, wws, snap, foil, sound, aero, cs, rep, ws);
    last = coefficients(w, snap);
    last.step = n + 1;
    last.distance_chords = double(n + 1) / w.steps_per_chord;
    last.particles = state.field.size();
    on_step(last, state, snap);
  }
  if (rep.unconverged > 0)
    throw divergence_error("wing: the circulation fixed point did not converge in " +
                           std::to_string(rep.unconverged) + " evaluations (residual " +
                           azimuth::detail::fmt(rep.max_residual) + ")");
  return last;
}

}  // namespace wing

// The hingeless rotor: blade::elastic_blade clamped at the root offset, run through rotor_solver.
// A stiff blade against the rigid blade with its flap and lag hinges locked at the same offset
// (an independent model: no degrees of freedom, the same strip aerodynamics), and the periodic
// hover state of a realistic blade against the beam's own steady-rotating (static) equilibrium
// under the loads the converged solver applies.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "azimuth/airfoil/thin_airfoil.hpp"
#include "azimuth/blade/elastic_blade.hpp"
#include "azimuth/blade/rigid_hinged.hpp"
#include "azimuth/control/trim.hpp"
#include "azimuth/integrate/generalized_alpha.hpp"
#include "azimuth/integrate/odeint.hpp"
#include "azimuth/solver/rotor_solver.hpp"
#include "azimuth/wake/frozen.hpp"

using namespace azimuth;

namespace {

// The Harris model rotor's planform (docs/elastic_blade.md), 12 strips, 4 blades.
constexpr double radius = 0.8321, chord = 0.0582, cutout = 0.16, offset = 0.0191;
constexpr double omega = 164.8;
constexpr int blades = 4;

geometry::planform planform() {
  geometry::planform p;
  p.radius = radius;
  p.root_cutout = cutout;
  p.chord = geometry::radial_function::constant(chord);
  p.twist = geometry::radial_function::linear(cutout, 0.0, radius, deg_to_rad(-9.14));
  p.stations = 12;
  return p;
}

blade::elastic_blade_params hingeless(double stiffness_scale) {
  blade::elastic_blade_params p;
  p.planform = planform();
  p.root = blade::blade_root::clamped;
  p.root_offset = offset;
  p.elements = 8;
  p.section.mass_per_length = 0.2;
  p.section.ei2 = 30;
  p.section.ei3 = 300;
  p.section.gj = 20;
  p.section.ea = 5e6;
  p.section.ga2 = 5e6;
  p.section.ga3 = 5e6;
  p.section.inertia = {0.2 * chord * chord / 12, 1e-6, 0.2 * chord * chord / 12};
  p.stiffness_scale = stiffness_scale;
  p.omega = omega;
  p.gravity = false;
  return p;
}

blade::rigid_hinged_params locked_rigid() {
  blade::rigid_hinged_params p;
  p.planform = planform();
  p.hub.flap_hinge_offset = offset;
  p.hub.lag_hinge_offset = offset;
  p.mass_per_length = geometry::radial_function::constant(0.2);
  p.mass_start = offset;
  p.flap.locked = true;
  p.lag.locked = true;
  p.gravity = false;
  return p;
}

airfoil::thin_airfoil foil() {
  airfoil::thin_airfoil a;
  a.lift_slope = 5.73;
  a.cd0 = 0.01;  // profile drag: torque, and some damping of the lag mode
  return a;
}

controls controls_of(double collective_deg, double b1_deg) {
  controls k;
  k.collective = deg_to_rad(collective_deg);
  k.b1_cyclic = deg_to_rad(b1_deg);
  k.omega = omega;
  return k;
}

flight_condition flight(double mu) {
  flight_condition f;
  f.shaft_tilt = deg_to_rad(-3.0);
  f.speed = mu * omega * radius / std::cos(f.shaft_tilt);
  f.density = 1.225;
  f.speed_of_sound = 340;
  f.gravity = standard_gravity;
  return f;
}

solver_settings settings() {
  solver_settings ss;
  ss.steps_per_revolution = 36;
  return ss;
}

trim_options periodic(double harmonic_tolerance) {
  trim_options to;  // no target: flown at the given controls
  to.harmonic_tolerance = harmonic_tolerance;
  to.max_revolutions = 60;
  return to;
}

}  // namespace

TEST_CASE("A stiff hingeless rotor is the rigid rotor with locked hinges", "[hingeless]") {
  // Every stiffness x 1000, 1 deg of cyclic, hover and mu = 0.2, uniform inflow. The elastic
  // deflections are small (tip: 3e-4 R of coning deflection in hover, 4.5e-4 R at mu = 0.2; the
  // tip twist 1e-8 rad), so the poses, and with them the strip loads, differ from those of the
  // undeformed rigid blade by about that fraction of the angle of attack: CT and CQ agree to
  // 2e-4 of their values (measured: 6e-5 and 3e-6 in hover, 3e-5 and 1e-5 at mu = 0.2). The hub
  // moment agrees to 1 % of its size: the stiff blade still flaps elastically at 1/rev
  // (tip_flap b1 = -0.9e-4 R in hover, -3.6e-4 R at mu = 0.2), and that flapping velocity
  // changes the angle of attack in quadrature with the cyclic forcing by that fraction of the
  // 1/rev pitch, which turns the hub moment by 0.4 % (hover) and 0.6 % (mu = 0.2): a pitching
  // moment where the rigid rotor has none (measured |dM| = 0.10 of 23 N m and 0.65 of 106 N m);
  // the roll moment and the torque agree to 1e-4. The time step does not enter: at 72 steps
  // per revolution the differences are the same to 1 %.
  for (const double mu : {0.0, 0.2}) {
    INFO("mu = " << mu);
    rotor_solver rigid(blade::rigid_hinged(locked_rigid()), wake::frozen<wake::uniform>(), foil(),
                       integrate::rk4{}, blades, controls_of(8, -1), flight(mu), settings());
    rotor_solver beam(blade::elastic_blade(hingeless(1000)), wake::frozen<wake::uniform>(), foil(),
                      integrate::generalized_alpha{}, blades, controls_of(8, -1), flight(mu),
                      settings());
    const auto r = run_to_periodic(rigid, periodic(deg_to_rad(0.002)));
    const auto e = run_to_periodic(beam, periodic(deg_to_rad(0.002)));
    REQUIRE(r.converged);
    REQUIRE(e.converged);
    const auto& a = r.last;
    const auto& b = e.last;
    INFO("CT rigid " << a.ct << " beam " << b.ct << "; CQ rigid " << a.cq << " beam " << b.cq);
    INFO("hub moment rigid " << a.hub_moment.transpose() << " beam " << b.hub_moment.transpose());
    REQUIRE(a.ct > 0.002);
    REQUIRE(std::abs(b.ct - a.ct) < 2e-4 * a.ct);
    REQUIRE(std::abs(b.cq - a.cq) < 2e-4 * a.cq);
    // the deflections are small, and the periodicity test covered them
    const auto* tf = b.find("tip_flap");
    REQUIRE(tf != nullptr);
    const double m = a.hub_moment.norm();
    REQUIRE(m > 10.0);  // a real hub moment [N m] (20 N m in hover, 100 N m at mu = 0.2)
    REQUIRE((b.hub_moment - a.hub_moment).norm() < 1e-2 * m);
    REQUIRE(std::abs(b.hub_moment.x() - a.hub_moment.x()) < 2e-4 * m);
    INFO("tip_flap mean " << tf->h.mean << " cos " << tf->h.cos << " sin " << tf->h.sin);
    REQUIRE(std::abs(tf->h.mean) < 6e-4);
  }
}

TEST_CASE("The periodic hover state of a hingeless rotor is the beam's steady equilibrium",
          "[hingeless][long]") {
  // [long]: not run in the sanitizer build (46 s there); the case above runs the hingeless
  // elastic blade in the rotor under the sanitizers.
  // A realistic stiffness: twice the assumed Harris blade's (flap EI 60 N m^2), 2.9 % of R of
  // tip deflection; hover at 8 deg of collective, uniform inflow. rotor_solver marches the four
  // blades from rest to periodicity; in hover the periodic state is steady in the rotating
  // frame, so it must be the beam's static equilibrium in the rotating frame
  // (hodges_beam::solve_static: centrifugal loads from the frame's rotation, Newton from the
  // undeformed blade, no time integration, no wake, no rotor solver) under the strip loads the
  // converged solver applies to blade 1, turned into the rotating frame and applied as dead
  // loads on the same strips. The tip flap deflection and the root flap moment agree within 1 %
  // (measured: 0.10 % and 0.015 %; docs/elastic_blade.md). At the assumed stiffness itself
  // (x 1) the harmonics keep changing by 0.05 deg per revolution over 200 revolutions (the
  // ringing lag mode below, with rho_inf 0.9 or 0.5); at x 3 they settle in 96.
  rotor_solver beam(blade::elastic_blade(hingeless(2)), wake::frozen<wake::uniform>(), foil(),
                    integrate::generalized_alpha{}, blades, controls_of(8, 0), flight(0),
                    settings());
  auto to = periodic(deg_to_rad(1e-4));
  to.max_revolutions = 150;  // 89 needed: the lag mode has only the profile drag's damping
  const auto res = run_to_periodic(beam, to);
  // the periodicity test converged, on observables that include the tip deflections
  REQUIRE(res.converged);
  for (const char* name : {"flap", "lag", "tip_flap", "tip_lag", "tip_twist"})
    REQUIRE(res.last.find(name) != nullptr);
  const auto& eb = beam.blade();
  const blade::hodges_beam& hb = eb.beam();
  const double e = eb.params().root_offset, len = hb.length();
  const auto& marched = beam.state(0).beam;

  // the loads of blade 1 in its rotating frame, per unit length, on the blade's strips
  const auto& loads = beam.snapshot().blades[0].loads;
  const mat3 rzt = rotation_z(beam.blade_azimuth(0)).transpose();
  std::vector<blade::load_station> strips;
  for (const auto& st : eb.stations()) strips.push_back({st.r - e, st.width});
  auto ws = hb.make_workspace(strips);
  auto dead = [&](double, std::span<const blade::station_pose>,
                  std::span<blade::station_load> out) {
    for (std::size_t j = 0; j < out.size(); ++j) {
      out[j].force = rzt * loads[j].force;
      out[j].moment = rzt * loads[j].moment;
    }
  };
  auto steady = hb.rest_state();
  hb.solve_static(steady, ws, 1.0, {}, dead);

  const double w_marched = hb.at(marched, len).position.z();
  const double w_steady = hb.at(steady, len).position.z();
  const double m_marched = hb.root_reaction(marched)[4];
  const double m_steady = hb.root_reaction(steady)[4];
  INFO("tip flap deflection: marched " << w_marched << " m, steady " << w_steady << " m");
  INFO("root flap moment: marched " << m_marched << " N m, steady " << m_steady << " N m");
  REQUIRE(w_steady > 0.01 * radius);  // a real elastic deflection
  REQUIRE(std::abs(w_marched - w_steady) < 0.01 * std::abs(w_steady));
  REQUIRE(std::abs(m_steady) > 1.0);
  REQUIRE(std::abs(m_marched - m_steady) < 0.01 * std::abs(m_steady));
  // The stations' poses the loads (and a free wake's lifting lines) were given are those of the
  // deformed line: positions on the steady solution's line.
  const auto& poses = beam.snapshot().blades[0].poses;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const double sk = eb.stations()[k].r - e;
    INFO("station " << k << " at s = " << sk << " m");
    REQUIRE(std::abs(poses[k].position.z() - hb.at(steady, sk).position.z()) <
            0.01 * std::abs(w_steady));
  }
  // and the solver's tip_flap observable is that deflection (the clamped root stays level)
  REQUIRE(res.last.find("tip_flap")->h.mean * radius == Approx(w_steady).epsilon(0.01));

  // The stations' velocities (inertial, seen in H) are the deformed line's: their part beyond
  // the rigid rotation Omega z x r is the rate of the marched positions in the rotating frame,
  // by central differences over the next two steps. The clamped blade's lag mode has only the
  // profile drag's damping: when the harmonics have settled it still rings at about 1.8/rev
  // (lag angle 0.02 to 0.13 deg, halving in about 100 revolutions; flap +-0.005 deg), which the
  // revolution harmonics hardly see and which gives the stations elastic velocities of 0.2 m/s at
  // the tip. Central differences of a 1.8/rev motion at 10 deg per step err by (1.8 Omega
  // dt)^2 / 6 = 1.6 % (measured: up to 3 %, the scheme's velocities not being exactly the rate of
  // its displacements); required: 5 % of the elastic velocity at every station. A velocity in the
  // wrong frame or without the rotation would be off by 100 %.
  const double dt = 2 * pi / omega / 36;
  const auto rotating = [&](const section_pose& sp, double psi) {
    return vec3(rotation_z(psi).transpose() * sp.position);
  };
  const double psi0 = beam.blade_azimuth(0);
  const auto before = poses;  // at t (a copy: the snapshot moves on)
  beam.step();
  const auto mid = beam.snapshot().blades[0].poses;  // at t + dt
  const double psi_mid = beam.blade_azimuth(0);
  beam.step();
  const auto after = beam.snapshot().blades[0].poses;  // at t + 2 dt
  const double psi_after = beam.blade_azimuth(0);
  double largest = 0;
  for (std::size_t k = 0; k < mid.size(); ++k) {
    const vec3 elastic = rotation_z(psi_mid).transpose() *
                         (mid[k].velocity - omega * vec3::UnitZ().cross(mid[k].position));
    const vec3 rate = (rotating(after[k], psi_after) - rotating(before[k], psi0)) / (2 * dt);
    INFO("station " << k << ": elastic velocity " << elastic.transpose()
                    << ", rate of the positions " << rate.transpose() << " m/s");
    REQUIRE((elastic - rate).norm() < 0.05 * rate.norm() + 1e-4);
    largest = std::max(largest, rate.norm());
  }
  REQUIRE(largest > 0.01);  // the check has something to check (the ringing lag mode)
}

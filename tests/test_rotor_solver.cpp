// Rotor solver: hover momentum inflow and thrust vs blade-element/momentum closed forms, trim,
// loads integration, divergence detection.
#include <catch2/catch.hpp>

#include "azimuth/airfoil/thin_airfoil.hpp"
#include "azimuth/blade/rigid_hinged.hpp"
#include "azimuth/blade/rigid_hinged_start.hpp"
#include "azimuth/control/trim.hpp"
#include "azimuth/integrate/odeint.hpp"
#include "azimuth/solver/observers.hpp"
#include "azimuth/solver/rotor_solver.hpp"
#include "azimuth/wake/frozen.hpp"

using namespace azimuth;

// One source of truth for the blade count: the solver's constructor argument. The hub has none
// (a hub of 2 and a solver of 4 used to run with 4).
template <class H>
concept has_blade_count = requires(const H& h) {
  h.number_of_blades;
};
static_assert(!has_blade_count<geometry::hub>);
static_assert(!has_blade_count<blade::rigid_hinged_params>);

namespace {
blade::rigid_hinged_params hover_blade(int stations = 100) {
  blade::rigid_hinged_params p;
  p.planform.radius = 2.0;
  p.planform.root_cutout = 0.0;
  p.planform.chord = geometry::radial_function::constant(0.1);
  p.planform.twist = geometry::radial_function::linear(0, 0, 2.0, deg_to_rad(-8));
  p.planform.stations = stations;
  p.hub.flap_hinge_offset = p.hub.lag_hinge_offset = 0.0;
  p.mass_per_length = geometry::radial_function::constant(1.0);
  p.lag.locked = true;
  p.gravity = false;
  return p;
}
}  // namespace

TEST_CASE("hover: thrust and momentum inflow agree with blade-element momentum theory",
          "[solver][hover]") {
  // uniform inflow, linear aero, no cut-out: CT = sigma a / 2 (theta0/3 + theta_tw/4 - lambda/2)
  // and lambda = sqrt(CT/2) solved together (quadratic in sqrt(CT)).
  const double a = 5.7, omega = 40, theta0 = deg_to_rad(10), thtw = deg_to_rad(-8);
  controls c;
  c.collective = theta0;
  c.reference = collective_reference::zero_twist;
  c.omega = omega;
  flight_condition f;
  f.density = 1.2;
  f.speed_of_sound = 1e9;
  f.gravity = 0;
  solver_settings ss;
  ss.aero.small_angle = true;
  airfoil::thin_airfoil foil;
  foil.lift_slope = a;
  wake::frozen_params wp;
  wp.relaxation_revs = 0.2;
  const int nb = 3;
  rotor_solver solver(blade::rigid_hinged(hover_blade()), wake::frozen<wake::uniform>(wp), foil,
                      integrate::rk4{}, nb, c, f, ss);
  trim_options to;
  to.harmonic_tolerance = deg_to_rad(1e-5);
  const auto r = run_to_periodic(solver, to);
  REQUIRE(r.converged);
  const double sigma = nb * 0.1 / (pi * 2.0);
  // sqrt(CT) = s: CT = k1 - k2 s with k1 = sigma a/2 (th0/3 + tw/4), k2 = sigma a / (4 sqrt 2)
  const double k1 = sigma * a / 2 * (theta0 / 3 + thtw / 4), k2 = sigma * a / (4 * std::sqrt(2.0));
  const double s = (-k2 + std::sqrt(k2 * k2 + 4 * k1)) / 2;
  const double ct_ref = s * s;
  // coning tilts the lift by cos(beta0) (~0.1% here): the closed form assumes small angles
  CHECK(r.last.ct == Approx(ct_ref).epsilon(2e-3));
  CHECK(solver.wake_state().lambda_0 == Approx(std::sqrt(r.last.ct / 2)).epsilon(1e-4));
  // the hover flapping is axisymmetric
  CHECK(std::abs(r.last.flap().a1) < 1e-9);
  CHECK(std::abs(r.last.flap().b1) < 1e-9);
  // coning: nu = 1 hover closed form beta0 = gamma (theta0/8 + theta_tw/10 - lambda/6)
  const auto& bl = solver.blade();
  const double gamma =
      f.density * a * 0.1 * std::pow(2.0, 4) / bl.moments_about_flap_hinge().second_moment;
  const double lam = std::sqrt(r.last.ct / 2);
  CHECK(r.last.flap().beta0 == Approx(gamma * (theta0 / 8 + thtw / 10 - lam / 6)).epsilon(3e-3));
  // rotor loads: thrust and torque are what the per-blade section loads add up to, summed here
  // independently (thrust from the normal force, torque from the in-plane force's arm about the
  // shaft) over every station of the current snapshot
  double thrust = 0, torque = 0;
  for (const auto& b : solver.snapshot().blades)
    for (std::size_t i = 0; i < b.poses.size(); ++i) {
      const auto& pose = b.poses[i];
      const vec3 f = pose.width * b.loads[i].force;
      const vec3 radial(pose.position.x(), pose.position.y(), 0);
      const vec3 ahead = vec3::UnitZ().cross(radial.normalized());  // direction of rotation
      thrust += f.z();
      torque += radial.norm() * -f.dot(ahead) - pose.width * b.loads[i].moment.z();
    }
  CHECK(solver.loads().thrust == Approx(thrust).epsilon(1e-12));
  CHECK(solver.loads().torque == Approx(torque).epsilon(1e-12));
  // and the torque is momentum theory's induced torque: with uniform inflow, no drag, no pitching
  // moment and small-angle strips, each station's in-plane force is (UP/UT) L with
  // UP = lambda Omega R cos(beta0), so Q = lambda R T exactly (coning included): CQ = lambda CT
  const double ct = solver.loads().thrust / (f.density * pi * std::pow(2.0, 2) * sq(omega * 2.0));
  const double cq = solver.loads().torque / (f.density * pi * std::pow(2.0, 3) * sq(omega * 2.0));
  // (at one instant within 1e-4: the flapping transient's residual beta' ~ 1e-7 rad/rev adds to
  // UP; over the revolution it averages out)
  CHECK(cq == Approx(solver.wake_state().lambda_0 * ct).epsilon(1e-4));
  CHECK(r.last.cq == Approx(r.last.ct * solver.wake_state().lambda_0).epsilon(1e-6));
}

TEST_CASE("trim to a target CT/sigma converges to the target", "[solver][trim]") {
  const double omega = 40;
  controls c;
  c.collective = deg_to_rad(4);
  c.b1_cyclic = deg_to_rad(-1);
  c.omega = omega;
  flight_condition f;
  f.density = 1.2;
  f.speed = 0.1 * omega * 2.0;
  f.shaft_tilt = deg_to_rad(-2);
  auto p = hover_blade(24);
  p.hub.flap_hinge_offset = p.hub.lag_hinge_offset = 0.08;
  p.planform.root_cutout = 0.3;
  p.lag.locked = false;
  p.lag.damper = 20;
  p.gravity = true;
  airfoil::thin_airfoil foil;
  foil.lift_slope = 5.7;
  foil.cd0 = 0.01;
  rotor_solver solver(blade::rigid_hinged(p), wake::frozen<wake::drees>(), foil, integrate::rk4{},
                      4, c, f);
  trim_options to;
  to.target_ct_over_sigma = 0.07;
  to.lift_slope = 5.7;
  blade::quasi_static_start(solver, to);
  const auto r = run_to_periodic(solver, to);
  REQUIRE(r.converged);
  CHECK(r.last.ct_over_sigma == Approx(0.07).margin(2e-5));
  CHECK(r.last.collective > deg_to_rad(4));
  CHECK(r.last.cq > 0);
}

TEST_CASE("a blade that blows up stops with a divergence_error, not NaN", "[solver][errors]") {
  // an absurd Lock number with 8 steps per revolution makes explicit RK4 unstable
  auto p = hover_blade(10);
  p.mass_per_length = geometry::radial_function::constant(1e-6);
  controls c;
  c.collective = deg_to_rad(8);
  c.omega = 40;
  flight_condition f;
  solver_settings ss;
  ss.steps_per_revolution = 8;
  rotor_solver solver(blade::rigid_hinged(p), wake::frozen<wake::uniform>(),
                      airfoil::thin_airfoil{}, integrate::rk4{}, 2, c, f, ss);
  REQUIRE_THROWS_AS(
      [&] {
        for (int i = 0; i < 2000; ++i) solver.step();
      }(),
      divergence_error);
}

TEST_CASE("invalid controls, flight condition and settings are rejected", "[errors]") {
  auto make = [](controls c, flight_condition f, solver_settings s) {
    rotor_solver solver(blade::rigid_hinged(hover_blade(8)), wake::frozen<wake::uniform>(),
                        airfoil::thin_airfoil{}, integrate::rk4{}, 2, c, f, s);
  };
  controls c;
  c.omega = 30;
  flight_condition f;
  solver_settings s;
  auto bad_c = c;
  bad_c.omega = 0;
  CHECK_THROWS_WITH(make(bad_c, f, s), Catch::Contains("controls.omega"));
  auto bad_f = f;
  bad_f.density = -1;
  CHECK_THROWS_WITH(make(c, bad_f, s), Catch::Contains("flight_condition.density"));
  bad_f = f;
  bad_f.shaft_tilt = deg_to_rad(95);
  CHECK_THROWS_WITH(make(c, bad_f, s), Catch::Contains("flight_condition.shaft_tilt"));
  auto bad_s = s;
  bad_s.steps_per_revolution = 3;
  CHECK_THROWS_WITH(make(c, f, bad_s), Catch::Contains("solver_settings.steps_per_revolution"));
}

TEST_CASE("a spin-up and density ramp end in the same periodic state as a direct start",
          "[solver][ramps]") {
  const double omega = 40;
  auto p = hover_blade(16);
  p.hub.flap_hinge_offset = p.hub.lag_hinge_offset = 0.1;
  p.planform.root_cutout = 0.3;
  p.lag.locked = false;
  p.lag.damper = 30;
  // a soft lag spring keeps the lag response to the hub's angular acceleration moderate (an
  // articulated blade on a free lag hinge would swing onto its lag stop in a fast spin-up)
  p.lag.spring = 0.3 * 2.29 * omega * omega;
  controls c;
  c.collective = deg_to_rad(6);
  c.b1_cyclic = deg_to_rad(-1);
  c.omega = omega;
  flight_condition f;
  f.density = 1.2;
  f.speed = 0.08 * omega * 2.0;
  f.gravity = 0;  // a blade at rest would fall onto its (unmodelled) droop stop
  airfoil::thin_airfoil foil;
  foil.cd0 = 0.01;
  trim_options to;
  to.harmonic_tolerance = deg_to_rad(1e-4);
  to.max_revolutions = 200;
  rotor_solver direct(blade::rigid_hinged(p), wake::frozen<wake::drees>(), foil, integrate::rk4{},
                      3, c, f);
  const auto a = run_to_periodic(direct, to);
  auto cr = c;
  cr.spinup_time = 8 * 2 * pi / omega;
  auto fr = f;
  fr.density_ramp_time = 2 * 2 * pi / omega;
  rotor_solver ramped(blade::rigid_hinged(p), wake::frozen<wake::drees>(), foil, integrate::rk4{},
                      3, cr, fr);
  double max_lag_during_ramp = -1;
  while (ramped.time() < cr.spinup_time) {
    ramped.step();
    max_lag_during_ramp = std::max(max_lag_during_ramp, ramped.state(0)[2]);
  }
  CHECK(max_lag_during_ramp > 0);  // the accelerating hub drags the blades: they lag
  CHECK(max_lag_during_ramp < 0.2);
  const auto b = run_to_periodic(ramped, to);
  REQUIRE(a.converged);
  REQUIRE(b.converged);
  CHECK(std::abs(rad_to_deg(a.last.flap().beta0 - b.last.flap().beta0)) < 1e-3);
  CHECK(std::abs(rad_to_deg(a.last.flap().a1 - b.last.flap().a1)) < 1e-3);
  CHECK(std::abs(rad_to_deg(a.last.flap().b1 - b.last.flap().b1)) < 1e-3);
  CHECK(a.last.ct == Approx(b.last.ct).epsilon(1e-4));
}

TEST_CASE("observers: the time-history CSV holds one valid row per step", "[solver][io]") {
  controls c;
  c.collective = deg_to_rad(6);
  c.omega = 30;
  flight_condition f;
  rotor_solver solver(blade::rigid_hinged(hover_blade(8)), wake::frozen<wake::uniform>(),
                      airfoil::thin_airfoil{}, integrate::rk4{}, 2, c, f);
  const std::string path = "test_rotor_solver_history.csv";
  std::vector<double> beta2;
  {
    auto w = time_history_writer::for_blade<blade::rigid_hinged>(path, 2);
    progress_reporter progress(40, solver.settings().steps_per_revolution, 1000);
    run_steps(solver, 40, w, progress,
              [&](const auto& s) { beta2.push_back(rad_to_deg(s.observe(1)[0])); });
  }
  const auto t = io::read_csv(path);
  REQUIRE(t.rows.size() == 40);
  REQUIRE(t.header.size() == 5 + 2 * 2);
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    CHECK(t.number(i, "step") == static_cast<double>(i + 1));
    CHECK(t.number(i, "flap2_deg") == Approx(beta2[i]).epsilon(1e-7));
  }
  CHECK(t.number(39, "t") == Approx(solver.time()).epsilon(1e-9));
  std::remove(path.c_str());
}

TEST_CASE("reverse flow at high advance ratio: loads stay finite and alpha wraps past 90 deg",
          "[solver][reverse-flow]") {
  const double omega = 40;
  auto p = hover_blade(30);
  p.planform.root_cutout = 0.1;
  p.hub.flap_hinge_offset = p.hub.lag_hinge_offset = 0.05;
  controls c;
  c.collective = deg_to_rad(6);
  c.b1_cyclic = deg_to_rad(4);  // forward cyclic trims the rolling tendency a little
  c.omega = omega;
  flight_condition f;
  f.speed = 0.45 * omega * 2.0;
  f.shaft_tilt = deg_to_rad(-6);
  f.density = 1.2;
  f.gravity = 0;
  airfoil::thin_airfoil foil;
  foil.alpha_stall = deg_to_rad(14);
  foil.cd0 = 0.01;
  rotor_solver solver(blade::rigid_hinged(p), wake::frozen<wake::drees>(), foil, integrate::rk4{},
                      4, c, f);
  trim_options to;
  to.max_revolutions = 60;
  const auto r = run_to_periodic(solver, to);
  REQUIRE(r.converged);
  bool saw_reverse = false;
  for (int i = 0; i < solver.settings().steps_per_revolution; ++i) {
    solver.step();
    for (const auto& b : solver.snapshot().blades)
      for (const auto& l : b.loads) {
        REQUIRE(l.force.allFinite());
        if (l.ut < 0 && std::abs(l.up) < 0.5 * std::abs(l.ut)) {
          saw_reverse = true;
          CHECK(std::abs(l.alpha) > pi / 2);  // the air comes from the trailing edge
        }
      }
  }
  CHECK(saw_reverse);
  CHECK(r.last.ct > 0);
}

TEST_CASE("adaptive Dormand-Prince and fixed-step RK4 give the same periodic flapping",
          "[solver][integrators]") {
  controls c;
  c.collective = deg_to_rad(6);
  c.b1_cyclic = deg_to_rad(-1);
  c.omega = 40;
  flight_condition f;
  f.speed = 0.15 * 40 * 2.0;
  f.density = 1.2;
  auto p = hover_blade(16);
  p.hub.flap_hinge_offset = p.hub.lag_hinge_offset = 0.06;
  p.planform.root_cutout = 0.2;
  auto run = [&](auto integ) {
    rotor_solver solver(blade::rigid_hinged(p), wake::frozen<wake::drees>(),
                        airfoil::thin_airfoil{}, integ, 3, c, f);
    trim_options to;
    to.harmonic_tolerance = deg_to_rad(1e-5);
    return run_to_periodic(solver, to);
  };
  const auto a = run(integrate::rk4{});
  const auto b = run(integrate::dopri5{1e-11, 1e-9});
  REQUIRE(a.converged);
  REQUIRE(b.converged);
  CHECK(rad_to_deg(std::abs(a.last.flap().beta0 - b.last.flap().beta0)) < 1e-4);
  CHECK(rad_to_deg(std::abs(a.last.flap().a1 - b.last.flap().a1)) < 1e-4);
  CHECK(rad_to_deg(std::abs(a.last.flap().b1 - b.last.flap().b1)) < 1e-4);
}

TEST_CASE("a runaway lag stops with a divergence error naming blade, degree and revolution",
          "[solver][guards]") {
  // Flap locked, lag free without damper, spring or offset: nothing restores the lag (nu_z = 0)
  // and the in-plane drag winds it up. Periodicity judged on the flap alone used to report
  // `converged` at revolution 3 while the lag ran 1.3 -> 24 -> 516 deg.
  auto p = hover_blade(12);
  p.flap.locked = true;
  p.lag.locked = false;
  p.lag.damper = 0;
  controls c;
  c.collective = deg_to_rad(8);
  c.omega = 30;
  flight_condition f;
  f.speed = 6;
  rotor_solver solver(blade::rigid_hinged(p), wake::frozen<wake::uniform>(),
                      airfoil::thin_airfoil{}, integrate::rk4{}, 2, c, f);
  trim_options to;
  to.max_revolutions = 60;
  try {
    const auto r = run_to_periodic(solver, to);
    // periodicity covers the lag harmonics: a run that has not stopped must not be "converged"
    FAIL("no divergence error; converged = " << r.converged << ", lag0 = "
                                             << rad_to_deg(r.last.lag().beta0) << " deg");
  } catch (const divergence_error& e) {
    const std::string what = e.what();
    INFO(what);
    CHECK(what.find("blade ") != std::string::npos);
    CHECK(what.find(" lag = ") != std::string::npos);
    CHECK(what.find("revolution ") != std::string::npos);
  }
}

TEST_CASE("periodicity covers every observable: a slowly settling lag delays convergence",
          "[solver][guards]") {
  // A lightly damped lag mode under steady flap: the flap harmonics settle within a few
  // revolutions, the lag's only later. run_to_periodic must wait for the lag.
  auto p = hover_blade(12);
  p.lag.locked = false;
  p.hub.flap_hinge_offset = p.hub.lag_hinge_offset = 0.1;
  p.planform.root_cutout = 0.1;  // no strips inboard of the hinges
  p.lag.damper = 0.02;           // a few percent of critical
  controls c;
  c.collective = deg_to_rad(6);
  c.omega = 30;
  flight_condition f;
  f.gravity = 0;
  rotor_solver solver(blade::rigid_hinged(p), wake::frozen<wake::uniform>(),
                      airfoil::thin_airfoil{}, integrate::rk4{}, 2, c, f);
  trim_options to;
  to.max_revolutions = 400;
  std::vector<analysis::revolution_summary> revs;
  const auto r = run_to_periodic(solver, to, [&](const auto& s) { revs.push_back(s); });
  REQUIRE(r.converged);
  REQUIRE(revs.size() >= 2);
  // at the stop, consecutive revolutions agree in the lag harmonics as well as the flap ones
  const auto& a = revs[revs.size() - 2];
  const auto& b = revs.back();
  const auto lag = observable_role::lead_lag, flap = observable_role::flapping;
  CHECK(analysis::harmonic_change(a.find(lag)->h, b.find(lag)->h) <= to.harmonic_tolerance);
  CHECK(analysis::harmonic_change(a.find(flap)->h, b.find(flap)->h) <= to.harmonic_tolerance);
  // and the flap alone had settled much earlier than the stop
  std::size_t flap_settled = revs.size();
  for (std::size_t i = 1; i < revs.size(); ++i)
    if (analysis::harmonic_change(revs[i - 1].find(flap)->h, revs[i].find(flap)->h) <=
        to.harmonic_tolerance) {
      flap_settled = i + 1;
      break;
    }
  CHECK(flap_settled + 5 < revs.size());
}

TEST_CASE("the start-up passes solve the hover momentum balance, with and without losses",
          "[solver][guards][start]") {
  // High solidity (sigma = 0.127) at a moderate collective: d momentum / d lambda_0 < -1, so the
  // plain substitution lambda_0 <- momentum(CT(lambda_0)) of the start-up passes oscillated with
  // growing amplitude (lambda_0 = -0.058 after 4 passes, -0.072 after 10, with the tip loss,
  // against +0.0456 periodic). The initial lambda_0 must be the periodic one within 1% (the blade
  // starts unconed: the low Lock number, 4.4, keeps the coning's effect on thrust ~0.1%).
  auto p = hover_blade(40);
  p.planform.root_cutout = 0.3;
  p.planform.chord = geometry::radial_function::constant(0.2);
  p.hub.flap_hinge_offset = p.hub.lag_hinge_offset = 0.05;
  p.mass_per_length = geometry::radial_function::constant(2.0);
  controls c;
  c.collective = deg_to_rad(6);
  c.omega = 40;
  flight_condition f;
  f.density = 1.2;
  airfoil::thin_airfoil foil;
  foil.lift_slope = 5.7;
  for (int loss = 0; loss < 4; ++loss) {
    wake::frozen_params wp;
    wp.tip_loss = (loss & 1) != 0;
    wp.root_loss = (loss & 2) != 0;
    wp.root_cutout = 0.15;
    rotor_solver solver(blade::rigid_hinged(p), wake::frozen<wake::uniform>(wp), foil,
                        integrate::rk4{}, 4, c, f);
    const double initial = solver.wake_state().lambda_0;
    std::vector<double> ct;
    const auto r =
        run_to_periodic(solver, trim_options{}, [&](const auto& s) { ct.push_back(s.ct); });
    INFO("tip loss " << wp.tip_loss << ", root loss " << wp.root_loss << ": initial lambda_0 "
                     << initial << ", periodic " << solver.wake_state().lambda_0);
    REQUIRE(r.converged);
    CHECK(initial == Approx(solver.wake_state().lambda_0).epsilon(0.01));
    // and the first revolution flies the final thrust already (it was twice as large)
    CHECK(ct.front() == Approx(r.last.ct).epsilon(0.02));
  }
}

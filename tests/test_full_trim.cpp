// Full trim (collective and both cyclics, Newton on the periodic solution) against the classical
// closed-form flapping solution (physics.md §2) and against itself through the hub moments.
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <cmath>

#include "azimuth/airfoil/thin_airfoil.hpp"
#include "azimuth/blade/rigid_hinged.hpp"
#include "azimuth/control/full_trim.hpp"
#include "azimuth/integrate/odeint.hpp"
#include "azimuth/solver/rotor_solver.hpp"
#include "azimuth/wake/frozen.hpp"

using namespace azimuth;

namespace {

// The closed-form trim to zero first-harmonic flapping (Gessow-Myers / Johnson, physics.md §2:
// e = 0, constant lift slope a, no root cut-out, no tip loss, uniform inflow lambda, small
// angles, first harmonic). With beta1c = beta1s = 0 the flapping equations give
//   (1 + mu^2/2) theta1c / 8 = mu beta0 / 6
//   (1 + 3 mu^2/2) theta1s / 8 + mu theta0 / 3 + mu theta_tw / 4 - mu lambda / 4 = 0
//   nu^2 beta0 = gamma [theta0 (1 + mu^2)/8 + theta_tw (1 + 5 mu^2/6)/10 + mu theta1s/6 - lambda/6]
// and the thrust CT = (sigma a / 2)[theta0 (1 + 3 mu^2/2)/3 + theta_tw (1 + mu^2)/4
// + mu theta1s / 2 - lambda / 2]: for a CT target, a 2x2 system in (theta0, theta1s), then beta0
// and theta1c. theta = theta0 + theta_tw x + theta1c cos psi + theta1s sin psi, x = r/R.
struct closed_form_trim {
  double theta0, theta1c, theta1s, beta0;
};

closed_form_trim zero_flapping_trim(double ct, double sigma_a, double gamma, double nu2, double mu,
                                    double lambda, double thtw) {
  const double m2 = mu * mu;
  Eigen::Matrix2d a;
  Eigen::Vector2d b;
  a << (1 + 1.5 * m2) / 3, mu / 2,  //
      mu / 3, (1 + 1.5 * m2) / 8;
  b << 2 * ct / sigma_a - thtw * (1 + m2) / 4 + lambda / 2,  //
      -mu * thtw / 4 + mu * lambda / 4;
  const Eigen::Vector2d x = a.fullPivLu().solve(b);
  const double th0 = x(0), th1s = x(1);
  const double beta0 =
      gamma / nu2 *
      (th0 * (1 + m2) / 8 + thtw * (1 + 5 * m2 / 6) / 10 + mu * th1s / 6 - lambda / 6);
  const double th1c = 4.0 / 3.0 * mu * beta0 / (1 + m2 / 2);
  return {th0, th1c, th1s, beta0};
}

struct rotor_setup {
  double gamma = 6, a = 5.73, chord = 0.06, radius = 1, omega = 20, rho = 1.2;
  double thtw = deg_to_rad(-6);
  double ib() const { return rho * a * chord * std::pow(radius, 4) / gamma; }
};

// Blades under the closed form's assumptions (small-angle strip theory, e = 0, no cut-out, no
// gravity, incompressible), a flap spring giving nu^2 = 1 + spring.
auto make_solver(const rotor_setup& r, double mu, double spring, const wake::frozen_params& wp,
                 double shaft_tilt = 0, int blades = 1) {
  blade::rigid_hinged_params p;
  p.planform.radius = r.radius;
  p.planform.root_cutout = 0;
  p.planform.chord = geometry::radial_function::constant(r.chord);
  p.planform.twist = geometry::radial_function::linear(0, 0, r.radius, r.thtw);
  p.planform.stations = 50;
  p.mass_per_length = geometry::radial_function::constant(3 * r.ib() / std::pow(r.radius, 3));
  p.lag.locked = true;
  p.gravity = false;
  p.flap.spring = spring * r.ib() * r.omega * r.omega;
  controls c;
  c.collective = deg_to_rad(6);
  c.reference = collective_reference::zero_twist;
  c.omega = r.omega;
  flight_condition f;
  f.shaft_tilt = shaft_tilt;
  f.speed = mu * r.omega * r.radius / std::cos(shaft_tilt);
  f.density = r.rho;
  f.speed_of_sound = 1e9;
  f.gravity = 0;
  solver_settings ss;
  ss.steps_per_revolution = 72;
  ss.aero.small_angle = true;
  airfoil::thin_airfoil foil;
  foil.lift_slope = r.a;
  return rotor_solver(blade::rigid_hinged(p), wake::frozen<wake::uniform>(wp), foil,
                      integrate::rk4{}, blades, c, f, ss);
}

full_trim_options tight_options(trim_target target, double ct_over_sigma) {
  full_trim_options o;
  o.target = target;
  o.ct_over_sigma = ct_over_sigma;
  o.ct_tolerance = 1e-6;
  o.flapping_tolerance = deg_to_rad(5e-4);
  o.moment_tolerance = 1e-7;
  o.periodic.harmonic_tolerance = deg_to_rad(1e-4);
  o.periodic.load_tolerance = 1e-7;
  o.periodic.max_revolutions = 60;
  return o;
}

}  // namespace

TEST_CASE("full trim to zero flapping gives the closed-form cyclics (uniform inflow)", "[trim]") {
  const rotor_setup r;
  const double sigma = r.chord / (pi * r.radius);
  const double cts = 0.04;
  for (double mu : {0.1, 0.15}) {
    for (double spring : {0.0, 0.12}) {
      // fixed uniform inflow: the closed form's lambda exactly
      wake::frozen_params wp;
      wp.thrust_coupled = false;
      wp.fixed_lambda_i = 0.02;
      auto solver = make_solver(r, mu, spring, wp);
      const auto res = full_trim(solver, tight_options(trim_target::thrust_and_flapping, cts));
      INFO("mu " << mu << " spring " << spring << ": " << res.iterations << " iterations, "
                 << res.jacobians << " Jacobians, " << res.revolutions << " revolutions");
      REQUIRE(res.converged);
      CHECK(rad_to_deg(std::abs(res.last.flap().a1)) < 1e-3);
      CHECK(rad_to_deg(std::abs(res.last.flap().b1)) < 1e-3);
      const auto ref = zero_flapping_trim(cts * sigma, sigma * r.a, r.gamma, 1 + spring, mu,
                                          wp.fixed_lambda_i, r.thtw);
      const double th1c = -res.control.a1_cyclic, th1s = -res.control.b1_cyclic;
      INFO("theta1c " << rad_to_deg(th1c) << " vs " << rad_to_deg(ref.theta1c) << ", theta1s "
                      << rad_to_deg(th1s) << " vs " << rad_to_deg(ref.theta1s) << ", theta0 "
                      << rad_to_deg(res.control.collective) << " vs " << rad_to_deg(ref.theta0)
                      << ", beta0 " << rad_to_deg(res.last.flap().beta0) << " vs "
                      << rad_to_deg(ref.beta0) << " deg");
      // the closed form drops the higher harmonics and O(beta^2) kinematics (physics.md §2)
      CHECK(rad_to_deg(std::abs(th1c - ref.theta1c)) < 0.01);
      CHECK(rad_to_deg(std::abs(th1s - ref.theta1s)) < 0.01);
      CHECK(rad_to_deg(std::abs(res.control.collective - ref.theta0)) < 0.01);
      CHECK(rad_to_deg(std::abs(res.last.flap().beta0 - ref.beta0)) < 0.01);
    }
  }
}

TEST_CASE(
    "full trim with momentum (thrust-coupled) uniform inflow matches the closed form at the "
    "solved inflow",
    "[trim]") {
  const rotor_setup r;
  const int blades = 4;
  const double sigma = blades * r.chord / (pi * r.radius), cts = 0.04, mu = 0.12;
  wake::frozen_params wp;
  wp.relaxation_revs = 0.25;
  auto solver = make_solver(r, mu, 0.0, wp, deg_to_rad(-4), blades);
  const auto res = full_trim(solver, tight_options(trim_target::thrust_and_flapping, cts));
  REQUIRE(res.converged);
  // Glauert's momentum inflow of the trimmed thrust is the closed form's uniform lambda (total:
  // free stream through the tilted disc plus induced); four blades leave only a small 4/rev
  // thrust ripple, filtered by the inflow lag
  const double lambda = solver.wake_state().lambda();
  const auto ref = zero_flapping_trim(cts * sigma, sigma * r.a, r.gamma, 1.0, mu, lambda, r.thtw);
  const double th1c = -res.control.a1_cyclic, th1s = -res.control.b1_cyclic;
  INFO("lambda " << lambda << ": theta1c " << rad_to_deg(th1c) << " vs " << rad_to_deg(ref.theta1c)
                 << ", theta1s " << rad_to_deg(th1s) << " vs " << rad_to_deg(ref.theta1s)
                 << " deg, " << res.iterations << " iterations");
  CHECK(rad_to_deg(std::abs(th1c - ref.theta1c)) < 0.01);
  CHECK(rad_to_deg(std::abs(th1s - ref.theta1s)) < 0.01);
  CHECK(rad_to_deg(std::abs(res.control.collective - ref.theta0)) < 0.01);
}

TEST_CASE(
    "mean hub moments of a spring-restrained rotor: the spring's (N/2) K beta_1, and the "
    "moment trim",
    "[trim]") {
  // With no hinge offset the hub transmits the flap spring's moment and the locked lag root's
  // moment; averaged over a revolution the inertial moments vanish, so the mean aerodynamic hub
  // moment equals the mean root moment. The spring's part, from beta = beta0 - a1 cos - b1 sin
  // (Harris) and the spring moment -K beta about each blade's flap axis, is
  //   Mx = -(N/2) K b1,   My = (N/2) K a1   (frame H).
  // The lag root moment (the blade's torque, about an axis tilted by the flap angle) adds terms
  // of order Q beta, small against a stiff spring.
  const rotor_setup r;
  const int blades = 2;
  const double spring = 1.0, cts = 0.04, mu = 0.12;
  const double k = spring * r.ib() * r.omega * r.omega;
  wake::frozen_params wp;
  wp.thrust_coupled = false;
  wp.fixed_lambda_i = 0.02;
  auto s0 = make_solver(r, mu, spring, wp, 0, blades);
  const auto thrust = full_trim(s0, tight_options(trim_target::thrust, cts));
  REQUIRE(thrust.converged);
  const auto& h = thrust.last;
  const double mx = -blades / 2.0 * k * h.flap().b1, my = blades / 2.0 * k * h.flap().a1;
  INFO("a1 " << rad_to_deg(h.flap().a1) << " b1 " << rad_to_deg(h.flap().b1) << " deg: Mx "
             << h.hub_moment.x() << " vs spring " << mx << ", My " << h.hub_moment.y()
             << " vs spring " << my << " N m");
  // (the lag-root part is 0.1% here)
  CHECK(h.hub_moment.x() == Approx(mx).epsilon(0.005));
  CHECK(h.hub_moment.y() == Approx(my).epsilon(0.005));

  auto s1 = make_solver(r, mu, spring, wp, 0, blades);
  const auto flap = full_trim(s1, tight_options(trim_target::thrust_and_flapping, cts));
  auto s2 = make_solver(r, mu, spring, wp, 0, blades);
  const auto hub = full_trim(s2, tight_options(trim_target::thrust_and_hub_moments, cts));
  REQUIRE(flap.converged);
  REQUIRE(hub.converged);
  INFO("hub-moment trim: a1 " << rad_to_deg(hub.last.flap().a1) << " b1 "
                              << rad_to_deg(hub.last.flap().b1) << " deg, A1 "
                              << rad_to_deg(hub.control.a1_cyclic) << " vs "
                              << rad_to_deg(flap.control.a1_cyclic) << ", B1 "
                              << rad_to_deg(hub.control.b1_cyclic) << " vs "
                              << rad_to_deg(flap.control.b1_cyclic) << " deg; moments "
                              << hub.last.hub_moment.x() << ", " << hub.last.hub_moment.y());
  // zero mean hub moment leaves only the lag-root part: flapping of 1e-4 deg, against 0.6 deg
  // untrimmed
  CHECK(rad_to_deg(std::hypot(hub.last.flap().a1, hub.last.flap().b1)) < 1e-3);
  CHECK(rad_to_deg(std::abs(hub.control.a1_cyclic - flap.control.a1_cyclic)) < 1e-3);
  CHECK(rad_to_deg(std::abs(hub.control.b1_cyclic - flap.control.b1_cyclic)) < 1e-3);
}

TEST_CASE("full trim options are validated and a singular Jacobian is reported", "[trim]") {
  full_trim_options o;
  o.target = trim_target::thrust;
  CHECK_THROWS_AS(o.validate(), parameter_error);  // no thrust target
  o.ct = 0.005;
  o.ct_over_sigma = 0.08;
  CHECK_THROWS_AS(o.validate(), parameter_error);  // both
  o.ct.reset();
  o.validate();
  o.stall_ratio = 1.5;
  CHECK_THROWS_AS(o.validate(), parameter_error);
  CHECK(parse_trim_target("thrust_and_flapping") == trim_target::thrust_and_flapping);
  CHECK_FALSE(parse_trim_target("thrust_and_flap"));

  // no spring and no offset: the mean hub moments do not depend on the cyclic
  const rotor_setup r;
  wake::frozen_params wp;
  wp.thrust_coupled = false;
  wp.fixed_lambda_i = 0.03;
  auto s = make_solver(r, 0.1, 0.0, wp);
  auto opt = tight_options(trim_target::thrust_and_hub_moments, 0.07);
  opt.moment_tolerance = 1e-3;  // reached or not, the Jacobian is singular
  opt.hub_mx = 1.0;
  CHECK_THROWS_AS(full_trim(s, opt), parameter_error);
}

// Time-marched rigid flapping vs the classical closed-form first-harmonic solution (physics.md §2).
#include <catch2/catch.hpp>

#include "azimuth/airfoil/thin_airfoil.hpp"
#include "azimuth/blade/rigid_hinged.hpp"
#include "azimuth/control/trim.hpp"
#include "azimuth/integrate/odeint.hpp"
#include "azimuth/solver/rotor_solver.hpp"
#include "azimuth/wake/frozen.hpp"

using namespace azimuth;

namespace {

struct closed_form {
  double beta0, beta1c, beta1s, ct;
};

// Gessow-Myers / Johnson: e = 0, constant lift slope, no root cut-out, no tip loss, uniform
// inflow, small angles, first harmonic; nu^2 includes a hinge spring. Solved as a 3x3 system.
closed_form classical(double gamma, double nu2, double mu, double lambda, double th0, double thtw,
                      double th1c, double th1s, double sigma_a) {
  Eigen::Matrix3d a;
  Eigen::Vector3d b;
  const double m2 = mu * mu;
  // unknowns (beta0, beta1c, beta1s)
  a << nu2 / gamma, 0, 0,                           //
      mu / 6, (nu2 - 1) / gamma, (1 + m2 / 2) / 8,  //
      0, -(1 - m2 / 2) / 8, (nu2 - 1) / gamma;
  b << th0 * (1 + m2) / 8 + thtw * (1 + 5 * m2 / 6) / 10 + mu * th1s / 6 - lambda / 6,
      (1 + m2 / 2) * th1c / 8,
      (1 + 1.5 * m2) * th1s / 8 + mu * th0 / 3 + mu * thtw / 4 - mu * lambda / 4;
  const Eigen::Vector3d x = a.fullPivLu().solve(b);
  const double ct =
      sigma_a / 2 * (th0 * (1 + 1.5 * m2) / 3 + thtw * (1 + m2) / 4 + mu * th1s / 2 - lambda / 2);
  return {x(0), x(1), x(2), ct};
}

}  // namespace

TEST_CASE("the 3x3 closed form reduces to the nu = 1 explicit expressions", "[closed-form]") {
  const double mu = 0.15, lam = 0.04, th0 = 0.1, tw = -0.08, t1c = 0.01, t1s = -0.03;
  const auto s = classical(8, 1, mu, lam, th0, tw, t1c, t1s, 0.5);
  CHECK(s.beta1s == Approx(t1c - 4.0 / 3 * mu * s.beta0 / (1 + mu * mu / 2)).epsilon(1e-12));
  CHECK(s.beta1c ==
        Approx(-(8.0 / 3 * mu * th0 + 2 * mu * tw - 2 * mu * lam + (1 + 1.5 * mu * mu) * t1s) /
               (1 - mu * mu / 2))
            .epsilon(1e-12));
}

TEST_CASE("time-marched flapping matches the closed form under its assumptions (mu = 0, 0.1, 0.2)",
          "[closed-form]") {
  const double gamma = 8, a = 5.73, chord = 0.06, radius = 1, omega = 20, rho = 1.2;
  const double ib = rho * a * chord * std::pow(radius, 4) / gamma;
  const double lambda = 0.02, th0 = deg_to_rad(8), thtw = deg_to_rad(-4);
  const double th1c = deg_to_rad(0.5), th1s = deg_to_rad(-1.0);
  for (double kspring : {0.0, 0.15}) {
    for (double mu : {0.0, 0.1, 0.2}) {
      blade::rigid_hinged_params p;
      p.planform.radius = radius;
      p.planform.root_cutout = 0;
      p.planform.chord = geometry::radial_function::constant(chord);
      p.planform.twist = geometry::radial_function::linear(0, 0, radius, thtw);
      p.planform.stations = 200;
      p.mass_per_length = geometry::radial_function::constant(3 * ib / std::pow(radius, 3));
      p.lag.locked = true;
      p.gravity = false;
      p.flap.spring = kspring * ib * omega * omega;  // nu^2 = 1 + kspring
      const blade::rigid_hinged blade(p);
      REQUIRE(blade.moments_about_flap_hinge().second_moment == Approx(ib).epsilon(1e-10));
      wake::frozen_params wp;
      wp.thrust_coupled = false;
      wp.fixed_lambda_i = lambda;
      controls c;
      c.collective = th0;
      c.reference = collective_reference::zero_twist;
      c.a1_cyclic = -th1c;  // theta = theta0 - A1 cos - B1 sin
      c.b1_cyclic = -th1s;
      c.omega = omega;
      flight_condition f;
      f.speed = mu * omega * radius;
      f.density = rho;
      f.speed_of_sound = 1e9;  // incompressible
      f.gravity = 0;
      solver_settings ss;
      ss.steps_per_revolution = 180;
      ss.aero.small_angle = true;
      airfoil::thin_airfoil foil;
      foil.lift_slope = a;
      rotor_solver solver(blade, wake::frozen<wake::uniform>(wp), foil, integrate::rk4{}, 1, c, f,
                          ss);
      trim_options to;
      to.max_revolutions = 60;
      to.harmonic_tolerance = deg_to_rad(1e-6);
      const auto res = run_to_periodic(solver, to);
      REQUIRE(res.converged);
      const double sigma = chord / (pi * radius);
      const auto ref = classical(gamma, 1 + kspring, mu, lambda, th0, thtw, th1c, th1s, sigma * a);
      const auto& h = res.last.flap();
      INFO("mu = " << mu << " spring " << kspring << ": beta0 " << rad_to_deg(h.beta0) << " vs "
                   << rad_to_deg(ref.beta0) << ", beta1c " << rad_to_deg(h.beta1c()) << " vs "
                   << rad_to_deg(ref.beta1c) << ", beta1s " << rad_to_deg(h.beta1s()) << " vs "
                   << rad_to_deg(ref.beta1s) << ", CT " << res.last.ct << " vs " << ref.ct);
      // The closed form drops O(beta^2) kinematics (cos beta in UT: 0.1% of beta0 here) and,
      // for mu > 0, the higher harmonics (0.013 deg, ~1% of beta1, at mu = 0.2, gamma = 8, per
      // test_flapping_harmonic_balance);
      // the harmonic-balance test checks the linear problem itself far tighter.
      const double tol = mu == 0 ? 4e-3 : 1.5e-2;  // deg, flapping of ~1-3 deg
      CHECK(rad_to_deg(std::abs(h.beta0 - ref.beta0)) < tol);
      CHECK(rad_to_deg(std::abs(h.beta1c() - ref.beta1c)) < tol);
      CHECK(rad_to_deg(std::abs(h.beta1s() - ref.beta1s)) < tol);
      CHECK(res.last.ct == Approx(ref.ct).epsilon(6e-3));
    }
  }
}

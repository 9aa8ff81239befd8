// run_to_periodic's windowed periodicity (trim_options::averaging_revolutions) on a stand-in
// solver whose revolutions are known by construction: stationary scatter, a slow drift, a trim.
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <catch2/catch.hpp>

#include "azimuth/control/controls.hpp"
#include "azimuth/control/trim.hpp"
#include "azimuth/geometry/planform.hpp"

using namespace azimuth;

namespace {

// A rotor stand-in with what run_to_periodic asks of a solver. Each revolution r flies
// beta(psi) = beta0_r - a1 cos psi with beta0_r = beta0 + drift (r - 1) + sd_beta0 n_r
// (n_r standard normal, a fixed seed), and a thrust that is linear in the collective plus a
// scatter: T_r = t_slope (theta - theta_zero) + sd_thrust m_r. The values of each revolution are
// also kept, so a test can compute the window statistics itself.
struct stand_in_solver {
  struct blade_type {
    static constexpr std::array<observable_info, 1> observables{
        {{"flap", true, 1.0, observable_role::flapping}}};
    geometry::planform p;
    const geometry::planform& planform() const { return p; }
  };
  struct settings_type {
    int steps_per_revolution = 36;
  };

  double beta0 = deg_to_rad(3.0), a1 = deg_to_rad(0.5), drift = 0, sd_beta0 = deg_to_rad(0.05);
  double t_slope = 4000, theta_zero = deg_to_rad(1.0), sd_thrust = 0;  // [N/rad], [rad], [N]
  blade_type b;
  settings_type set;
  controls c;
  flight_condition f;
  long step_ = 0;
  double t_ = 0;
  std::mt19937 rng{12345};
  std::normal_distribution<double> normal{0.0, 1.0};
  double beta0_rev = 0, thrust_rev = 0;
  // the values flown, revolution by revolution
  std::vector<double> beta0_of_rev, ct_sigma_of_rev, collective_of_rev;
  struct loads_type {  // what run_to_periodic reads of rotor_solver's rotor_loads
    double thrust = 0, torque = 0;
    vec3 force = vec3::Zero(), moment = vec3::Zero();
  } l;

  stand_in_solver() {
    b.p.radius = 1.0;
    b.p.chord = geometry::radial_function::constant(0.08);
    c.omega = 100;
    c.collective = deg_to_rad(6.0);
  }
  int number_of_blades() const { return 4; }
  const blade_type& blade() const { return b; }
  const settings_type& settings() const { return set; }
  const controls& control() const { return c; }
  void set_controls(const controls& x) { c = x; }
  const flight_condition& flight() const { return f; }
  long step_index() const { return step_; }
  double time() const { return t_; }
  double sigma() const { return geometry::solidity(b.p, number_of_blades()); }
  double blade_azimuth(int k) const {
    const int n = set.steps_per_revolution;
    return 2 * pi * static_cast<double>(step_ % n) / n + 2 * pi * k / number_of_blades();
  }
  void step() {
    const int n = set.steps_per_revolution;
    if (step_ % n == 0) {  // a new revolution begins
      const double r = static_cast<double>(step_ / n);
      beta0_rev = beta0 + drift * r + sd_beta0 * normal(rng);
      thrust_rev = t_slope * (c.collective - theta_zero) + sd_thrust * normal(rng);
      beta0_of_rev.push_back(beta0_rev);
      collective_of_rev.push_back(c.collective);
      ct_sigma_of_rev.push_back(
          analysis::thrust_coefficient(thrust_rev, f.density, c.omega, b.p.radius) / sigma());
    }
    ++step_;
    t_ = static_cast<double>(step_) * 2 * pi / (c.omega * n);
    l.thrust = thrust_rev;
    l.torque = 0.1 * thrust_rev;
  }
  std::array<double, 1> observe(int k) const {
    return {beta0_rev - a1 * std::cos(blade_azimuth(k))};
  }
  const loads_type& loads() const { return l; }
};

double sample_mean(const std::vector<double>& v, std::size_t from, std::size_t n) {
  double s = 0;
  for (std::size_t i = from; i < from + n; ++i) s += v[i];
  return s / static_cast<double>(n);
}

double sample_sd(const std::vector<double>& v, std::size_t from, std::size_t n) {
  const double m = sample_mean(v, from, n);
  double s = 0;
  for (std::size_t i = from; i < from + n; ++i) s += (v[i] - m) * (v[i] - m);
  return std::sqrt(s / static_cast<double>(n - 1));
}

}  // namespace

TEST_CASE(
    "windows of 5 revolutions converge on a flow with scatter, on the window's own mean "
    "and scatter",
    "[trim][periodicity]") {
  // beta0 scatters by 0.05 deg from revolution to revolution, the tolerance is 0.02 deg:
  // revolution against revolution, a run stops (if ever) on two draws that happen to agree
  trim_options to;
  to.max_revolutions = 60;
  to.harmonic_tolerance = deg_to_rad(0.02);
  stand_in_solver s;
  to.averaging_revolutions = 5;
  const auto r = run_to_periodic(s, to);
  REQUIRE(r.converged);
  REQUIRE(r.revolutions % 5 == 0);
  REQUIRE(r.revolutions >= 10);
  CHECK(r.averaged_revolutions == 5);
  // last = the mean of the last five revolutions flown, scatter = their sample deviation,
  // computed here from the values the stand-in drew
  const auto from = static_cast<std::size_t>(r.revolutions - 5);
  CHECK(r.last.flap().beta0 == Approx(sample_mean(s.beta0_of_rev, from, 5)).epsilon(1e-9));
  CHECK(r.scatter.flap().beta0 == Approx(sample_sd(s.beta0_of_rev, from, 5)).epsilon(1e-6));
  CHECK(r.last.flap().a1 == Approx(s.a1).epsilon(1e-9));
  CHECK(r.scatter.flap().a1 == Approx(0).margin(1e-12));
  // and the mean is the true one within 3 standard errors of a five-revolution mean
  CHECK(std::abs(r.last.flap().beta0 - s.beta0) <= 3 * s.sd_beta0 / std::sqrt(5.0));
}

TEST_CASE("windowed periodicity: a drift larger than the scatter is not taken for convergence",
          "[trim][periodicity]") {
  stand_in_solver s;
  // 0.05 deg per revolution: 0.25 deg from one window of 5 to the next, twice the criterion's
  // bound for this scatter (2 sqrt(2 s^2 / 5) with s about 0.09 deg, drift and noise together)
  s.drift = deg_to_rad(0.05);
  trim_options to;
  to.max_revolutions = 60;
  to.harmonic_tolerance = deg_to_rad(0.02);
  to.averaging_revolutions = 5;
  const auto r = run_to_periodic(s, to);
  CHECK_FALSE(r.converged);
  CHECK(r.revolutions == 60);
  // with a tolerance above the drift per window (0.25 deg) the same run converges
  to.harmonic_tolerance = deg_to_rad(0.5);
  stand_in_solver s2;
  s2.drift = deg_to_rad(0.05);
  CHECK(run_to_periodic(s2, to).converged);
}

TEST_CASE(
    "windowed trim: the collective is updated once per window and lands on the target "
    "thrust within the scatter",
    "[trim][periodicity]") {
  stand_in_solver s;
  s.sd_thrust = 20;  // [N] against about 350 N at the target
  trim_options to;
  to.max_revolutions = 80;
  to.harmonic_tolerance = deg_to_rad(0.02);
  to.averaging_revolutions = 4;
  const double target = 0.08;
  to.target_ct_over_sigma = target;
  const auto r = run_to_periodic(s, to);
  REQUIRE(r.converged);
  REQUIRE(r.revolutions % 4 == 0);
  // the collective is constant within each window of 4 revolutions, and changed between the
  // first windows (the start is half a degree off the trim)
  for (std::size_t i = 0; i < s.collective_of_rev.size(); ++i)
    CHECK(s.collective_of_rev[i] == s.collective_of_rev[i - i % 4]);
  CHECK(s.collective_of_rev[4] != s.collective_of_rev[0]);
  const auto from = static_cast<std::size_t>(r.revolutions - 4);
  CHECK(r.last.ct_over_sigma == Approx(sample_mean(s.ct_sigma_of_rev, from, 4)).epsilon(1e-9));
  const double se = sample_sd(s.ct_sigma_of_rev, from, 4) / 2;
  CHECK(std::abs(r.last.ct_over_sigma - target) <= std::max(to.ct_tolerance, 2 * se) * (1 + 1e-9));
  // the true trim collective of the stand-in: T = target CT sigma rho pi R^2 (Omega R)^2
  const double t_target = target * s.sigma() * s.f.density * pi * std::pow(s.c.omega, 2);
  const double theta_true = s.theta_zero + t_target / s.t_slope;
  CHECK(std::abs(r.collective - theta_true) <= 3 * s.sd_thrust / s.t_slope);
  CHECK(r.last.collective == Approx(r.collective).epsilon(1e-12));  // no update after the window
}

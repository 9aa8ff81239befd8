// Harmonic-balance reference for the periodic linear flap equation of a rigid articulated blade,
// and the library's time-marched flapping compared with it (physics.md §2).
//
// The reference is derived and coded here, independently of the library's aerodynamics and blade
// code. Nondimensional: x = r/R, psi = Omega t, ' = d/dpsi, velocities over Omega R, hinge offset
// e and root cut-out x0 >= e as fractions of R.
//
// Blade: rigid, flap hinge at e with a spring k, mass outboard of the hinge with
// I = integral m (r-e)^2 dr and S = integral m (r-e) dr. Small-angle flap equation (Lagrange,
// physics.md §2, plus the spring):
//     I Omega^2 (beta'' + nu^2 beta) = M,      nu^2 = 1 + e R S / I + k / (I Omega^2).
// Classical linear strip theory, uniform total inflow lambda (positive down), advance ratio mu:
//     UT = x + mu sin psi,   UP = lambda + (x - e) beta' + mu beta cos psi,
//     theta = theta0 + theta_tw x + theta1c cos psi + theta1s sin psi,
//     L = 1/2 rho c a (Omega R)^2 (UT^2 theta - UT UP)   (CL = a (theta - UP/UT) on 1/2 rho UT^2 c)
// and the flap moment about the hinge M = R^2 integral_{x0}^{1} (x - e) L dx. With the Lock number
// gamma = rho a c R^4 / I, M / (I Omega^2) = (gamma/2) integral (x - e) (UT^2 theta - UT UP) dx.
// Collecting the beta' and beta terms gives a linear ODE with periodic coefficients,
//     beta'' + C(psi) beta' + K(psi) beta = F(psi),
//     C = (gamma/2) integral (x-e)^2 UT dx                     aerodynamic damping, degree 1 in psi
//     K = nu^2 + (gamma/2) mu cos psi integral (x-e) UT dx     from mu beta cos psi in UP, degree 2
//     F = (gamma/2) integral (x-e) (UT^2 theta - UT lambda) dx  degree 3 (UT^2 times the cyclic)
// (trigonometric polynomials in psi). The radial integrands are polynomials in x of degree <= 4, so
// Gauss-Legendre with >= 3 points integrates them exactly; the library's strips use the midpoint
// rule, O(1/N^2), and the reference accepts either rule so like can be compared with like.
//
// Harmonic balance: beta = b0 + sum_{n=1..N} (bnc cos n psi + bns sin n psi); the residual is
// projected (Galerkin) on 1, cos n psi, sin n psi, n <= N, with the periodic trapezoid rule on
// M = 4N + 16 points. That rule is exact for trigonometric polynomials of degree < M and every
// integrand has degree <= 2N + 3, so the (2N+1) x (2N+1) real system is the exact harmonic
// balance; the only truncation is beta's harmonics above N, which fall off faster than
// geometrically (each one is driven by the previous through O(gamma mu) coefficients against the
// n^2 of beta''), so N = 16 is exact to round-off (checked below by N = 12 vs 20 and the residual).
#include <catch2/catch.hpp>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

#include "azimuth/airfoil/thin_airfoil.hpp"
#include "azimuth/blade/rigid_hinged.hpp"
#include "azimuth/control/trim.hpp"
#include "azimuth/integrate/odeint.hpp"
#include "azimuth/solver/rotor_solver.hpp"
#include "azimuth/wake/frozen.hpp"

using namespace azimuth;

namespace {

// ---------------------------------------------------------------------------------------------
// The reference (no library aerodynamics or blade code below this line until the library runs).

/// A radial quadrature rule on [x0, 1]: nodes and weights.
struct radial_rule {
  std::vector<double> x, w;
};

/// Gauss-Legendre rule with n nodes on [a, b] (Newton on P_n from the Chebyshev-like guess).
radial_rule gauss_legendre(int n, double a, double b) {
  auto legendre = [n](double z) {  // (P_n(z), P_n'(z)) by the three-term recurrence
    double p0 = 1, p1 = z;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    return std::pair{p1, n * (z * p1 - p0) / (z * z - 1)};
  };
  radial_rule q;
  for (int i = 0; i < n; ++i) {
    double z = std::cos(pi * (i + 0.75) / (n + 0.5));
    for (int it = 0; it < 100; ++it) {
      const auto [p, dp] = legendre(z);
      const double dz = p / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    const double dp = legendre(z).second;
    q.x.push_back(0.5 * (a + b) + 0.5 * (b - a) * z);
    q.w.push_back((b - a) / ((1 - z * z) * dp * dp));
  }
  return q;
}

/// Midpoint rule with n equal strips on [a, b] (the library's uniform stations).
radial_rule midpoint(int n, double a, double b) {
  radial_rule q;
  const double h = (b - a) / n;
  for (int i = 0; i < n; ++i) {
    q.x.push_back(a + (i + 0.5) * h);
    q.w.push_back(h);
  }
  return q;
}

/// The linear flap problem (angles in rad, lengths over R).
struct flap_problem {
  double gamma = 8;   ///< Lock number rho a c R^4 / I
  double nu2 = 1;     ///< flap frequency squared, per rev
  double e = 0;       ///< hinge offset
  double x0 = 0;      ///< root cut-out (>= e)
  double mu = 0;      ///< advance ratio
  double lambda = 0;  ///< total inflow ratio, positive down
  double th0 = 0, thtw = 0, th1c = 0, th1s = 0;
};

struct periodic_coefficients {
  double c, k, f;
};

/// C(psi), K(psi), F(psi) of beta'' + C beta' + K beta = F by the radial rule q.
periodic_coefficients coefficients_at(const flap_problem& p, const radial_rule& q, double psi) {
  const double s = std::sin(psi), c = std::cos(psi);
  const double th_psi = p.th0 + p.th1c * c + p.th1s * s;
  double ic = 0, ik = 0, f = 0;
  for (std::size_t i = 0; i < q.x.size(); ++i) {
    const double x = q.x[i], w = q.w[i];
    const double ut = x + p.mu * s, arm = x - p.e, theta = th_psi + p.thtw * x;
    ic += w * arm * arm * ut;
    ik += w * arm * ut;
    f += w * arm * (ut * ut * theta - ut * p.lambda);
  }
  const double g2 = 0.5 * p.gamma;
  return {g2 * ic, p.nu2 + g2 * p.mu * c * ik, g2 * f};
}

/// A truncated Fourier series beta(psi) = sum_n cosine[n] cos n psi + sine[n] sin n psi.
struct flap_series {
  std::vector<double> cosine, sine;  // index n = 0..N; sine[0] = 0

  int harmonics() const { return static_cast<int>(cosine.size()) - 1; }
  /// d-th derivative (d = 0, 1, 2) at psi.
  double value(double psi, int d = 0) const {
    double v = 0;
    for (int n = 0; n <= harmonics(); ++n) {
      const double arg = n * psi + d * 0.5 * pi, scale = std::pow(n, d);
      v += scale * (cosine[static_cast<std::size_t>(n)] * std::cos(arg) +
                    sine[static_cast<std::size_t>(n)] * std::sin(arg));
    }
    return v;
  }
  double coefficient_cos(int n) const {
    return n <= harmonics() ? cosine[static_cast<std::size_t>(n)] : 0.0;
  }
  double coefficient_sin(int n) const {
    return n <= harmonics() ? sine[static_cast<std::size_t>(n)] : 0.0;
  }
};

/// Basis function i of the harmonic-balance space and its first two derivatives at psi:
/// i = 0: 1; i = 2n - 1: cos n psi; i = 2n: sin n psi.
void basis(int i, double psi, double& v, double& dv, double& ddv) {
  if (i == 0) {
    v = 1;
    dv = ddv = 0;
    return;
  }
  const int n = (i + 1) / 2;
  const double c = std::cos(n * psi), s = std::sin(n * psi);
  if (i % 2 == 1) {
    v = c, dv = -n * s, ddv = -n * n * c;
  } else {
    v = s, dv = n * c, ddv = -n * n * s;
  }
}

/// Periodic solution of beta'' + C beta' + K beta = F with N harmonics (Galerkin harmonic
/// balance, exact projections: see the header).
flap_series harmonic_balance(const flap_problem& p, const radial_rule& q, int harmonics) {
  const int size = 2 * harmonics + 1, m = 4 * harmonics + 16;
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(size, size);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(size);
  std::vector<double> v(static_cast<std::size_t>(size)), dv(v), ddv(v);
  for (int j = 0; j < m; ++j) {
    const double psi = 2 * pi * j / m;
    const auto co = coefficients_at(p, q, psi);
    for (int i = 0; i < size; ++i) {
      const auto k = static_cast<std::size_t>(i);
      basis(i, psi, v[k], dv[k], ddv[k]);
    }
    for (int r = 0; r < size; ++r) {
      const auto kr = static_cast<std::size_t>(r);
      b(r) += v[kr] * co.f;
      for (int s = 0; s < size; ++s) {
        const auto ks = static_cast<std::size_t>(s);
        a(r, s) += v[kr] * (ddv[ks] + co.c * dv[ks] + co.k * v[ks]);
      }
    }
  }
  const Eigen::VectorXd x = a.fullPivLu().solve(b);
  flap_series out;
  out.cosine.assign(static_cast<std::size_t>(harmonics) + 1, 0.0);
  out.sine.assign(static_cast<std::size_t>(harmonics) + 1, 0.0);
  out.cosine[0] = x(0);
  for (int n = 1; n <= harmonics; ++n) {
    out.cosine[static_cast<std::size_t>(n)] = x(2 * n - 1);
    out.sine[static_cast<std::size_t>(n)] = x(2 * n);
  }
  return out;
}

/// max |beta'' + C beta' + K beta - F| / max |F| on a fine psi grid, C, K, F evaluated afresh.
double relative_residual(const flap_problem& p, const radial_rule& q, const flap_series& h) {
  double res = 0, scale = 0;
  const int n = 2000;
  for (int j = 0; j < n; ++j) {
    const double psi = 2 * pi * (j + 0.37) / n;
    const auto co = coefficients_at(p, q, psi);
    res = std::max(
        res, std::abs(h.value(psi, 2) + co.c * h.value(psi, 1) + co.k * h.value(psi, 0) - co.f));
    scale = std::max(scale, std::abs(co.f));
  }
  return res / scale;
}

/// Largest difference of the harmonics 0..n_max of two series [rad].
double max_harmonic_difference(const flap_series& a, const flap_series& b, int n_max) {
  double d = 0;
  for (int n = 0; n <= n_max; ++n)
    d = std::max({d, std::abs(a.coefficient_cos(n) - b.coefficient_cos(n)),
                  std::abs(a.coefficient_sin(n) - b.coefficient_sin(n))});
  return d;
}

/// First-harmonic amplitude scale sqrt(beta0^2 + beta1c^2 + beta1s^2) [rad].
double amplitude(const flap_series& h) {
  return std::sqrt(h.coefficient_cos(0) * h.coefficient_cos(0) +
                   h.coefficient_cos(1) * h.coefficient_cos(1) +
                   h.coefficient_sin(1) * h.coefficient_sin(1));
}

/// Gessow-Myers / Johnson 3x3 first-harmonic closed form (e = 0, x0 = 0), as in
/// test_flapping_closed_form.cpp: (beta0, beta1c, beta1s) as a one-harmonic series.
flap_series classical(const flap_problem& p) {
  Eigen::Matrix3d a;
  Eigen::Vector3d b;
  const double mu = p.mu, m2 = mu * mu, g = p.gamma, nu2 = p.nu2;
  a << nu2 / g, 0, 0,                           //
      mu / 6, (nu2 - 1) / g, (1 + m2 / 2) / 8,  //
      0, -(1 - m2 / 2) / 8, (nu2 - 1) / g;
  b << p.th0 * (1 + m2) / 8 + p.thtw * (1 + 5 * m2 / 6) / 10 + mu * p.th1s / 6 - p.lambda / 6,
      (1 + m2 / 2) * p.th1c / 8,
      (1 + 1.5 * m2) * p.th1s / 8 + mu * p.th0 / 3 + mu * p.thtw / 4 - mu * p.lambda / 4;
  const Eigen::Vector3d x = a.fullPivLu().solve(b);
  return {{x(0), x(1)}, {0.0, x(2)}};
}

// ---------------------------------------------------------------------------------------------
// The library, time-marched under the reference's assumptions.

struct marched {
  flap_series h;  // harmonics 0..3 of the last revolution
  int revolutions = 0;
  bool converged = false;
  double change_vs_summary = 0;  // |harmonics of the extra revolution - run_to_periodic's last|
};

/// rigid_hinged + frozen uniform inflow + thin airfoil + RK4, small-angle strip theory, one
/// blade, lag locked, no gravity; `spring_ratio` = k / (I Omega^2).
marched march_library(const flap_problem& p, double spring_ratio, int stations,
                      int steps_per_revolution) {
  const double a = 5.73, chord = 0.06, radius = 1, omega = 20, rho = 1.2;
  const double ib = rho * a * chord * std::pow(radius, 4) / p.gamma;
  const double e = p.e * radius, span = radius - e;
  blade::rigid_hinged_params bp;
  bp.planform.radius = radius;
  bp.planform.root_cutout = p.x0 * radius;
  bp.planform.chord = geometry::radial_function::constant(chord);
  bp.planform.twist = geometry::radial_function::linear(0, 0, radius, p.thtw);
  bp.planform.stations = stations;
  bp.hub.flap_hinge_offset = bp.hub.lag_hinge_offset = e;
  bp.mass_start = e;
  bp.mass_per_length = geometry::radial_function::constant(3 * ib / std::pow(span, 3));
  bp.lag.locked = true;
  bp.gravity = false;
  bp.flap.spring = spring_ratio * ib * omega * omega;
  const blade::rigid_hinged blade(bp);
  // I = m (R-e)^3 / 3, S = m (R-e)^2 / 2, nu^2 = 1 + e S / I + k / (I Omega^2).
  REQUIRE(blade.moments_about_flap_hinge().second_moment == Approx(ib).epsilon(1e-12));
  REQUIRE(blade.moments_about_flap_hinge().first_moment == Approx(1.5 * ib / span).epsilon(1e-12));
  REQUIRE(blade.flap_frequency_squared(omega) == Approx(p.nu2).epsilon(1e-12));
  wake::frozen_params wp;
  wp.thrust_coupled = false;
  wp.fixed_lambda_i = p.lambda;
  controls c;
  c.collective = p.th0;
  c.reference = collective_reference::zero_twist;
  c.a1_cyclic = -p.th1c;  // theta = theta0 - A1 cos - B1 sin
  c.b1_cyclic = -p.th1s;
  c.omega = omega;
  flight_condition f;
  f.speed = p.mu * omega * radius;
  f.shaft_tilt = 0;
  f.density = rho;
  f.speed_of_sound = 1e9;  // incompressible
  f.gravity = 0;
  solver_settings ss;
  ss.steps_per_revolution = steps_per_revolution;
  ss.aero.small_angle = true;
  airfoil::thin_airfoil foil;
  foil.lift_slope = a;
  rotor_solver solver(blade, wake::frozen<wake::uniform>(wp), foil, integrate::rk4{}, 1, c, f, ss);
  trim_options to;
  to.max_revolutions = 40;
  to.harmonic_tolerance = 1e-9;
  const auto res = run_to_periodic(solver, to);
  // One more revolution, sampled at the end of every step and Fourier-analysed here (periodic
  // trapezoid rule: exact for the harmonics up to 3 with >= 8 samples, aliasing from far above).
  marched out;
  out.revolutions = res.revolutions;
  out.converged = res.converged;
  const int nh = 3;
  out.h.cosine.assign(nh + 1, 0.0);
  out.h.sine.assign(nh + 1, 0.0);
  for (int i = 0; i < steps_per_revolution; ++i) {
    solver.step();
    const double psi = solver.blade_azimuth(0), beta = solver.observe(0)[0];
    for (int n = 0; n <= nh; ++n) {
      const double w = (n == 0 ? 1.0 : 2.0) / steps_per_revolution;
      out.h.cosine[static_cast<std::size_t>(n)] += w * beta * std::cos(n * psi);
      out.h.sine[static_cast<std::size_t>(n)] += w * beta * std::sin(n * psi);
    }
  }
  out.h.sine[0] = 0;
  const auto& last = res.last.flap();
  out.change_vs_summary =
      std::max({std::abs(out.h.cosine[0] - last.beta0), std::abs(out.h.cosine[1] - last.beta1c()),
                std::abs(out.h.sine[1] - last.beta1s())});
  return out;
}

/// The linear-regime case of the library comparison: controls small enough that the library's
/// nonlinear kinematics (cos beta in UT, sin beta in UP and in the centrifugal moment) differ from
/// the linear problem by O(beta^2) ~ 1e-5 relative (beta ~ 0.15-0.3 deg).
flap_problem small_angle_case(double mu, double e, double spring_ratio) {
  flap_problem p;
  p.gamma = 8;
  p.e = e;
  p.x0 = e > 0 ? 0.1 : 0.0;
  p.nu2 = 1 + 1.5 * e / (1 - e) + spring_ratio;  // uniform blade from the hinge
  p.mu = mu;
  p.lambda = 0.001;
  p.th0 = deg_to_rad(0.4);
  p.thtw = deg_to_rad(-0.2);
  p.th1c = deg_to_rad(0.05);
  p.th1s = deg_to_rad(-0.025);
  return p;
}

/// The closed-form test's case (test_flapping_closed_form.cpp): e = 0, x0 = 0.
flap_problem closed_form_case(double mu, double spring_ratio) {
  flap_problem p;
  p.gamma = 8;
  p.nu2 = 1 + spring_ratio;
  p.mu = mu;
  p.lambda = 0.02;
  p.th0 = deg_to_rad(8);
  p.thtw = deg_to_rad(-4);
  p.th1c = deg_to_rad(0.5);
  p.th1s = deg_to_rad(-1.0);
  return p;
}

/// |(c_n, s_n)| of harmonic n.
double harmonic_magnitude(const flap_series& h, int n) {
  return std::hypot(h.coefficient_cos(n), h.coefficient_sin(n));
}
double harmonic_error(const flap_series& a, const flap_series& b, int n) {
  return std::hypot(a.coefficient_cos(n) - b.coefficient_cos(n),
                    a.coefficient_sin(n) - b.coefficient_sin(n));
}

// Tolerances of the library comparison, measured (Release and ASan alike, 20 cases mu = 0..0.4,
// e = 0 / 0.05, spring 0 / 0.2, 20 and 200 stations): largest |library - HB| over the harmonics
// 0..3 is 6.6e-6 of the amplitude (mu = 0.4, e = 0.05), the second harmonic within 1.9e-5 of its
// own magnitude, the third within 5.4e-5. The residual is the O(beta^2) nonlinear kinematics:
// halving all controls divides it by 4, doubling the steps per revolution leaves it unchanged. A
// 0.1% error in the Lock number moves the harmonics by 6e-4..9e-4 of the amplitude (checked below),
// 30x the tolerance.
constexpr double tol_amplitude = 2e-5;  // on every harmonic 0..3, relative to the amplitude
constexpr double tol_second = 1e-4;     // on beta2, relative to |beta2| (mu > 0)
constexpr double tol_third = 3e-4;      // on beta3, relative to |beta3| (mu > 0)

struct comparison_case {
  double mu, e, spring_ratio;
};

/// Marches the library on case k and checks it against the harmonic balance with the library's
/// own midpoint station rule (and, if `continuous`, with the exact radial integrals too).
/// At mu = 0.4 the inboard retreating side is in reverse flow (UT < 0); the library's small-angle
/// lift 1/2 rho UT^2 c a (theta - UP/UT) is the reference's UT^2 theta - UT UP there too, except in
/// the vanishing band |UT| < |UP| / tan(85 deg) where the airfoil's reverse-flow blend takes over
/// (no measurable effect).
void check_library_against_hb(const comparison_case& k, int stations, int steps, bool continuous) {
  const auto p = small_angle_case(k.mu, k.e, k.spring_ratio);
  const auto ref = harmonic_balance(p, midpoint(stations, p.x0, 1), 16);
  const auto lib = march_library(p, k.spring_ratio, stations, steps);
  const double amp = amplitude(ref);
  INFO("mu = " << k.mu << ", e = " << k.e << ", x0 = " << p.x0
               << ", k/(I Omega^2) = " << k.spring_ratio << ", " << stations << " stations, "
               << steps << " steps/rev, " << lib.revolutions << " revolutions");
  INFO("HB (deg): beta0 " << rad_to_deg(ref.coefficient_cos(0)) << ", beta1c "
                          << rad_to_deg(ref.coefficient_cos(1)) << ", beta1s "
                          << rad_to_deg(ref.coefficient_sin(1)) << ", beta2c "
                          << rad_to_deg(ref.coefficient_cos(2)) << ", beta2s "
                          << rad_to_deg(ref.coefficient_sin(2)));
  INFO("library - HB, relative to the amplitude: harmonic 0 "
       << harmonic_error(lib.h, ref, 0) / amp << ", 1 " << harmonic_error(lib.h, ref, 1) / amp
       << ", 2 " << harmonic_error(lib.h, ref, 2) / amp << ", 3 "
       << harmonic_error(lib.h, ref, 3) / amp);
  REQUIRE(lib.converged);
  // The extra revolution reproduces run_to_periodic's last one: periodic.
  CHECK(lib.change_vs_summary < 1e-9);
  CHECK(max_harmonic_difference(lib.h, ref, 3) < tol_amplitude * amp);
  if (k.mu > 0) {
    CHECK(harmonic_error(lib.h, ref, 2) < tol_second * harmonic_magnitude(ref, 2));
    CHECK(harmonic_error(lib.h, ref, 3) < tol_third * harmonic_magnitude(ref, 3));
  }
  if (continuous) {
    // Enough stations that the midpoint rule's O(1/N^2) error (7e-6 at 200) is within tolerance.
    const auto exact = harmonic_balance(p, gauss_legendre(8, p.x0, 1), 16);
    INFO("library - HB (Gauss), relative: " << max_harmonic_difference(lib.h, exact, 3) / amp);
    CHECK(max_harmonic_difference(lib.h, exact, 3) < tol_amplitude * amp);
  }
}

}  // namespace

TEST_CASE("harmonic balance reference: Gauss-Legendre rule integrates polynomials exactly",
          "[harmonic-balance]") {
  for (int n : {3, 8}) {
    const auto q = gauss_legendre(n, 0.1, 1.0);
    for (int k = 0; k <= 2 * n - 1; ++k) {
      double s = 0;
      for (std::size_t i = 0; i < q.x.size(); ++i) s += q.w[i] * std::pow(q.x[i], k);
      CHECK(s == Approx((1 - std::pow(0.1, k + 1)) / (k + 1)).epsilon(1e-14));
    }
  }
}

TEST_CASE("harmonic balance reference: C, K, F are trigonometric polynomials of degree 1, 2, 3",
          "[harmonic-balance]") {
  // The exactness of the Galerkin projections rests on these degrees.
  auto p = small_angle_case(0.4, 0.05, 0.2);
  p.th1c = deg_to_rad(1.0);
  p.th1s = deg_to_rad(-2.0);
  const auto q = gauss_legendre(8, p.x0, 1);
  const int m = 64;
  std::vector<periodic_coefficients> v;
  for (int j = 0; j < m; ++j) v.push_back(coefficients_at(p, q, 2 * pi * j / m));
  auto magnitude = [&](auto member, int n) {  // |n-th Fourier coefficient| by the DFT
    double c = 0, s = 0;
    for (int j = 0; j < m; ++j) {
      c += v[static_cast<std::size_t>(j)].*member * std::cos(2 * pi * n * j / m);
      s += v[static_cast<std::size_t>(j)].*member * std::sin(2 * pi * n * j / m);
    }
    return 2 * std::hypot(c, s) / m;
  };
  const double c0 = magnitude(&periodic_coefficients::c, 0);
  const double k0 = magnitude(&periodic_coefficients::k, 0);
  const double f0 = magnitude(&periodic_coefficients::f, 0);
  for (int n = 1; n < m / 2; ++n) {
    const double c = magnitude(&periodic_coefficients::c, n) / c0;
    const double k = magnitude(&periodic_coefficients::k, n) / k0;
    const double f = magnitude(&periodic_coefficients::f, n) / f0;
    INFO("harmonic " << n << ": C " << c << ", K " << k << ", F " << f << " of the mean");
    CHECK((n <= 1 ? c > 1e-3 : c < 1e-14));
    CHECK((n <= 2 ? k > 1e-3 : k < 1e-14));
    CHECK((n <= 3 ? f > 1e-3 : f < 1e-14));
  }
}

TEST_CASE("harmonic balance reference: mu = 0, e = 0, x0 = 0 is the 3x3 closed form exactly",
          "[harmonic-balance]") {
  // Without forward speed the coefficients are constant and the 3x3 system is the exact periodic
  // solution: the reference must reproduce it to round-off, with no higher harmonics.
  for (double spring : {0.0, 0.15, 1.0}) {
    auto p = closed_form_case(0.0, spring);
    for (double scale : {1.0, -0.3}) {
      p.th1c *= scale;
      p.thtw *= 1.5 * scale;
      const auto hb = harmonic_balance(p, gauss_legendre(8, 0, 1), 16);
      const auto cf = classical(p);
      INFO("spring " << spring << ": HB beta0 " << hb.coefficient_cos(0) << " vs " << cf.cosine[0]);
      CHECK(max_harmonic_difference(hb, cf, hb.harmonics()) < 1e-14 * amplitude(cf));
    }
  }
}

TEST_CASE("harmonic balance reference: residual of the ODE and convergence in the harmonics",
          "[harmonic-balance]") {
  for (double mu : {0.0, 0.2, 0.4}) {
    for (double e : {0.0, 0.05}) {
      for (double spring : {0.0, 0.2}) {
        const auto p = small_angle_case(mu, e, spring);
        const auto q = gauss_legendre(8, p.x0, 1);
        const auto h16 = harmonic_balance(p, q, 16);
        INFO("mu = " << mu << ", e = " << e << ", spring " << spring);
        CHECK(relative_residual(p, q, h16) < 1e-12);  // measured ~2e-15
        const auto h12 = harmonic_balance(p, q, 12), h20 = harmonic_balance(p, q, 20);
        CHECK(max_harmonic_difference(h12, h20, 20) < 1e-14 * amplitude(h20));
        CHECK(max_harmonic_difference(h16, h20, 20) < 1e-14 * amplitude(h20));
        // Like the library's, the midpoint rule's error is O(1/N^2) on the exact integrals.
        const double d100 =
            max_harmonic_difference(harmonic_balance(p, midpoint(100, p.x0, 1), 16), h16, 3);
        const double d200 =
            max_harmonic_difference(harmonic_balance(p, midpoint(200, p.x0, 1), 16), h16, 3);
        CHECK(d100 / d200 == Approx(4).epsilon(0.02));
      }
    }
  }
}

TEST_CASE("harmonic balance reference: the 3x3 closed form is its small-mu limit",
          "[harmonic-balance]") {
  // 3x3 - HB for the closed-form test's case (gamma = 8, lambda = 0.02, theta0 = 8, twist -4,
  // theta1c = 0.5, theta1s = -1 deg; e = 0, x0 = 0), in deg, and the largest of the three
  // relative to the amplitude sqrt(beta0^2 + beta1c^2 + beta1s^2):
  //   spring  mu    beta0     beta1c    beta1s    relative   (|beta1|, deg)
  //   0       0.1   4.2e-5    5.6e-4    1.65e-3   5.2e-4     0.117
  //   0       0.2   6.7e-4    4.5e-3    1.28e-2   3.7e-3     1.228
  //   0       0.3   3.4e-3    1.54e-2   4.18e-2   1.0e-2     2.439
  //   0.15    0.1   4.3e-5    8.9e-4    1.47e-3   5.3e-4     0.157
  //   0.15    0.2   9.0e-4    8.6e-3    1.07e-2   3.5e-3     1.191
  //   0.15    0.3   5.0e-3    3.12e-2   3.40e-2   9.0e-3     2.377
  // The dropped higher harmonics cost O(mu^2) relative (0.05..0.11 mu^2; in degrees the error
  // grows as mu^3, x7.8 from mu = 0.05 to 0.1 and from 0.1 to 0.2, since the first harmonic is
  // itself O(mu) here), about 1% of |beta1| at mu = 0.2 (1.4% at mu = 0.1 where beta1 nearly
  // cancels). The closed-form test's 0.015 deg at mu <= 0.2 covers the 0.0128 deg of the
  // truncation with little margin (library vs HB is 1e-5 relative, below).
  double previous = 0;
  for (double mu : {0.025, 0.05, 0.1}) {
    for (double spring : {0.0, 0.15}) {
      const auto p = closed_form_case(mu, spring);
      const auto hb = harmonic_balance(p, gauss_legendre(8, 0, 1), 16);
      const double err = max_harmonic_difference(classical(p), hb, 1);
      INFO("mu = " << mu << ", spring " << spring << ": 3x3 - HB = " << rad_to_deg(err)
                   << " deg, relative " << err / amplitude(hb));
      CHECK(err < 0.1 * mu * mu * amplitude(hb));  // measured 0.03..0.05 mu^2
      if (spring == 0 && previous > 0) CHECK(err / previous == Approx(8).epsilon(0.2));
      if (spring == 0) previous = err;
    }
  }
  for (double spring : {0.0, 0.15}) {
    for (double mu : {0.1, 0.2, 0.3}) {
      const auto p = closed_form_case(mu, spring);
      const auto hb = harmonic_balance(p, gauss_legendre(8, 0, 1), 16);
      const double err = max_harmonic_difference(classical(p), hb, 1);
      INFO("mu = " << mu << ", spring " << spring << ": 3x3 - HB = " << rad_to_deg(err)
                   << " deg, |beta1| = " << rad_to_deg(harmonic_magnitude(hb, 1)) << " deg");
      CHECK(err < 0.15 * mu * mu * amplitude(hb));       // measured 0.05..0.11 mu^2
      if (mu == 0.2) CHECK(err < 0.01 * amplitude(hb));  // 0.37% (spring 0), 0.35% (0.15)
      if (mu <= 0.2) CHECK(rad_to_deg(err) < 0.015);     // the closed-form test's tolerance
    }
  }
}

TEST_CASE("harmonic balance reference: sensitive to a 0.1% modelling error", "[harmonic-balance]") {
  // What the library comparison's tolerance can see: a 0.1% change of the Lock number, a
  // 0.001 change of nu^2, or the hinge offset missing from the aerodynamic moment arm.
  for (double mu : {0.0, 0.4}) {
    const auto p = small_angle_case(mu, 0.05, 0.0);
    const auto q = midpoint(20, p.x0, 1);
    const auto ref = harmonic_balance(p, q, 16);
    const double tol = tol_amplitude * amplitude(ref);
    auto pg = p;
    pg.gamma *= 1.001;
    auto pn = p;
    pn.nu2 += 0.001;
    auto pe = p;
    pe.e = 0;  // arm x instead of x - e (nu^2 kept)
    CHECK(max_harmonic_difference(harmonic_balance(pg, q, 16), ref, 3) > 20 * tol);
    CHECK(max_harmonic_difference(harmonic_balance(pn, q, 16), ref, 3) > 20 * tol);
    CHECK(max_harmonic_difference(harmonic_balance(pe, q, 16), ref, 3) > 1000 * tol);
  }
}

TEST_CASE("time-marched flapping matches the harmonic balance of the linear problem",
          "[harmonic-balance][library]") {
  // A representative subset (every mu, both hinge geometries with and without a spring) at 20
  // stations: the reference uses the same midpoint rule, so the comparison is like with like.
  // The full matrix at 200 stations follows.
  const comparison_case cases[] = {{0.0, 0.0, 0.0},  {0.1, 0.05, 0.2}, {0.2, 0.0, 0.2},
                                   {0.3, 0.05, 0.0}, {0.4, 0.05, 0.2}, {0.4, 0.0, 0.0}};
  for (const auto& k : cases) check_library_against_hb(k, 20, 120, false);
}

TEST_CASE("time-marched flapping matches the harmonic balance: full matrix, 200 stations",
          "[harmonic-balance][library][full][long]") {
  // 20 cases (mu = 0..0.4, e = 0 / 0.05, spring 0 / 0.2), each checked against the midpoint-rule
  // and the exact (Gauss) radial integrals. About 1 s of CPU in Release; [long]: not run in the
  // sanitizer build (53 s there), where the subset above runs the same code.
  for (double e : {0.0, 0.05})
    for (double spring : {0.0, 0.2})
      for (double mu : {0.0, 0.1, 0.2, 0.3, 0.4})
        check_library_against_hb({mu, e, spring}, 200, 180, true);
}

// The shipped rotor cases (examples/rotor/cases), read and run through the same library code as
// the rotor driver: the Harris case against the Harris driver's path, the hover rotor against
// blade-element momentum theory written here, the forward-flight trim, and a run that diverges.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

#include "azimuth/airfoil/cld.hpp"
#include "azimuth/case/run.hpp"
#include "azimuth/io/csv.hpp"
#include "azimuth/io/rotor_case_reader.hpp"
#include "azimuth_examples/harris_rotor.hpp"

using namespace azimuth;
namespace fs = std::filesystem;

namespace {

rotor_case shipped(const std::string& name, std::vector<std::string> sets = {}) {
  io::rotor_case_options o;
  o.overrides = std::move(sets);
  o.data_dirs = {AZIMUTH_DATA_DIR};
  return io::read_rotor_case(fs::path(AZIMUTH_CASES_DIR) / name, o);
}

// ---------------------------------------------------------------------------------------------
// Blade-element momentum theory for a hovering rotor of untwisted, untapered blades (the
// reference, independent of the library): x = r/R from the cut-out x0 to 1, inflow ratio lambda
// (positive down), phi = atan(lambda / x), alpha = theta - phi, cl = a alpha, cd = cd0, and per
// unit x the thrust and torque coefficients of the blade elements
//   dCT = (sigma/2) (x^2 + lambda^2) (cl cos phi - cd sin phi) dx,
//   dCQ = (sigma/2) (x^2 + lambda^2) (cl sin phi + cd cos phi) x dx.
struct hover_rotor {
  int blades;
  double sigma, x0, theta, a, cd0;
};

struct coefficients {
  double ct = 0, cq = 0;
};

// Gauss-Legendre rule with n nodes on [a, b].
void gauss_legendre(int n, double a, double b, std::vector<double>& x, std::vector<double>& w) {
  x.assign(n, 0);
  w.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(pi * (i + 0.75) / (n + 0.5)), dp = 0;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-15) break;
    }
    x[i] = 0.5 * (a + b) + 0.5 * (b - a) * z;
    w[i] = (b - a) / ((1 - z * z) * dp * dp);
  }
}

// Element loads at x for a local inflow ratio lambda.
coefficients element(const hover_rotor& r, double x, double lambda) {
  const double phi = std::atan2(lambda, x), u2 = x * x + lambda * lambda;
  const double cl = r.a * (r.theta - phi), cd = r.cd0;
  return {0.5 * r.sigma * u2 * (cl * std::cos(phi) - cd * std::sin(phi)),
          0.5 * r.sigma * u2 * (cl * std::sin(phi) + cd * std::cos(phi)) * x};
}

// (1) Uniform induced inflow from the rotor's momentum balance, lambda = sqrt(CT / 2): the
// blade-element theory integrated over the span, closed by momentum over the whole disc.
coefficients uniform_inflow_bemt(const hover_rotor& r) {
  std::vector<double> x, w;
  gauss_legendre(24, r.x0, 1.0, x, w);
  auto integrate = [&](double lambda) {
    coefficients c;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const auto e = element(r, x[i], lambda);
      c.ct += w[i] * e.ct;
      c.cq += w[i] * e.cq;
    }
    return c;
  };
  double lo = 0, hi = 0.3;  // lambda - sqrt(CT(lambda)/2) changes sign once in between
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (mid - std::sqrt(std::max(integrate(mid).ct, 0.0) / 2) > 0 ? hi : lo) = mid;
  }
  return integrate(0.5 * (lo + hi));
}

// (2) Annular BEMT: momentum on each annulus, dCT = 4 F lambda^2 x dx, with Prandtl's tip-loss
// factor F = (2/pi) acos(exp(-(N_b/2)(1 - x)/(x phi))) or F = 1.
coefficients annular_bemt(const hover_rotor& r, bool tip_loss) {
  std::vector<double> x, w;
  gauss_legendre(48, r.x0, 1.0, x, w);
  coefficients c;
  for (std::size_t i = 0; i < x.size(); ++i) {
    auto residual = [&](double lambda) {
      const double phi = std::atan2(lambda, x[i]);
      const double f =
          tip_loss ? 2 / pi * std::acos(std::exp(-0.5 * r.blades * (1 - x[i]) / (x[i] * phi)))
                   : 1.0;
      return element(r, x[i], lambda).ct - 4 * f * lambda * lambda * x[i];
    };
    double lo = 1e-9, hi = 0.5;  // element thrust falls and momentum thrust grows with lambda
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (residual(mid) > 0 ? lo : hi) = mid;
    }
    const auto e = element(r, x[i], 0.5 * (lo + hi));
    c.ct += w[i] * e.ct;
    c.cq += w[i] * e.cq;
  }
  return c;
}

}  // namespace

TEST_CASE("the shipped cases read", "[cases]") {
  for (const char* name :
       {"harris_collective4.toml", "caradonna_tung_hover.toml", "uh60a_c8534.toml"}) {
    INFO(name);
    const auto c = shipped(name);
    CHECK_FALSE(c.title.empty());
    CHECK(c.blades >= 2);
  }
}

TEST_CASE("the Harris case gives the Harris driver's flapping at collective:4", "[cases][harris]") {
  // the driver's path: harris::make_case and harris::run_point with its defaults (Drees inflow,
  // the collective trimmed to the measured thrust during the march), as
  // `build/examples/harris --case collective:4` runs it
  const std::string data = AZIMUTH_DATA_DIR;
  const auto all = harris::read_conditions(data + "/harris_conditions.csv");
  harris::test_case point;
  for (const auto& c : all)
    if (c.sweep == "collective" && c.index == 4) point = c;
  REQUIRE(point.index == 4);
  const airfoil::table foil(airfoil::read_cld(data + "/23573.cld"));
  const auto h = harris::run_point(harris::make_case(point, foil), point);
  REQUIRE(h.run.converged);

  // the case file's path: the rotor driver's reader and run_rotor_case (full trim on thrust)
  const auto r = run_rotor_case(shipped("harris_collective4.toml"));
  REQUIRE(r.trim.converged);
  CHECK(r.failed_checks.empty());  // FM > 1 here is forward flight: not checked
  CHECK(r.converged);
  const auto& a = h.flap();
  const auto& b = r.trim.last.flap();
  INFO("harris driver: beta0 " << rad_to_deg(a.beta0) << " a1 " << rad_to_deg(a.a1) << " b1 "
                               << rad_to_deg(a.b1) << "; case file: beta0 " << rad_to_deg(b.beta0)
                               << " a1 " << rad_to_deg(b.a1) << " b1 " << rad_to_deg(b.b1)
                               << " deg; collective " << h.theta75_deg << " vs "
                               << rad_to_deg(r.trim.control.collective));
  CHECK(rad_to_deg(std::abs(a.beta0 - b.beta0)) < 0.01);
  CHECK(rad_to_deg(std::abs(a.a1 - b.a1)) < 0.01);
  CHECK(rad_to_deg(std::abs(a.b1 - b.b1)) < 0.01);
  CHECK(r.trim.last.ct_over_sigma == Approx(h.last().ct_over_sigma).margin(5e-5));
}

TEST_CASE("the two-bladed hover rotor's CT and CQ against blade-element momentum theory",
          "[cases][hover]") {
  const auto c = shipped("caradonna_tung_hover.toml");
  const auto r = run_rotor_case(c);
  REQUIRE(r.trim.converged);
  const auto* thin = c.airfoil.section(0).thin();
  REQUIRE(thin);
  const hover_rotor ref{c.blades,
                        r.solidity,
                        c.blade.planform().root_cutout / c.blade.planform().radius,
                        c.control.collective,
                        thin->lift_slope,
                        thin->cd0};
  const auto uni = uniform_inflow_bemt(ref);
  const auto ann = annular_bemt(ref, false), ann_f = annular_bemt(ref, true);
  const auto& s = r.trim.last;
  WARN("Caradonna-Tung hover, 8 deg: CT " << s.ct << " (uniform-inflow BEMT " << uni.ct
                                          << ", annular BEMT " << ann.ct << ", with Prandtl tip "
                                          << "loss " << ann_f.ct << ", measured 0.00459); CQ "
                                          << s.cq << " (uniform-inflow BEMT " << uni.cq << ")");
  // same assumptions (uniform induced inflow from the disc's momentum, the strip theory's
  // angles, the polar): the solver's 40 midpoint strips against a 24-point Gauss rule
  CHECK(s.ct == Approx(uni.ct).epsilon(2e-3));
  CHECK(s.cq == Approx(uni.cq).epsilon(3e-3));
  // Annular BEMT gives each annulus its own inflow (here 1.3% more thrust than the uniform
  // inflow of the disc's momentum, the solver's model); Prandtl's tip loss takes 8% off that.
  CHECK(s.ct == Approx(ann.ct).epsilon(0.03));
  CHECK(ann_f.ct < ann.ct);
}

TEST_CASE("the UH-60A forward-flight case trims to its thrust and zero hub moments",
          "[cases][trim]") {
  const auto c = shipped("uh60a_c8534.toml");
  const auto r = run_rotor_case(c);
  const auto& t = r.trim;
  WARN("UH-60A counter 8534 trim: " << t.iterations << " Newton iterations, " << t.jacobians
                                    << " finite-difference Jacobians, " << t.periodic_solves
                                    << " periodic solves, " << t.revolutions << " revolutions");
  REQUIRE(t.converged);
  CHECK(t.last.ct == Approx(*c.trim.ct).margin(c.trim.ct_tolerance * r.solidity));
  const double scale =
      r.solidity / analysis::torque_coefficient(1.0, c.flight.density, c.control.omega,
                                                c.blade.planform().radius);
  CHECK(std::abs(t.last.hub_moment.x()) <= c.trim.moment_tolerance * scale);
  CHECK(std::abs(t.last.hub_moment.y()) <= c.trim.moment_tolerance * scale);
  CHECK(t.iterations <= 6);
  // high speed needs forward cyclic (B1 > 0 tilts the disc forward) and the rotor absorbs power
  CHECK(t.control.b1_cyclic > 0);
  CHECK(t.last.cp > 0);
}

TEST_CASE("a run that diverges leaves one valid CSV row per finished revolution", "[cases]") {
  // the hover rotor with its lag hinge freed and no damper: nothing restores the lag and the
  // drag winds it up until the solver stops it
  const auto c = shipped("caradonna_tung_hover.toml", {"hub.lag=free", "mass.mass_per_length=2.0",
                                                       "numerics.max_revolutions=60"});
  const fs::path csv =
      fs::temp_directory_path() / ("azimuth_diverging_" + std::to_string(::getpid()) + ".csv");
  int rows = 0;
  std::string what;
  {
    io::csv_writer w(csv.string(), {"revolution", "ct", "lag0_deg"});
    try {
      (void)run_rotor_case(c, [&](const trim_revolution& r) {
        w.write_row({std::to_string(r.summary.revolution), io::field(r.summary.ct),
                     io::field(rad_to_deg(r.summary.lag().beta0))});
        ++rows;
      });
    } catch (const divergence_error& e) {
      what = e.what();
    }
  }
  INFO(what);
  REQUIRE_FALSE(what.empty());
  const auto at = what.find("in revolution ");
  REQUIRE(at != std::string::npos);
  const int diverged = std::stoi(what.substr(at + 14));
  CHECK(rows == diverged - 1);  // every finished revolution, none beyond
  const auto t = io::read_csv(csv.string());
  REQUIRE(static_cast<int>(t.rows.size()) == rows);
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    CHECK(t.number(i, "revolution") == static_cast<double>(i + 1));
    CHECK(std::isfinite(t.number(i, "ct")));
  }
  fs::remove(csv);
}

TEST_CASE("a result that fails a physical check is not converged", "[cases][checks]") {
  // The Caradonna-Tung hover case (thin airfoil) and a revolution summary of it: a figure of
  // merit above 1 (a power below the ideal induced power CT^1.5 / sqrt 2) fails, a real one passes
  const auto c = shipped("caradonna_tung_hover.toml");
  analysis::revolution_summary s;
  s.ct = 0.006;
  s.cp = 0.8 * std::pow(s.ct, 1.5) / std::sqrt(2.0);  // FM = 1.25
  s.figure_of_merit = std::pow(s.ct, 1.5) / (std::sqrt(2.0) * s.cp);
  s.ct_over_sigma = s.ct / 0.1;
  auto failed = detail::check_result(c, s, 0.1);
  REQUIRE(failed.size() == 1);
  CHECK(failed[0].what.find("figure of merit 1.25 > 1 in hover") != std::string::npos);
  s.cp = 1.4 * std::pow(s.ct, 1.5) / std::sqrt(2.0);
  s.figure_of_merit = std::pow(s.ct, 1.5) / (std::sqrt(2.0) * s.cp);
  CHECK(detail::check_result(c, s, 0.1).empty());
  // CT beyond what stalling airfoils can lift: the Harris case's table (cl_max about 1.4)
  auto h = shipped("harris_collective4.toml");
  analysis::revolution_summary t;
  t.ct_over_sigma = 0.9;
  failed = detail::check_result(h, t, 0.089);
  REQUIRE(failed.size() == 1);
  CHECK(failed[0].what.find("exceeds what the blades can lift") != std::string::npos);
  t.ct_over_sigma = 0.08;
  CHECK(detail::check_result(h, t, 0.089).empty());
}

// wake::vortex_particles takes a kernel (a vpm::regularization) first: a wrong first argument
// is rejected where the type is named, not deep inside a step
template <class K>
concept names_a_free_wake = requires {
  typename wake::vortex_particles<K>;
};
static_assert(names_a_free_wake<vpm::winckelmans_leonard>);
static_assert(!names_a_free_wake<double>);

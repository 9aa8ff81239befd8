// Tests of airfoil::table: exactness at the nodes of the real V23010-1.58 table, bilinear
// interpolation, last breakpoints, Mach clamping, Viterna extrapolation and reverse flow.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "azimuth/airfoil/cld.hpp"
#include "azimuth/airfoil/radial.hpp"
#include "azimuth/airfoil/table.hpp"

using namespace azimuth;
using namespace azimuth::airfoil;

namespace {

// Independent parse of data/V23010-1.58.csv (mach,alpha_deg,cl,cd,cm), sorted into a grid.
struct csv_grid {
  std::vector<double> mach, alpha_deg;
  std::vector<double> cl, cd, cm;  // [j * n_alpha + i]
  std::size_t na() const { return alpha_deg.size(); }
  double get(const std::vector<double>& v, std::size_t i, std::size_t j) const {
    return v[j * na() + i];
  }
};

csv_grid read_csv_reference() {
  std::ifstream in(std::string(AZIMUTH_DATA_DIR "/V23010-1.58.csv"));
  REQUIRE(in.good());
  std::string line;
  std::getline(in, line);
  struct row {
    double m, a, cl, cd, cm;
  };
  std::vector<row> rows;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    row r{};
    s >> r.m >> r.a >> r.cl >> r.cd >> r.cm;
    REQUIRE(!s.fail());
    rows.push_back(r);
  }
  csv_grid g;
  for (const row& r : rows) {
    if (std::find(g.mach.begin(), g.mach.end(), r.m) == g.mach.end()) g.mach.push_back(r.m);
    if (std::find(g.alpha_deg.begin(), g.alpha_deg.end(), r.a) == g.alpha_deg.end())
      g.alpha_deg.push_back(r.a);
  }
  std::sort(g.mach.begin(), g.mach.end());
  std::sort(g.alpha_deg.begin(), g.alpha_deg.end());
  const std::size_t n = g.mach.size() * g.alpha_deg.size();
  REQUIRE(rows.size() == n);
  g.cl.assign(n, NAN);
  g.cd.assign(n, NAN);
  g.cm.assign(n, NAN);
  for (const row& r : rows) {
    const auto j =
        static_cast<std::size_t>(std::find(g.mach.begin(), g.mach.end(), r.m) - g.mach.begin());
    const auto i = static_cast<std::size_t>(std::find(g.alpha_deg.begin(), g.alpha_deg.end(), r.a) -
                                            g.alpha_deg.begin());
    g.cl[j * g.na() + i] = r.cl;
    g.cd[j * g.na() + i] = r.cd;
    g.cm[j * g.na() + i] = r.cm;
  }
  return g;
}

// Independent bilinear interpolation in degrees with a linear scan (Mach clamped).
double bilinear_ref(const csv_grid& g, const std::vector<double>& v, double a_deg, double m) {
  m = std::clamp(m, g.mach.front(), g.mach.back());
  std::size_t i = 0;
  while (i + 2 < g.na() && a_deg > g.alpha_deg[i + 1]) ++i;
  std::size_t j = 0;
  while (j + 2 < g.mach.size() && m > g.mach[j + 1]) ++j;
  const double t = (a_deg - g.alpha_deg[i]) / (g.alpha_deg[i + 1] - g.alpha_deg[i]);
  const double u = (m - g.mach[j]) / (g.mach[j + 1] - g.mach[j]);
  const double v0 = g.get(v, i, j) + t * (g.get(v, i + 1, j) - g.get(v, i, j));
  const double v1 = g.get(v, i, j + 1) + t * (g.get(v, i + 1, j + 1) - g.get(v, i, j + 1));
  return v0 + u * (v1 - v0);
}

// Linear interpolation of a node column along Mach (the table's edge value at Mach m).
double mach_interp(const csv_grid& g, const std::vector<double>& v, std::size_t i, double m) {
  return bilinear_ref(g, v, g.alpha_deg[i], m);
}

const table& v23010() {
  static const table t(read_cld(std::string(AZIMUTH_DATA_DIR "/23573.cld")));
  return t;
}

}  // namespace

TEST_CASE("table: exact at every node of 23573.cld (vs the independent CSV parse)") {
  const csv_grid g = read_csv_reference();
  const table& t = v23010();
  REQUIRE(g.mach.size() == 11);
  REQUIRE(g.alpha_deg.size() == 27);
  REQUIRE(t.cl_grid().n_mach() == 11);
  REQUIRE(t.cl_grid().n_alpha() == 27);
  for (std::size_t j = 0; j < g.mach.size(); ++j)
    for (std::size_t i = 0; i < g.na(); ++i) {
      const auto c = t.coefficients(deg_to_rad(g.alpha_deg[i]), g.mach[j]);
      INFO("alpha " << g.alpha_deg[i] << " deg, Mach " << g.mach[j]);
      CHECK(c.cl == g.get(g.cl, i, j));
      CHECK(c.cd == g.get(g.cd, i, j));
      CHECK(c.cm == g.get(g.cm, i, j));
    }
}

TEST_CASE("table: bilinear between nodes at random points") {
  const csv_grid g = read_csv_reference();
  const table& t = v23010();
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> da(-20.0, 20.0), dm(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const double a = da(rng), m = dm(rng);
    const auto c = t.coefficients(deg_to_rad(a), m);
    INFO("alpha " << a << " deg, Mach " << m);
    CHECK(c.cl == Approx(bilinear_ref(g, g.cl, a, m)).margin(1e-12));
    CHECK(c.cd == Approx(bilinear_ref(g, g.cd, a, m)).margin(1e-12));
    CHECK(c.cm == Approx(bilinear_ref(g, g.cm, a, m)).margin(1e-12));
  }
}

TEST_CASE("table: linear along alpha at a fixed node Mach number") {
  const csv_grid g = read_csv_reference();
  const table& t = v23010();
  for (std::size_t j = 0; j < g.mach.size(); ++j)
    for (std::size_t i = 0; i + 1 < g.na(); ++i)
      for (double f : {0.1, 0.25, 0.5, 0.9}) {
        const double a0 = g.alpha_deg[i], a1 = g.alpha_deg[i + 1];
        const double a = a0 + f * (a1 - a0);
        const auto c = t.coefficients(deg_to_rad(a), g.mach[j]);
        const double cl0 = g.get(g.cl, i, j), cl1 = g.get(g.cl, i + 1, j);
        const double cm0 = g.get(g.cm, i, j), cm1 = g.get(g.cm, i + 1, j);
        CHECK(c.cl == Approx(cl0 + f * (cl1 - cl0)).margin(1e-12));
        CHECK(c.cm == Approx(cm0 + f * (cm1 - cm0)).margin(1e-12));
      }
}

TEST_CASE("table: the first and last breakpoints return the node values") {
  const csv_grid g = read_csv_reference();
  table strict(read_cld(std::string(AZIMUTH_DATA_DIR "/23573.cld")), extrapolation_mode::error);
  const table& viterna = v23010();
  const double hi = deg_to_rad(20.0), lo = deg_to_rad(-20.0);
  const std::size_t last = g.na() - 1;
  for (std::size_t j = 0; j < g.mach.size(); ++j) {
    for (const table* t : std::initializer_list<const table*>{&strict, &viterna}) {
      const auto ch = t->coefficients(hi, g.mach[j]);
      CHECK(ch.cl == g.get(g.cl, last, j));
      CHECK(ch.cd == g.get(g.cd, last, j));
      CHECK(ch.cm == g.get(g.cm, last, j));
      const auto cl = t->coefficients(lo, g.mach[j]);
      CHECK(cl.cl == g.get(g.cl, 0, j));
      CHECK(cl.cd == g.get(g.cd, 0, j));
      CHECK(cl.cm == g.get(g.cm, 0, j));
    }
    // Mach exactly at the last Mach node as well.
    const auto c = viterna.coefficients(hi, 1.0);
    CHECK(c.cl == g.get(g.cl, last, g.mach.size() - 1));
  }
  // One ulp beyond: the strict table refuses, naming alpha and the range.
  const double beyond = std::nextafter(hi, 1.0);
  try {
    (void)strict.coefficients(beyond, 0.5);
    FAIL("no exception");
  } catch (const parameter_error& e) {
    CHECK(e.parameter() == "table.coefficients.alpha");
    CHECK_THAT(e.what(), Catch::Contains("[-20, 20] deg"));
    CHECK_THAT(e.what(), Catch::Contains("alpha = 20"));
  }
  CHECK_THROWS_AS(strict.coefficients(std::nextafter(lo, -1.0), 0.5), parameter_error);
  CHECK_THROWS_AS(strict.coefficients(deg_to_rad(170.0), 0.5), parameter_error);
  // ...while Viterna continues from the node value.
  for (std::size_t j = 0; j < g.mach.size(); ++j) {
    const auto c = viterna.coefficients(beyond, g.mach[j]);
    CHECK(c.cl == Approx(g.get(g.cl, last, j)).margin(1e-9));
    CHECK(c.cd == Approx(g.get(g.cd, last, j)).margin(1e-9));
    CHECK(c.cm == Approx(g.get(g.cm, last, j)).margin(1e-9));
  }
}

TEST_CASE("table: Mach is clamped to the table range") {
  const table& t = v23010();
  for (double a_deg : {-20.0, -13.5, 0.0, 3.3, 11.0, 20.0}) {
    const double a = deg_to_rad(a_deg);
    const auto lo = t.coefficients(a, 0.0), below = t.coefficients(a, -0.3);
    const auto hi = t.coefficients(a, 1.0), above = t.coefficients(a, 1.7);
    CHECK(below.cl == lo.cl);
    CHECK(below.cd == lo.cd);
    CHECK(below.cm == lo.cm);
    CHECK(above.cl == hi.cl);
    CHECK(above.cd == hi.cd);
    CHECK(above.cm == hi.cm);
  }
}

TEST_CASE("table: lift slope near alpha = 0 matches Harris's 5.73/rad at Mach 0..0.4") {
  const table& t = v23010();
  double sum = 0;
  for (double m : {0.0, 0.2, 0.4}) {
    // Least-squares slope of CL over -6..6 deg, sampled through the table.
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    const int n = 121;
    for (int k = 0; k < n; ++k) {
      const double a = deg_to_rad(-6.0 + 12.0 * k / (n - 1));
      const double cl = t.coefficients(a, m).cl;
      sx += a;
      sy += cl;
      sxx += a * a;
      sxy += a * cl;
    }
    const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    INFO("Mach " << m << ": slope " << slope);
    CHECK(slope == Approx(5.73).epsilon(0.05));
    sum += slope;
  }
  CHECK(sum / 3 == Approx(5.73).epsilon(0.03));
}

TEST_CASE("table: Viterna-Corrigan beyond the range matches its formulas") {
  const csv_grid g = read_csv_reference();
  const table& t = v23010();
  const double cdmax = t.cd_max;
  REQUIRE(cdmax == 2.0);
  const std::size_t last = g.na() - 1;
  for (double m : {0.0, 0.3, 0.77, 1.0}) {
    for (bool upper : {true, false}) {
      const std::size_t i = upper ? last : 0;
      const double as = deg_to_rad(g.alpha_deg[i]);
      const double cls = mach_interp(g, g.cl, i, m), cds = mach_interp(g, g.cd, i, m);
      const double cms = mach_interp(g, g.cm, i, m);
      const double a2 = (cls - cdmax * std::sin(as) * std::cos(as)) * std::sin(as) /
                        (std::cos(as) * std::cos(as));
      const double b2 = (cds - cdmax * std::sin(as) * std::sin(as)) / std::cos(as);
      for (double a_deg : {25.0, 45.0, 70.0, 89.0}) {
        const double a = deg_to_rad(upper ? a_deg : -a_deg);
        const double cl =
            cdmax / 2 * std::sin(2 * a) + a2 * std::cos(a) * std::cos(a) / std::sin(a);
        const double cd = cdmax * std::sin(a) * std::sin(a) + b2 * std::cos(a);
        const double cn = cl * std::cos(a) + cd * std::sin(a);
        const double w = (std::abs(a) - std::abs(as)) / (pi / 2 - std::abs(as));
        const double cm = (1 - w) * cms + w * (-cn * (0.25 + std::abs(a) / (2 * pi) - 0.25));
        const auto c = t.coefficients(a, m);
        INFO("Mach " << m << ", alpha " << rad_to_deg(a) << " deg");
        CHECK(c.cl == Approx(cl).margin(1e-12));
        CHECK(c.cd == Approx(cd).margin(1e-12));
        CHECK(c.cm == Approx(cm).margin(1e-12));
        CHECK(c.cd > 0);
      }
    }
    // At +-90 deg: CL = 0, CD = CDmax, CM = -+CDmax/4 (flat plate, pressure at mid chord).
    const auto p = t.coefficients(pi / 2, m), n = t.coefficients(-pi / 2, m);
    CHECK(p.cl == Approx(0).margin(1e-12));
    CHECK(n.cl == Approx(0).margin(1e-12));
    CHECK(p.cd == Approx(cdmax));
    CHECK(n.cd == Approx(cdmax));
    CHECK(p.cm == Approx(-cdmax / 4));
    CHECK(n.cm == Approx(cdmax / 4));
  }
}

TEST_CASE("table: continuous over the whole circle, including the range edges and +-180 deg") {
  const table& t = v23010();
  table k07 = t;
  k07.reverse_lift_factor = 0.7;
  for (const table* tp : std::initializer_list<const table*>{&t, &k07}) {
    for (double m : {0.0, 0.45, 0.8, 1.0}) {
      // Right at the edges.
      for (double e : {deg_to_rad(20.0), deg_to_rad(-20.0), pi / 2, -pi / 2}) {
        const auto a = tp->coefficients(e - 1e-9, m), b = tp->coefficients(e + 1e-9, m);
        CHECK(a.cl == Approx(b.cl).margin(1e-6));
        CHECK(a.cd == Approx(b.cd).margin(1e-6));
        CHECK(a.cm == Approx(b.cm).margin(1e-6));
      }
      // Across +-180 deg.
      const auto l = tp->coefficients(pi - 1e-9, m), r = tp->coefficients(-pi, m);
      const auto rr = tp->coefficients(-pi + 1e-9, m);
      CHECK(l.cl == Approx(r.cl).margin(1e-6));
      CHECK(l.cd == Approx(r.cd).margin(1e-6));
      CHECK(l.cm == Approx(r.cm).margin(1e-6));
      CHECK(rr.cl == Approx(r.cl).margin(1e-6));
      // A fine scan: no jumps anywhere (largest table slope ~0.1/deg).
      const int n = 36000;
      auto prev = tp->coefficients(-pi, m);
      double jump = 0;
      for (int k = 1; k <= n; ++k) {
        const auto c = tp->coefficients(-pi + 2 * pi * k / n, m);
        jump = std::max(
            {jump, std::abs(c.cl - prev.cl), std::abs(c.cd - prev.cd), std::abs(c.cm - prev.cm)});
        prev = c;
      }
      INFO("Mach " << m << " largest step " << jump);
      CHECK(jump < 0.01);
    }
  }
}

TEST_CASE("table: reverse flow is the airfoil seen backwards") {
  const table& t = v23010();
  table k07 = t;
  k07.reverse_lift_factor = 0.7;
  for (double m : {0.0, 0.5, 0.9}) {
    for (double d_deg : {0.0, 4.0, 13.0, 20.0, 35.0, 60.0}) {
      for (double s : {1.0, -1.0}) {
        const double d = deg_to_rad(d_deg);
        const double a = s * (pi - d);  // near +-180 deg
        if (a >= pi) continue;
        const auto f = t.coefficients(s * d, m);
        const auto r = t.coefficients(a, m), r7 = k07.coefficients(a, m);
        INFO("alpha " << rad_to_deg(a) << " deg, Mach " << m);
        CHECK(r.cl == Approx(-f.cl).margin(1e-12));
        CHECK(r7.cl == Approx(-0.7 * f.cl).margin(1e-12));
        CHECK(r.cd == Approx(f.cd).margin(1e-12));
        const double cn = r.cl * std::cos(a) + r.cd * std::sin(a);
        CHECK(r.cm == Approx(-cn * (0.5 - d / (2 * pi))).margin(1e-12));
      }
    }
    // At 180 deg: CL = -CL(0), CD = CD(0).
    const auto z = t.coefficients(0.0, m), b = t.coefficients(-pi, m);
    CHECK(b.cl == Approx(-z.cl).margin(1e-12));
    CHECK(b.cd == Approx(z.cd).margin(1e-12));
  }
  // Angles outside [-pi, pi) are wrapped.
  const auto a = t.coefficients(deg_to_rad(200.0), 0.3),
             b = t.coefficients(deg_to_rad(-160.0), 0.3);
  CHECK(a.cl == Approx(b.cl).margin(1e-12));
  CHECK(a.cm == Approx(b.cm).margin(1e-12));
  const auto c = t.coefficients(deg_to_rad(5.0) + 4 * pi, 0.3),
             e = t.coefficients(deg_to_rad(5.0), 0.3);
  CHECK(c.cl == Approx(e.cl).margin(1e-12));
}

TEST_CASE("table: lift scale multiplies CL, NaN propagates") {
  const csv_grid g = read_csv_reference();
  const table scaled(read_cld(std::string(AZIMUTH_DATA_DIR "/23573.cld")),
                     extrapolation_mode::viterna, 1.1);
  for (std::size_t i = 0; i < g.na(); ++i) {
    const auto c = scaled.coefficients(deg_to_rad(g.alpha_deg[i]), 0.2);
    CHECK(c.cl == Approx(1.1 * g.get(g.cl, i, 1)).margin(1e-15));
    CHECK(c.cd == g.get(g.cd, i, 1));
  }
  const auto n = v23010().coefficients(NAN, 0.3);
  CHECK(std::isnan(n.cl));
  CHECK(std::isnan(v23010().coefficients(0.1, NAN).cd));
}

TEST_CASE("table: separate grids per coefficient and non-uniform axes") {
  // CL on a fine non-uniform grid, CD coarse with one Mach, CM on its own grid.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> step(0.05, 3.0), val(-1.0, 1.0);
  std::vector<double> a{-15.0};
  while (a.back() < 15.0) a.push_back(a.back() + step(rng));
  for (double& x : a) x = deg_to_rad(x);
  const std::vector<double> m{0.0, 0.15, 0.3, 0.6, 0.62, 0.9};
  table_data d;
  d.name = "grids";
  d.cl = {a, m, {}};
  for (std::size_t k = 0; k < a.size() * m.size(); ++k) d.cl.values.push_back(val(rng));
  d.cd = {{deg_to_rad(-10.0), deg_to_rad(10.0)}, {0.5}, {0.02, 0.04}};
  d.cm = {{deg_to_rad(-5.0), deg_to_rad(0.0), deg_to_rad(5.0)},
          {0.2, 0.8},
          {0.01, 0.0, -0.01, 0.03, 0.02, 0.0}};
  const table t(d);
  std::uniform_real_distribution<double> qa(deg_to_rad(-15.0), a.back()), qm(-0.1, 1.0);
  for (int k = 0; k < 3000; ++k) {
    const double x = qa(rng), y = qm(rng);
    // Independent bilinear on the CL grid.
    const double yc = std::clamp(y, m.front(), m.back());
    std::size_t i = 0, j = 0;
    while (i + 2 < a.size() && x > a[i + 1]) ++i;
    while (j + 2 < m.size() && yc > m[j + 1]) ++j;
    const double tt = (x - a[i]) / (a[i + 1] - a[i]), u = (yc - m[j]) / (m[j + 1] - m[j]);
    const auto v = [&](std::size_t ii, std::size_t jj) { return d.cl(ii, jj); };
    const double ref = (1 - u) * ((1 - tt) * v(i, j) + tt * v(i + 1, j)) +
                       u * ((1 - tt) * v(i, j + 1) + tt * v(i + 1, j + 1));
    CHECK(t.coefficients(x, y).cl == Approx(ref).margin(1e-12));
  }
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < m.size(); ++j) CHECK(t.coefficients(a[i], m[j]).cl == d.cl(i, j));
  // CD: one Mach number, linear in alpha between -10 and 10 deg.
  CHECK(t.coefficients(0.0, 0.9).cd == Approx(0.03).margin(1e-15));
  CHECK(t.coefficients(deg_to_rad(10.0), 0.0).cd == 0.04);
  // CM: its own grid, Mach interpolation between 0.2 and 0.8.
  CHECK(t.coefficients(deg_to_rad(-5.0), 0.5).cm == Approx(0.02).margin(1e-15));
  CHECK(t.coefficients(deg_to_rad(5.0), 0.8).cm == 0.0);
  // Each coefficient is extrapolated from its own last breakpoint.
  const double cd_s = 0.04, as = deg_to_rad(10.0), x = deg_to_rad(12.0);
  const double b2 = (cd_s - 2.0 * std::sin(as) * std::sin(as)) / std::cos(as);
  CHECK(t.coefficients(x, 0.3).cd ==
        Approx(2.0 * std::sin(x) * std::sin(x) + b2 * std::cos(x)).margin(1e-12));
}

TEST_CASE("table: a full-circle table never extrapolates") {
  std::vector<double> a, m{0.0, 0.5};
  for (int k = -18; k <= 18; ++k) a.push_back(deg_to_rad(10.0 * k));
  std::vector<double> cl, cd, cm;
  for (double mm : m)
    for (double x : a) {
      cl.push_back(std::sin(2 * x) * (1 + mm));
      cd.push_back(1.0 - std::cos(2 * x) + 0.01);
      cm.push_back(-0.1 * std::sin(x));
    }
  table t(make_table_data("circle", a, m, cl, cd, cm), extrapolation_mode::error);
  table v(make_table_data("circle", a, m, cl, cd, cm));  // viterna accepted: nothing to do
  for (double x : {-pi, -3.0, -1.0, 0.3, 3.1, std::nextafter(pi, 0.0)}) {
    CHECK_NOTHROW(t.coefficients(x, 0.2));
    CHECK(v.coefficients(x, 0.2).cl == t.coefficients(x, 0.2).cl);
  }
  // -180 deg is a node; 180 deg wraps onto it.
  CHECK(t.coefficients(pi, 0.5).cd == t.coefficients(-pi, 0.5).cd);
  CHECK(t.coefficients(-pi, 0.0).cd == Approx(0.01).margin(1e-12));
}

TEST_CASE("table: malformed data and policies are parameter errors naming the member") {
  const std::vector<double> a{0.0, -0.1, 0.2}, m{0.0};
  const std::vector<double> v{0.0, 0.1, 0.2};
  try {
    (void)make_table_data("x", a, m, v, v, v);
    FAIL("no exception");
  } catch (const parameter_error& e) {
    CHECK(e.parameter() == "table_data.cl.alpha");
  }
  table_data d = make_table_data("x", {-0.1, 0.0, 0.2}, m, v, v, v);
  d.cd.values.pop_back();
  try {
    (void)table(d);
    FAIL("no exception");
  } catch (const parameter_error& e) {
    CHECK(e.parameter() == "table_data.cd.values");
  }
  d = make_table_data("x", {-0.1, 0.0, 0.2}, m, v, v, v);
  d.cm.mach = {0.5, 0.5};
  d.cm.values = {0, 0, 0, 0, 0, 0};
  CHECK_THROWS_AS(table(d), parameter_error);
  // Viterna needs -90 < alpha_first < 0 < alpha_last < 90 deg (or the full circle).
  const table_data wide = make_table_data("x", {-0.5, 0.0, 2.0}, m, v, v, v);
  try {
    (void)table(wide);
    FAIL("no exception");
  } catch (const parameter_error& e) {
    CHECK(e.parameter() == "table.extrapolation");
  }
  CHECK_NOTHROW(table(wide, extrapolation_mode::error));
  table t(make_table_data("x", {-0.1, 0.0, 0.2}, m, v, v, v));
  t.cd_max = -1;
  try {
    t.validate();
    FAIL("no exception");
  } catch (const parameter_error& e) {
    CHECK(e.parameter() == "table.cd_max");
  }
  CHECK_THROWS_AS(
      table(make_table_data("x", {-0.1, 0.0, 0.2}, m, v, v, v), extrapolation_mode::viterna, 0.0),
      parameter_error);
}

TEST_CASE("table: an alpha axis beyond +-pi (degrees for radians) is rejected, saying so",
          "[guards]") {
  const std::vector<double> m{0.0}, v3{0.0, 0.1, 0.2};
  auto message_of = [&](const std::vector<double>& alpha, const std::vector<double>& v) {
    try {
      (void)make_table_data("x", alpha, m, v, v, v);
    } catch (const parameter_error& e) {
      CHECK(e.parameter() == "table_data.cl.alpha");
      return std::string(e.what());
    }
    return std::string();
  };
  // -10, 0, 10 meant as degrees; and a "full circle" in degrees, once accepted as one
  CHECK_THAT(message_of({-10.0, 0.0, 10.0}, v3),
             Catch::Contains("radians expected; did you pass degrees?"));
  CHECK_THAT(message_of({-180.0, 0.0, 180.0}, v3),
             Catch::Contains("radians expected; did you pass degrees?"));
  CHECK_THAT(message_of({-0.1, 0.0, 3.5}, v3), Catch::Contains("did you pass degrees?"));
  // the full circle in radians (+-180 deg converted) is fine
  CHECK(message_of({deg_to_rad(-180.0), 0.0, deg_to_rad(180.0)}, v3).empty());
  CHECK(message_of({-pi, 0.0, pi}, v3).empty());
  // Mach numbers are >= 0
  try {
    (void)make_table_data("x", {-0.1, 0.0, 0.1}, {-0.2, 0.3}, {0, 0, 0, 0, 0, 0},
                          {0, 0, 0, 0, 0, 0}, {0, 0, 0, 0, 0, 0});
    FAIL("no exception");
  } catch (const parameter_error& e) {
    CHECK(e.parameter() == "table_data.cl.mach");
  }
}

TEST_CASE("table: an axis with subnormal spacing still interpolates (found by fuzzing)",
          "[guards]") {
  // Mach numbers 0 and 1e-310: the bucket width 1e-310 has no finite inverse; the locator's
  // bucket count was inf cast to an integer (undefined; a vector of 2^63 buckets in practice)
  const auto d = make_table_data("x", {-0.1, 0.1}, {0.0, 1e-310}, {0.0, 1.0, 2.0, 3.0},
                                 {0.01, 0.01, 0.01, 0.01}, {0, 0, 0, 0});
  const table t(d);
  CHECK(t.coefficients(0.0, 0.5e-310).cl == Approx(1.5));
  CHECK(t.coefficients(0.1, 1.0).cl == Approx(3.0));
}

TEST_CASE("table: implausible coefficients and radians for degrees are parameter errors",
          "[guards]") {
  const std::vector<double> a{-0.2, 0.0, 0.2}, m{0.0};
  const std::vector<double> cl{-1.2, 0.0, 1.2}, cd{0.02, 0.01, 0.02}, cm{0.01, 0.0, -0.01};
  auto error_of = [&](std::vector<double> alpha, std::vector<double> l, std::vector<double> d,
                      std::vector<double> c) {
    try {
      (void)make_table_data("foil", alpha, m, l, d, c);
    } catch (const parameter_error& e) {
      return std::pair<std::string, std::string>(e.parameter(), e.what());
    }
    return std::pair<std::string, std::string>();
  };
  CHECK(error_of(a, cl, cd, cm).first.empty());
  // the bounds are inclusive: |CL| = 5, CD = 0 and 3, |CM| = 2 pass
  CHECK(error_of(a, {-5.0, 0.0, 5.0}, {0.0, 0.0, 3.0}, {-2.0, 0.0, 2.0}).first.empty());
  auto e = error_of(a, cl, {0.02, -0.5, 0.02}, cm);
  CHECK(e.first == "table_data.cd.values");
  CHECK_THAT(e.second, Catch::Contains("CD = -0.5 is negative") && Catch::Contains("'foil'") &&
                           Catch::Contains("alpha 0 deg"));
  CHECK(error_of(a, cl, {0.02, 3.5, 0.02}, cm).first == "table_data.cd.values");
  CHECK(error_of(a, {-1.0, 0.0, 99999.0}, cd, cm).first == "table_data.cl.values");
  CHECK(error_of(a, cl, cd, {0.0, 0.0, -2.5}).first == "table_data.cm.values");
  // radians converted to radians again: +-0.35 "deg" with a stall-sized CL change
  const std::vector<double> tiny{deg_to_rad(-0.35), 0.0, deg_to_rad(0.35)};
  e = error_of(tiny, cl, cd, cm);
  CHECK(e.first == "table_data.cl.alpha");
  CHECK_THAT(e.second, Catch::Contains("radians?"));
  // a narrow axis with a physical slope (0.1 per degree) is fine, and so is a flat CL
  CHECK(error_of(tiny, {-0.035, 0.0, 0.035}, cd, cm).first.empty());
  CHECK(error_of(tiny, {0.3, 0.3, 0.3}, cd, cm).first.empty());
  // the same CL change over 7 deg (beyond 2 pi deg: a radian axis cannot span it) is taken
  const std::vector<double> wide{deg_to_rad(-3.5), 0.0, deg_to_rad(3.5)};
  CHECK(error_of(wide, cl, cd, cm).first.empty());
}

TEST_CASE("mach_range: tables, thin airfoil, run-time choice and radial distributions") {
  const std::vector<double> a{-0.2, 0.0, 0.2};
  const std::vector<double> v6{0.0, 0.01, 0.0, 0.0, 0.01, 0.0};
  table_data d = make_table_data("x", a, {0.1, 0.7}, v6, v6, v6);
  const table t(d);
  CHECK(t.mach_range().min == 0.1);
  CHECK(t.mach_range().max == 0.7);
  CHECK(airfoil::mach_range(t).contains(0.7));
  CHECK_FALSE(airfoil::mach_range(t).contains(0.71));
  CHECK_FALSE(airfoil::mach_range(t).contains(std::nan("")));
  // separate grids: the intersection of those with two or more Mach numbers
  d.cd = {a, {0.0, 0.3, 0.9}, std::vector<double>(9, 0.01)};
  d.cm = {a, {0.5}, {0.0, 0.0, 0.0}};  // Mach-independent: no limit
  const table s(d);
  CHECK(s.mach_range().min == 0.1);
  CHECK(s.mach_range().max == 0.7);
  d.cl = {a, {0.2}, {0.0, 0.0, 0.0}};
  d.cd = {a, {0.2}, {0.01, 0.01, 0.01}};
  const table one(d);  // every grid Mach-independent
  CHECK(one.mach_range().min == 0.0);
  CHECK(one.mach_range().max == std::numeric_limits<double>::infinity());
  // the thin airfoil: subsonic theory, up to Mach 1
  const thin_airfoil thin;
  CHECK(airfoil::mach_range(thin).min == 0.0);
  CHECK(airfoil::mach_range(thin).max == 1.0);
  const any_airfoil at(t), ath(thin);
  CHECK(at.mach_range().max == 0.7);
  CHECK(airfoil::mach_range(ath).max == 1.0);
  // radial: the section at the radius
  radial_distribution<> r(ath);
  r.add(0.5, at);
  CHECK(airfoil::mach_range(r, 0.2).max == 1.0);
  CHECK(airfoil::mach_range(r, 0.6).max == 0.7);
  CHECK(airfoil::section_mach_range(r, 0.6).min == 0.1);
  CHECK(airfoil::section_mach_range(t, 0.6).max == 0.7);
  // a model that states no range: valid at any Mach number
  struct plain {
    airfoil::coefficients coefficients(double, double) const { return {}; }
  };
  static_assert(airfoil_model<plain> && !mach_ranged_airfoil<plain>);
  CHECK(airfoil::mach_range(plain{}).max == std::numeric_limits<double>::infinity());
}

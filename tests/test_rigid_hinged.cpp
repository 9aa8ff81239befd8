// Rigid hinged blade: kinematic chain vs the thesis's closed form, Jacobi integral, frequencies.
#include <catch2/catch.hpp>

#include <random>

#include "azimuth/blade/rigid_hinged.hpp"
#include "azimuth/integrate/odeint.hpp"

using namespace azimuth;

namespace {

// Uniform blade, mass from the flap hinge (or given start) to the tip.
blade::rigid_hinged make_blade(double eb, double ez, double m = 0.2, double radius = 1.0,
                               bool gravity = true) {
  blade::rigid_hinged_params p;
  p.planform.radius = radius;
  p.planform.root_cutout = 0.1 * radius;
  p.planform.chord = geometry::radial_function::constant(0.05 * radius);
  p.planform.stations = 12;
  p.hub.flap_hinge_offset = eb;
  p.hub.lag_hinge_offset = ez;
  p.mass_per_length = geometry::radial_function::constant(m);
  p.mass_start = 0;
  p.gravity = gravity;
  return blade::rigid_hinged(p);
}

// Independent Jacobi integral: point masses along the blade (midpoint rule), positions from the
// kinematic chain, relative velocities by central differences in the hinge angles.
double point_mass_jacobi(const blade::rigid_hinged& b, const blade::rigid_hinged::state& s,
                         double omega, double g, double m) {
  const double ez = b.params().hub.lag_hinge_offset, R = b.params().planform.radius;
  const int n = 4000;
  const double h = (R - ez) / n, eps = 1e-6;
  double sum = 0;
  for (int j = 0; j < n; ++j) {
    const double r = ez + (j + 0.5) * h, dm = m * h;
    auto pos = [&](double beta, double zeta) {
      return b.section_transform(0, beta, zeta, 0, r).translation;
    };
    const vec3 p = pos(s[0], s[2]);
    const vec3 dpdb = (pos(s[0] + eps, s[2]) - pos(s[0] - eps, s[2])) / (2 * eps);
    const vec3 dpdz = (pos(s[0], s[2] + eps) - pos(s[0], s[2] - eps)) / (2 * eps);
    const vec3 v = dpdb * s[1] + dpdz * s[3];
    sum += dm * (0.5 * v.squaredNorm() - 0.5 * omega * omega * (sq(p.x()) + sq(p.y())) + g * p.z());
  }
  return sum;
}

}  // namespace

TEST_CASE("kinematic chain reproduces the thesis's Denavit-Hartenberg closed form (eq. 3.15)",
          "[kinematics]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ang(-0.6, 0.6);
  const double e = 0.0191;
  for (int trial = 0; trial < 50; ++trial) {
    const double th = ang(rng), be = ang(rng), ze = ang(rng), ri = 0.2 + 0.6 * (trial / 50.0);
    const auto a = rot_x(th) * trans_x(e) * rot_y(be) * rot_z(ze) * trans_x(ri - e);
    const double cb = std::cos(be), sb = std::sin(be), cz = std::cos(ze), sz = std::sin(ze);
    const double ct = std::cos(th), st = std::sin(th);
    Eigen::Matrix4d ref;
    ref << cb * cz, -cb * sz, sb, e + cb * cz * (ri - e),  //
        ct * sz + st * sb * cz, ct * cz - st * sb * sz, -st * cb,
        (ct * sz + st * sb * cz) * (ri - e), st * sz - ct * sb * cz, st * cz + ct * sb * sz,
        ct * cb, (st * sz - ct * sb * cz) * (ri - e), 0, 0, 0, 1;
    REQUIRE((a.matrix() - ref).cwiseAbs().maxCoeff() < 1e-14);
    // eq. 3.16 displacements are the translation minus the undeformed radius
    REQUIRE(a.translation.x() - ri == Approx(e - ri + cb * cz * (ri - e)).margin(1e-14));
  }
}

TEST_CASE("section poses: positions from the chain, velocities = time derivative of positions",
          "[kinematics]") {
  const auto b = make_blade(0.03, 0.06);
  const double omega = 10, bd = 0.7, zd = -0.4, b0 = 0.1, z0 = 0.05;
  auto state_at = [&](double t) {
    return blade::rigid_hinged::state{b0 + bd * t, bd, z0 + zd * t, zd};
  };
  auto drive_at = [&](double t) {
    blade_drive d;
    d.psi = 0.3 + omega * t;
    d.omega = omega;
    d.pitch = 0.1;
    return d;
  };
  std::vector<section_pose> p0, pp, pm;
  const double h = 1e-6;
  b.poses(state_at(0), drive_at(0), p0);
  b.poses(state_at(h), drive_at(h), pp);
  b.poses(state_at(-h), drive_at(-h), pm);
  for (std::size_t i = 0; i < p0.size(); ++i) {
    const auto tr = b.section_transform(drive_at(0).psi, b0, z0, p0[i].pitch, p0[i].radius);
    REQUIRE((tr.translation - p0[i].position).norm() < 1e-14);
    REQUIRE((tr.rotation.col(0) - p0[i].span).norm() < 1e-14);
    // pitched chord = cos(theta) chord + sin(theta) normal
    const vec3 pitched = std::cos(p0[i].pitch) * p0[i].chord + std::sin(p0[i].pitch) * p0[i].normal;
    REQUIRE((tr.rotation.col(1) - pitched).norm() < 1e-14);
    const vec3 fd = (pp[i].position - pm[i].position) / (2 * h);
    REQUIRE((fd - p0[i].velocity).norm() < 1e-6 * p0[i].velocity.norm());
  }
}

TEST_CASE("Jacobi integral is conserved in vacuum (nonlinear flap-lag, gravity, offsets)",
          "[dynamics]") {
  const double m = 0.2, omega = 20, g = 9.81;
  for (auto [eb, ez] : {std::pair{0.05, 0.05}, std::pair{0.02, 0.08}}) {
    const auto b = make_blade(eb, ez, m);
    blade::rigid_hinged::state s{deg_to_rad(12), 3.0, deg_to_rad(-8), -2.0};
    // model's closed-form integral vs an independent point-mass evaluation
    REQUIRE(b.jacobi_integral(s, omega, g) ==
            Approx(point_mass_jacobi(b, s, omega, g, m)).epsilon(1e-6));
    const double h0 = b.jacobi_integral(s, omega, g);
    auto ws = b.make_workspace(1);
    auto drive = [&](int, double t) {
      blade_drive d;
      d.psi = omega * t;
      d.omega = omega;
      d.gravity = g;
      return d;
    };
    auto no_loads = [](double, std::span<const std::vector<section_pose>>,
                       std::span<std::vector<section_load>> out) {
      for (auto& v : out)
        for (auto& l : v) l = section_load{};
    };
    integrate::rk4 rk;
    const double dt = 2 * pi / omega / 400;
    double worst = 0;
    for (int i = 0; i < 4000; ++i) {  // 10 revolutions
      b.advance(std::span(&s, 1), ws, i * dt, dt, drive, no_loads, rk);
      worst = std::max(worst, std::abs(b.jacobi_integral(s, omega, g) - h0));
    }
    // the lag swings by degrees, so the motion is truly nonlinear; h stays put
    REQUIRE(worst < 1e-8 * std::abs(h0));
    REQUIRE(point_mass_jacobi(b, s, omega, g, m) == Approx(h0).epsilon(1e-6));
  }
}

namespace {
// Period [s] of a free oscillation from upward zero crossings (linear interpolation).
template <class Getter>
double measured_period(const blade::rigid_hinged& b, blade::rigid_hinged::state s, double omega,
                       double dt, int steps, Getter get) {
  auto ws = b.make_workspace(1);
  auto drive = [&](int, double t) {
    blade_drive d;
    d.psi = omega * t;
    d.omega = omega;
    return d;
  };
  auto no_loads = [](double, std::span<const std::vector<section_pose>>,
                     std::span<std::vector<section_load>> out) {
    for (auto& v : out)
      for (auto& l : v) l = section_load{};
  };
  integrate::rk4 rk;
  std::vector<double> crossings;
  double prev = get(s);
  for (int i = 0; i < steps; ++i) {
    b.advance(std::span(&s, 1), ws, i * dt, dt, drive, no_loads, rk);
    const double cur = get(s);
    if (prev < 0 && cur >= 0) crossings.push_back((i + prev / (prev - cur)) * dt);
    prev = cur;
  }
  REQUIRE(crossings.size() >= 3);
  return (crossings.back() - crossings.front()) / (crossings.size() - 1);
}
}  // namespace

TEST_CASE("linearized flap and lag frequencies match the nu formulas", "[dynamics]") {
  const double omega = 30;
  for (double e : {0.0, 0.05, 0.1}) {
    // uniform blade from the hinge to the tip: nu_b^2 = 1 + 1.5 e/(1-e), nu_z^2 = 1.5 e/(1-e)
    blade::rigid_hinged_params p;
    p.planform.root_cutout = 0.15;
    p.hub.flap_hinge_offset = e;
    p.hub.lag_hinge_offset = e;
    p.mass_per_length = geometry::radial_function::constant(1.0);
    p.gravity = false;
    const blade::rigid_hinged b(p);
    const double nub = std::sqrt(1 + 1.5 * e / (1 - e));
    REQUIRE(b.flap_frequency_squared(omega) == Approx(nub * nub).epsilon(1e-9));
    const double tb = measured_period(b, {1e-4, 0, 0, 0}, omega, 2 * pi / omega / 200, 4000,
                                      [](const auto& s) { return s[0]; });
    CHECK(2 * pi / tb / omega == Approx(nub).epsilon(1e-5));
    if (e > 0) {
      const double nuz = std::sqrt(1.5 * e / (1 - e));
      REQUIRE(b.lag_frequency_squared(omega) == Approx(nuz * nuz).epsilon(1e-9));
      const double tz =
          measured_period(b, {0, 0, 1e-4, 0}, omega, 2 * pi / omega / 100,
                          static_cast<int>(100 * 6 / nuz), [](const auto& s) { return s[2]; });
      CHECK(2 * pi / tz / omega == Approx(nuz).epsilon(1e-5));
    }
  }
  SECTION("a hinge spring raises the frequency by k / (I Omega^2)") {
    blade::rigid_hinged_params p;
    p.hub.flap_hinge_offset = 0.04;
    p.hub.lag_hinge_offset = 0.04;
    p.planform.root_cutout = 0.04;  // the strips outboard of the hinges (no loads here anyway)
    p.mass_per_length = geometry::radial_function::constant(1.0);
    p.gravity = false;
    const double ib = std::pow(1 - 0.04, 3) / 3;
    p.flap.spring = 0.2 * ib * omega * omega;
    p.lag.spring = 0.1 * ib * omega * omega;
    p.lag.locked = false;
    const blade::rigid_hinged b(p);
    const double nub = std::sqrt(1 + 1.5 * 0.04 / 0.96 + 0.2);
    const double nuz = std::sqrt(1.5 * 0.04 / 0.96 + 0.1);
    const double tb = measured_period(b, {1e-4, 0, 0, 0}, omega, 2 * pi / omega / 200, 4000,
                                      [](const auto& s) { return s[0]; });
    const double tz = measured_period(b, {0, 0, 1e-4, 0}, omega, 2 * pi / omega / 100, 4000,
                                      [](const auto& s) { return s[2]; });
    CHECK(2 * pi / tb / omega == Approx(nub).epsilon(1e-5));
    CHECK(2 * pi / tz / omega == Approx(nuz).epsilon(1e-5));
  }
}

TEST_CASE("a blade locked at both hinges needs no mass (one rule with the case files)",
          "[errors]") {
  blade::rigid_hinged_params p;
  p.flap.locked = p.lag.locked = true;
  p.mass_per_length = geometry::radial_function::constant(0.0);
  CHECK_NOTHROW(blade::rigid_hinged(p));
  p.lag.locked = false;  // a free hinge needs the blade's mass
  CHECK_THROWS_WITH(blade::rigid_hinged(p), Catch::Contains("mass_per_length"));
}

TEST_CASE("locked degrees of freedom stay at their presets", "[dynamics]") {
  blade::rigid_hinged_params p;
  p.hub.flap_hinge_offset = 0.04;
  p.hub.lag_hinge_offset = 0.04;
  p.planform.root_cutout = 0.04;
  p.mass_per_length = geometry::radial_function::constant(1.0);
  p.lag.locked = true;
  p.lag.preset = 0.02;
  const blade::rigid_hinged b(p);
  auto s = b.initial_state();
  s[0] = 0.1;
  auto ws = b.make_workspace(1);
  auto drive = [](int, double t) {
    blade_drive d;
    d.psi = 10 * t;
    d.omega = 10;
    d.gravity = 9.81;
    return d;
  };
  auto no_loads = [](double, std::span<const std::vector<section_pose>>,
                     std::span<std::vector<section_load>> out) {
    for (auto& v : out)
      for (auto& l : v) l = section_load{};
  };
  integrate::dopri5 dp;
  for (int i = 0; i < 100; ++i)
    b.advance(std::span(&s, 1), ws, i * 0.01, 0.01, drive, no_loads, dp);
  REQUIRE(s[2] == 0.02);
  REQUIRE(s[3] == 0.0);
  REQUIRE(s[0] != Approx(0.1));  // the flap moved
}

TEST_CASE("impossible geometry and parameters are rejected with the parameter's name", "[errors]") {
  auto base = [] {
    blade::rigid_hinged_params p;
    p.mass_per_length = geometry::radial_function::constant(1.0);
    return p;
  };
  auto expect = [](blade::rigid_hinged_params p, const std::string& name) {
    try {
      blade::rigid_hinged b(p);
      FAIL("no exception for " << name);
    } catch (const parameter_error& e) {
      CHECK(e.parameter() == name);
      CHECK(std::string(e.what()).find(name) != std::string::npos);
    }
  };
  {
    auto p = base();
    p.planform.root_cutout = 1.2;
    expect(p, "planform.root_cutout");
  }
  {
    auto p = base();
    p.planform.chord = geometry::radial_function::linear(0.0, 0.1, 1.0, -0.05);
    expect(p, "planform.chord");
  }
  {
    auto p = base();
    p.planform.radius = -1;
    expect(p, "planform.radius");
  }
  {
    auto p = base();
    p.planform.twist = {{0.5, 0.2}, {0.0, 0.1}};
    expect(p, "planform.twist");
  }
  {
    auto p = base();
    p.hub.flap_hinge_offset = 0.1;
    p.hub.lag_hinge_offset = 0.05;
    expect(p, "hub.lag_hinge_offset");
  }
  {
    // strips inboard of the lag hinge (the default cut-out 0 with an offset): rejected
    auto p = base();
    p.planform.root_cutout = 0;
    p.hub.flap_hinge_offset = p.hub.lag_hinge_offset = 0.05;
    expect(p, "planform.root_cutout");
  }
  {
    // a flap inertia that implies a blade of tonnes (S^2 / I against the blade's mass)
    auto p = base();
    p.flap_first_moment = 0.5;
    p.flap_inertia = 1e-9;
    expect(p, "rigid_hinged_params.flap_inertia");
  }
  {
    auto p = base();
    p.flap.preset = 1e300;
    expect(p, "rigid_hinged_params.flap.preset");
  }
  {
    auto p = base();
    p.planform.stations = 0;
    expect(p, "planform.stations");
  }
  {
    auto p = base();
    p.lag.damper = -1;
    expect(p, "rigid_hinged_params.lag.damper");
  }
  {
    auto p = base();
    p.mass_per_length = geometry::radial_function::constant(0.0);
    expect(p, "rigid_hinged_params.mass_per_length");
  }
}

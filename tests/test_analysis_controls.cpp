// Revolution analysis (Fourier harmonics, coefficients) and controls (pitch law, ramps).
#include <catch2/catch.hpp>

#include "azimuth/analysis/revolution.hpp"
#include "azimuth/blade/rigid_hinged.hpp"
#include "azimuth/control/controls.hpp"
#include "azimuth/io/csv.hpp"

#include <string>
#include <utility>

using namespace azimuth;

TEST_CASE("Fourier integration recovers the harmonics exactly despite higher harmonics",
          "[analysis]") {
  const int n = 36, nb = 4;
  analysis::revolution_accumulator acc(n, nb, blade::rigid_hinged::observables);
  const double b0 = 0.05, a1 = 0.02, b1 = -0.03;
  geometry::planform p;
  p.radius = 2;
  p.chord = geometry::radial_function::constant(0.1);
  bool done = false;
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < nb; ++k) {
      const double psi = 2 * pi * (i + 1) / n + 2 * pi * k / nb + 0.1;
      const double beta = b0 - a1 * std::cos(psi) - b1 * std::sin(psi) + 0.01 * std::cos(2 * psi) +
                          0.004 * std::sin(5 * psi);
      const std::array<double, 2> v{beta, 0.5 * beta};
      acc.add_blade(k, psi, v);
    }
    // hub loads varying over the revolution: their means are what the summary must give
    const double ph = 2 * pi * (i + 1) / n;
    done = acc.end_sample(100.0, 10.0, vec3(3 * std::cos(ph) + 1, 2, 100),
                          vec3(0.5, -0.25 + std::sin(ph), -10));
  }
  REQUIRE(done);
  const auto r = acc.finish(1.2, 30.0, p, 0.1, 1.0);
  CHECK(r.flap().beta0 == Approx(b0).epsilon(1e-13));
  CHECK(r.flap().a1 == Approx(a1).epsilon(1e-12));
  CHECK(r.flap().b1 == Approx(b1).epsilon(1e-12));
  CHECK(r.flap().beta1c() == -r.flap().a1);
  CHECK(r.lag().a1 == Approx(0.5 * a1).epsilon(1e-12));
  const double ct = 100.0 / (1.2 * pi * 4 * sq(60.0));
  CHECK(r.ct == Approx(ct).epsilon(1e-14));
  CHECK(r.cq == Approx(10.0 / (1.2 * pi * 4 * sq(60.0) * 2)).epsilon(1e-14));
  CHECK(r.ct_over_sigma == Approx(ct / (4 * 0.1 / (pi * 2))).epsilon(1e-14));
  CHECK(analysis::tip_path_plane_angle(-0.02, r.flap()) == Approx(-0.02 + a1));
  CHECK((r.hub_force - vec3(1, 2, 100)).norm() < 1e-12);
  CHECK((r.hub_moment - vec3(0.5, -0.25, -10)).norm() < 1e-12);
  // CP = P / (rho A (Omega R)^3) with P = Q Omega, i.e. CP = CQ; FM = CT^1.5 / (sqrt 2 CP)
  const double cp = 10.0 * 30.0 / (1.2 * pi * 4 * std::pow(60.0, 3));
  CHECK(r.cp == Approx(cp).epsilon(1e-14));
  CHECK(r.figure_of_merit == Approx(std::pow(ct, 1.5) / (std::sqrt(2.0) * cp)).epsilon(1e-14));
  REQUIRE(r.observables.size() == 2);
  CHECK(r.observables[1].name == "lag");
  CHECK(-r.observables[1].h.cos == Approx(0.5 * a1).epsilon(1e-12));  // Harris: a1 = -x1c
}

TEST_CASE("pitch law, collective references, rotor-speed and density ramps", "[controls]") {
  geometry::planform p;
  p.radius = 1.0;
  p.root_cutout = 0.2;
  p.twist = geometry::radial_function::linear(0.2, 0.0, 1.0, -0.16);  // -0.2 rad/m
  controls c;
  c.collective = 0.2;
  c.a1_cyclic = 0.01;
  c.b1_cyclic = -0.02;
  c.reference = collective_reference::r75;
  // theta75 = theta0 + twist(0.75) -> theta0 = 0.2 + 0.11
  CHECK(c.theta0(p) == Approx(0.2 + 0.11));
  c.reference = collective_reference::root;
  CHECK(c.theta0(p) == Approx(0.2));
  c.reference = collective_reference::zero_twist;
  CHECK(c.theta0(p) == Approx(0.2));
  CHECK(c.pitch(p, pi / 2) == Approx(0.2 + 0.02));  // - B1 sin(90)
  CHECK(c.pitch(p, 0) == Approx(0.2 - 0.01));       // - A1 cos(0)
  c.omega = 10;
  c.spinup_time = 2;
  CHECK(c.rotor_speed(1) == Approx(5));
  CHECK(c.rotor_speed(3) == Approx(10));
  // azimuth is the integral of the rotor speed (trapezoid on a fine grid)
  double psi = 0;
  const int n = 40000;
  for (int i = 0; i < n; ++i)
    psi += 0.5 * (c.rotor_speed(3.0 * i / n) + c.rotor_speed(3.0 * (i + 1) / n)) * 3.0 / n;
  CHECK(c.azimuth(3.0) == Approx(psi).epsilon(1e-8));
  CHECK(c.rotor_acceleration(1.0) == Approx(5));
  flight_condition f;
  f.density_ramp_time = 0.5;
  CHECK(f.density_factor(0.25) == Approx(0.5));
  CHECK(f.density_factor(1.0) == 1.0);
  f.speed = 10;
  f.shaft_tilt = deg_to_rad(5);  // aft tilt: the air comes up through the disc
  CHECK(f.freestream().z() > 0);
  CHECK(f.freestream().x() == Approx(10 * std::cos(deg_to_rad(5))));
}

TEST_CASE("csv reader reports the file and line of a malformed row", "[io]") {
  const std::string path = "test_analysis_controls_bad.csv";
  {
    std::ofstream out(path);
    out << "# comment\nsweep,case,mu\ncollective,1,0.08\ncollective,2\n";
  }
  try {
    io::read_csv(path);
    FAIL("no exception");
  } catch (const file_error& e) {
    CHECK(e.line() == 4);
    CHECK(std::string(e.what()).find(path + ":4") != std::string::npos);
  }
  {
    std::ofstream out(path);
    out << "sweep,case,mu\ncollective,1,0.0x8\n";
  }
  const auto t = io::read_csv(path);
  CHECK_THROWS_WITH(t.number(0, "mu"), Catch::Contains(path + ":2") && Catch::Contains("0.0x8"));
  CHECK_THROWS_AS(io::read_csv("does/not/exist.csv"), file_error);
  std::remove(path.c_str());
}

TEST_CASE("controls: pitch beyond +-90 deg and an unset rotor speed are rejected",
          "[controls][guards]") {
  // degrees where radians are expected: 8 "deg" flies 8 rad = 458 deg
  auto message_of = [](const controls& c) -> std::pair<std::string, std::string> {
    try {
      c.validate();
    } catch (const parameter_error& e) {
      return {e.parameter(), e.what()};
    }
    return {};
  };
  controls c;
  c.omega = 30;
  c.collective = deg_to_rad(8);
  c.b1_cyclic = deg_to_rad(-2);
  CHECK_NOTHROW(c.validate());
  c.collective = deg_to_rad(90);  // the limit itself passes
  CHECK_NOTHROW(c.validate());
  struct bad {
    double controls::*member;
    const char* name;
    double value;
  };
  for (const bad& b : {bad{&controls::collective, "controls.collective", 8.0},
                       bad{&controls::collective, "controls.collective", -1.6},
                       bad{&controls::a1_cyclic, "controls.a1_cyclic", 2.0},
                       bad{&controls::b1_cyclic, "controls.b1_cyclic", -5.0}}) {
    controls d = c;
    d.*(b.member) = b.value;
    const auto [name, what] = message_of(d);
    INFO(b.name << " = " << b.value << ": " << what);
    CHECK(name == b.name);
    CHECK_THAT(what, Catch::Contains("radians expected; did you pass degrees?"));
  }
  // the rotor speed has no default: a forgotten Omega is an error, not 1 rad/s
  controls unset;
  unset.collective = deg_to_rad(8);
  const auto [name, what] = message_of(unset);
  CHECK(name == "controls.omega");
  CHECK_THAT(what, Catch::Contains("must be set"));
}

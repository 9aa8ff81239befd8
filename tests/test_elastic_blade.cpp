// The elastic blade (Hodges beam) as a blade model of the rotor: its pairing with integrators
// (a wrong pair does not compose), and the Harris rotor with stiff articulated elastic blades
// against the rigid hinged blades (an independent model: Lagrange's hinge equations, RK4).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "azimuth/airfoil/airfoil.hpp"
#include "azimuth/airfoil/table.hpp"
#include "azimuth/airfoil/thin_airfoil.hpp"
#include "azimuth/detail/config.hpp"
#include "azimuth_examples/harris_rotor.hpp"

using namespace azimuth;

namespace {

template <class B, class I>
concept composes = requires {
  typename rotor_solver<B, wake::frozen<wake::uniform>, airfoil::thin_airfoil, I>;
};

// The Harris rotor flown at the measured collective with 12 strips, rigid blades ...
harris::run_settings rigid_settings() {
  harris::run_settings rs;
  rs.stations = 12;
  rs.trim = false;
  rs.max_revolutions = 60;
  return rs;
}
// ... and with elastic ones of every stiffness x 100 on 8 elements.
harris::run_settings stiff_beam_settings() {
  harris::run_settings rb = rigid_settings();
  rb.blade = blade_kind::beam;
  rb.stiffness_scale = 100;
  rb.elements = 8;
  return rb;
}

}  // namespace

static_assert(blade::blade_model<blade::elastic_blade>);
static_assert(integrate::integrator_of_kind<integrate::generalized_alpha,
                                            blade::elastic_blade::integrator_kind>);
static_assert(
    !integrate::integrator_of_kind<integrate::rk4, blade::elastic_blade::integrator_kind>);
static_assert(!integrate::integrator_of_kind<integrate::generalized_alpha,
                                             blade::rigid_hinged::integrator_kind>);
static_assert(composes<blade::elastic_blade, integrate::generalized_alpha>);
static_assert(!composes<blade::elastic_blade, integrate::rk4>);
static_assert(!composes<blade::rigid_hinged, integrate::generalized_alpha>);
static_assert(composes<blade::rigid_hinged, integrate::rk4>);

TEST_CASE("Elastic blade: bad parameters name the parameter", "[elastic_blade]") {
  auto p = harris::elastic_blade_params();
  SECTION("stiffness scale") {
    p.stiffness_scale = 0;
    REQUIRE_THROWS_WITH(blade::elastic_blade(p), Catch::Contains("stiffness_scale"));
  }
  SECTION("root offset outside the cut-out") {
    p.root_offset = 0.5;
    REQUIRE_THROWS_WITH(blade::elastic_blade(p), Catch::Contains("root_offset"));
  }
  SECTION("massless section") {
    p.section.mass_per_length = 0.0;
    REQUIRE_THROWS_WITH(blade::elastic_blade(p), Catch::Contains("mass_per_length"));
  }
}

TEST_CASE("Elastic blade at rest: observables and poses of the undeformed blade",
          "[elastic_blade]") {
  const blade::elastic_blade b(harris::elastic_blade_params());
  const auto s = b.initial_state();
  for (double v : b.observe(s)) REQUIRE(std::abs(v) < 1e-14);
  blade_drive d;
  d.psi = 0.3;
  d.omega = harris::omega;
  d.pitch = 0.1;
  std::vector<section_pose> poses;
  b.poses(s, d, poses);
  REQUIRE(poses.size() == b.section_count());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const auto& st = b.stations()[k];
    const vec3 r(st.r * std::cos(d.psi), st.r * std::sin(d.psi), 0);
    REQUIRE((poses[k].position - r).norm() < 1e-12);
    // rigid rotation about +z at Omega: v = Omega z x r
    REQUIRE((poses[k].velocity - d.omega * vec3(-r.y(), r.x(), 0)).norm() < 1e-9);
    REQUIRE(poses[k].pitch == Approx(d.pitch + st.twist));
    REQUIRE((poses[k].span - vec3(std::cos(d.psi), std::sin(d.psi), 0)).norm() < 1e-12);
  }
}

// Under the sanitizers the next test is left out ([long]): the sprung, preconed test after it
// flies the same stiff beam and rigid blade at collective:4, through the same code and the spring.
#if AZIMUTH_ASAN
#define AZIMUTH_LONG_UNDER_SANITIZERS "[long]"
#else
#define AZIMUTH_LONG_UNDER_SANITIZERS ""
#endif

TEST_CASE("Stiff articulated elastic blades reproduce the rigid hinged blades (Harris rotor)",
          "[elastic_blade][harris]" AZIMUTH_LONG_UNDER_SANITIZERS) {
  // Collective-sweep points flown at the measured collective (no trim), frozen Drees inflow: the
  // beam with every stiffness x 100 against the rigid blade with the same S_beta, I_beta and lag
  // damper (issue 10: within 0.05 deg on beta0, a1, b1; all points: docs/elastic_blade.md).
  const std::string data = AZIMUTH_DATA_DIR;
  const airfoil::table foil(airfoil::read_cld(data + "/23573.cld"));
  const auto cases = harris::read_conditions(data + "/harris_conditions.csv");
  const harris::run_settings rs = rigid_settings(), rb = stiff_beam_settings();
  const int points[] = {1, 4, 6};
  for (int index : points) {
    const auto& c = *std::find_if(cases.begin(), cases.end(), [&](const auto& x) {
      return x.sweep == "collective" && x.index == index;
    });
    const auto r = harris::run_point(harris::make_case(c, foil, rs), c);
    const auto e = harris::run_point(harris::make_case(c, foil, rb), c);
    REQUIRE(r.run.converged);
    REQUIRE(e.run.converged);
    const auto fr = r.flap();
    const auto fe = e.flap();
    INFO("collective " << index << ": rigid beta0 a1 b1 = " << rad_to_deg(fr.beta0) << " "
                       << rad_to_deg(fr.a1) << " " << rad_to_deg(fr.b1) << ", beam "
                       << rad_to_deg(fe.beta0) << " " << rad_to_deg(fe.a1) << " "
                       << rad_to_deg(fe.b1) << " deg");
    REQUIRE(std::abs(rad_to_deg(fe.beta0 - fr.beta0)) < 0.05);
    REQUIRE(std::abs(rad_to_deg(fe.a1 - fr.a1)) < 0.05);
    REQUIRE(std::abs(rad_to_deg(fe.b1 - fr.b1)) < 0.05);
    // the elastic deflections of a stiff blade are small
    const auto& tf = e.last().find("tip_flap")->h;
    REQUIRE(std::abs(tf.mean) < 1e-3);
  }
}

TEST_CASE("Stiff elastic blades with a flap spring and a precone reproduce the rigid blades",
          "[elastic_blade][harris]") {
  // The hub's hinge spring, damper and precone act at the beam's hinge as at the rigid blade's:
  // a flap spring of 0.2 I_beta Omega^2 about a 3 deg precone at collective:4, flown at the
  // measured collective, stiff beam (x 100) against the rigid blade (within 0.05 deg)
  const std::string data = AZIMUTH_DATA_DIR;
  const airfoil::table foil(airfoil::read_cld(data + "/23573.cld"));
  const auto cases = harris::read_conditions(data + "/harris_conditions.csv");
  const auto& c = *std::find_if(cases.begin(), cases.end(), [](const auto& x) {
    return x.sweep == "collective" && x.index == 4;
  });
  const harris::run_settings rs = rigid_settings(), rb = stiff_beam_settings();
  const double spring = 0.2 * harris::flap_inertia * harris::omega * harris::omega;
  rotor_case rigid = harris::make_case(c, foil, rs), beam = harris::make_case(c, foil, rb);
  for (auto* h : {&rigid.blade.rigid()->flap, &beam.blade.beam()->flap}) {
    h->spring = spring;
    h->preset = deg_to_rad(3.0);
  }
  const auto free = harris::run_point(harris::make_case(c, foil, rs), c);
  const auto r = harris::run_point(rigid, c), e = harris::run_point(beam, c);
  REQUIRE(free.run.converged);
  REQUIRE(r.run.converged);
  REQUIRE(e.run.converged);
  const auto fr = r.flap(), fe = e.flap();
  // the coning of a sprung hinge: the hinge moment balance I Omega^2 (nu0^2 beta0 - nu0^2
  // beta0_free) = -k (beta0 - precone), nu0^2 = 1 + e S / I, the aerodynamic moment the same
  // (to the change of inflow the coning makes)
  const double nu02 = 1 + harris::hinge_offset * harris::weight_moment / harris::flap_inertia;
  const double kstar = 0.2;
  const double expected = (nu02 * free.flap().beta0 + kstar * deg_to_rad(3.0)) / (nu02 + kstar);
  INFO("rigid beta0 a1 b1 = " << rad_to_deg(fr.beta0) << " " << rad_to_deg(fr.a1) << " "
                              << rad_to_deg(fr.b1) << ", beam " << rad_to_deg(fe.beta0) << " "
                              << rad_to_deg(fe.a1) << " " << rad_to_deg(fe.b1) << " deg");
  INFO("free coning " << rad_to_deg(free.flap().beta0) << " deg, spring balance "
                      << rad_to_deg(expected) << " deg");
  CHECK(std::abs(rad_to_deg(fr.beta0 - expected)) < 0.1);
  CHECK(std::abs(rad_to_deg(fe.beta0 - fr.beta0)) < 0.05);
  CHECK(std::abs(rad_to_deg(fe.a1 - fr.a1)) < 0.05);
  CHECK(std::abs(rad_to_deg(fe.b1 - fr.b1)) < 0.05);
}

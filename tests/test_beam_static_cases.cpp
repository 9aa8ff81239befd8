// Static beam cases run through the driver's code path (case file -> model -> run -> CSV):
// A the elastica, B the roll-up to a full turn, F a hingeless blade's steady rotating state
// against the static solution under its centrifugal loads computed here.
#include <catch2/catch.hpp>

#include <cstdio>

#include "azimuth/io/beam_case.hpp"
#include "azimuth/io/csv.hpp"
#include "beam_reference.hpp"

using namespace azimuth;
using namespace azimuth::blade;

namespace {

const std::string cases = std::string(AZIMUTH_SOURCE_DIR "/examples/beam/cases/");

}  // namespace

TEST_CASE("A: elastica of a cantilever under a tip load, lambda 1 to 16, within 0.5%", "[beam]") {
  const auto c = io::read_beam_case(cases + "a_elastica.toml");
  const auto beam = io::make_beam(c);
  const auto r = io::run_beam_case(c, beam);
  const auto ref = beam_reference::table("## A.");
  REQUIRE(ref.size() == 9);  // header + lambda = 1, 2, 3, 4, 5, 8, 10, 16
  const int tip = beam.node_count() - 1;
  double worst = 0;
  for (std::size_t k = 1; k < ref.size(); ++k) {
    const double lambda = beam_reference::number(ref[k][0]);
    std::size_t j = 0;
    while (j < r.factors.size() && r.factors[j] != lambda) ++j;
    REQUIRE(j < r.factors.size());  // the case solves every tabulated lambda (P L^2/EI = factor)
    const vec3 u = beam.displacement(r.states[j], tip);
    const double rot = -beam.rotation_vectors(r.states[j]).back().y();
    const double got[3] = {-u.x(), u.z(), rot};
    for (int q = 0; q < 3; ++q) {
      const double want = beam_reference::number(ref[k][q + 1]);
      const double err = std::abs(got[q] - want) / want;
      worst = std::max(worst, err);
      INFO("lambda " << lambda << " column " << ref[0][q + 1] << ": " << got[q] << " vs " << want);
      REQUIRE(err < 0.005);
    }
  }
  WARN("elastica: largest relative error " << worst);
}

TEST_CASE("B: roll-up by a tip moment to a full double turn (lambda = 2), within 0.1%", "[beam]") {
  const auto c = io::read_beam_case(cases + "b_rollup.toml");
  const auto beam = io::make_beam(c);
  const auto r = io::run_beam_case(c, beam);
  const auto ref = beam_reference::table("## B.");
  REQUIRE(ref.size() == 4);  // lambda, u_x, u_y, WM parameter rows
  const int tip = beam.node_count() - 1;
  const double len = beam.length(), ei = 1.0 / c.params.sections[0].compliance(5, 5);
  const double moment = c.params.point_loads[0].moment.z();
  double worst = 0;
  for (std::size_t k = 1; k < ref[0].size(); ++k) {
    const double lambda = beam_reference::number(ref[0][k]);
    std::size_t j = 0;
    while (j < r.factors.size() && std::abs(r.factors[j] - lambda) > 1e-12) ++j;
    REQUIRE(j < r.factors.size());
    // The case's moment is pi EI / L per unit factor: lambda = M L / (pi EI) is the factor.
    REQUIRE(r.factors[j] * moment * len / (pi * ei) == Approx(lambda).epsilon(1e-9));
    const vec3 u = beam.displacement(r.states[j], tip);
    const vec3 want(beam_reference::number(ref[1][k]), beam_reference::number(ref[2][k]), 0);
    // Exact arc of radius EI / M: independent of the table's rounding.
    const double rho = len / (lambda * pi);
    const vec3 exact(rho * std::sin(len / rho) - len, rho * (1 - std::cos(len / rho)), 0);
    REQUIRE((want - exact).norm() < 1e-4);
    const double err_u = (u - exact).norm() / exact.norm();
    const double angle = beam.rotation_vectors(r.states[j]).back().z();  // unwrapped
    const double err_a = std::abs(angle - lambda * pi) / (lambda * pi);
    worst = std::max({worst, err_u, err_a});
    INFO("lambda " << lambda << ": tip u " << u.transpose() << " vs " << exact.transpose()
                   << ", tip rotation " << angle << " vs " << lambda * pi);
    REQUIRE(err_u < 1e-3);
    REQUIRE(err_a < 1e-3);
    REQUIRE(std::abs(u.z()) < 1e-9 * len);
    if (ref[3][k] != "inf") {  // the unscaled parameter 4 tan(phi/4): past 4 beyond a half turn
      const double wm_par = 4 * std::tan(angle / 4);
      REQUIRE(std::abs(wm_par - beam_reference::number(ref[3][k])) /
                  beam_reference::number(ref[3][k]) <
              1e-3);
    }
    // The stored parameters were rescaled past a half turn: never beyond the threshold.
    for (int i = 0; i < beam.node_count(); ++i)
      REQUIRE(beam.rotation_parameters(r.states[j], i).norm() <= 5.0 + 1e-12);
  }
  WARN("roll-up: largest relative error " << worst);
}

TEST_CASE("Static CSV: one row per node per load factor", "[beam]") {
  const auto c = io::read_beam_case(cases + "a_elastica.toml");
  const auto beam = io::make_beam(c);
  const auto r = io::run_beam_case(c, beam);
  const std::string path = "test_beam_static_cases_a.csv";
  io::write_beam_csv(c, beam, r, path);
  const auto t = io::read_csv(path);
  std::remove(path.c_str());
  REQUIRE(t.header == std::vector<std::string>{"load_factor", "node", "s", "x", "y", "z", "ux",
                                               "uy", "uz", "rx", "ry", "rz"});
  REQUIRE(t.rows.size() == c.load_factors.size() * beam.node_count());
  const std::size_t last = t.rows.size() - 1;  // the tip at the last factor
  REQUIRE(t.number(last, "load_factor") == 16);
  REQUIRE(t.number(last, "node") == beam.node_count() - 1);
  REQUIRE(t.number(last, "x") == Approx(1.0));
  REQUIRE(t.number(last, "uz") == Approx(beam.displacement(r.states.back(), 32).z()));
  REQUIRE(t.number(last, "ry") == Approx(beam.rotation_vectors(r.states.back()).back().y()));
}

TEST_CASE("F: hingeless blade, steady rotating state = static state under its centrifugal loads",
          "[beam]") {
  const auto c = io::read_beam_case(cases + "f_hingeless_blade.toml");
  const auto beam = io::make_beam(c);
  const auto r = io::run_beam_case(c, beam);
  const auto& rotating = r.states.back();
  // Independent route: no rotating frame; the inertial loads of steady rotation about omega,
  // computed here at each node from its lumped mass (half of each adjacent element: mass m L / 2,
  // section inertia turned with the element's axes and then with the node's rotation) and the
  // deformed line, applied as dead point loads: force -m w x (w x r), moment -w x (I w).
  // Fixed-point iteration on the deformed geometry.
  const vec3 w = c.params.omega;
  REQUIRE(w.norm() > 100);
  const double m = c.params.sections[0].mass(0, 0);
  const mat3 inertia = c.params.sections[0].mass.bottomRightCorner<3, 3>();
  const auto rest = beam.rest_state();
  std::vector<double> node_m(beam.node_count(), 0.0);
  std::vector<mat3> node_i(beam.node_count(), mat3::Zero());
  for (int e = 0; e < beam.element_count(); ++e) {
    const double h = beam.node_s(e + 1) - beam.node_s(e);
    const mat3 ax = beam.at(rest, 0.5 * (beam.node_s(e) + beam.node_s(e + 1))).axes;
    for (int i : {e, e + 1}) {
      node_m[i] += 0.5 * m * h;
      node_i[i] += 0.5 * h * ax * inertia * ax.transpose();
    }
  }
  hodges_beam_params p = c.params;
  p.omega = vec3::Zero();
  std::optional<hodges_beam> fixed;
  hodges_beam::state s;
  double change = 1;
  int iterations = 0;
  for (; iterations < 60 && change > 1e-13; ++iterations) {
    p.point_loads.clear();
    for (int i = 0; i < beam.node_count(); ++i) {
      vec3 r = beam.node_position(i);
      mat3 rot = mat3::Identity();
      if (fixed) {
        r += fixed->displacement(s, i);
        const double si = beam.node_s(i);
        rot = fixed->at(s, si).axes * beam.at(rest, si).axes.transpose();
      }
      const mat3 ia = rot * node_i[i] * rot.transpose();
      p.point_loads.push_back({i, -node_m[i] * w.cross(w.cross(r)), -w.cross(ia * w), false});
    }
    const auto prev = s;
    fixed.emplace(p);
    s = fixed->rest_state();
    auto ws = fixed->make_workspace();
    fixed->solve_static(s, ws, 1.0, c.newton);
    change = 0;
    if (prev.x.size() == s.x.size())
      for (int i = 0; i < fixed->node_count(); ++i)
        change =
            std::max(change, (fixed->displacement(s, i) - fixed->displacement(prev, i)).norm());
    else
      change = 1;
  }
  REQUIRE(change <= 1e-13);
  double du = 0, dc = 0, umax = 0;
  for (int i = 0; i < beam.node_count(); ++i) {
    du = std::max(du, (beam.displacement(rotating, i) - fixed->displacement(s, i)).norm());
    dc = std::max(
        dc, (beam.rotation_parameters(rotating, i) - fixed->rotation_parameters(s, i)).norm());
    umax = std::max(umax, beam.displacement(rotating, i).norm());
  }
  const vec6 rr = beam.root_reaction(rotating), rs = fixed->root_reaction(s);
  INFO("fixed point in " << iterations << " iterations; max |du| " << du << " of " << umax
                         << ", max |dc| " << dc);
  REQUIRE(umax > 0.02);  // the blade does deflect (flap about 25 mm at the tip)
  REQUIRE(du < 1e-9 * umax);
  REQUIRE(dc < 1e-9);
  REQUIRE((rr - rs).norm() < 1e-8 * rr.norm());
  // The centrifugal tension at the root is about m Omega^2 (R^2 - r0^2) / 2.
  const double r0 = c.params.origin.x(), tip = r0 + beam.length();
  REQUIRE(-rr.x() == Approx(0.5 * m * w.squaredNorm() * (tip * tip - r0 * r0)).epsilon(0.01));
}

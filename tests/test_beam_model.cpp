// Hodges beam model: the linear cantilever (Euler-Bernoulli, Timoshenko), bad-input errors.
#include <catch2/catch.hpp>

#include "azimuth/blade/hodges_beam/hodges_beam.hpp"

using namespace azimuth;
using namespace azimuth::blade;

namespace {

// A uniform straight cantilever along x with diagonal stiffness.
hodges_beam cantilever(int elements, double ea, double ga, double ei, double mass = 0,
                       std::vector<point_load> loads = {}) {
  hodges_beam_params p;
  beam_segment s;
  s.end = vec3(1, 0, 0);
  s.elements = elements;
  p.segments = {s};
  p.sections = {beam_section::diagonal(ea, ga, ga, 1.0, ei, ei, mass, vec3::Constant(1e-4))};
  p.point_loads = std::move(loads);
  return hodges_beam(p);
}

}  // namespace

TEST_CASE("Linear cantilever: Euler-Bernoulli and Timoshenko tip values", "[beam]") {
  // Small tip load P and tip moment M (lambda = 1e-6: geometric nonlinearity ~1e-12). The mixed
  // element is exact for the rotations and for shear; the tip deflection under a tip force
  // integrates the (quadratic) slope with the trapezoid rule: -h^2 P L / (12 EI) exactly.
  const double ei = 2.0, ga = 50.0, len = 1.0, pf = 1e-6 * ei, mo = 1e-6 * ei;
  for (int ne : {4, 8, 16}) {
    const double h = len / ne;
    for (bool shear : {false, true}) {
      const double g = shear ? ga : 1e12;
      const auto beam = cantilever(ne, 1e12, g, ei, 0, {{ne, vec3(0, 0, pf), vec3::Zero()}});
      auto s = beam.rest_state();
      auto ws = beam.make_workspace();
      beam.solve_static(s, ws, 1.0);
      const double w = beam.displacement(s, ne).z();
      const double rot = -beam.rotation_vectors(s).back().y();
      const double w_exact = pf * len * len * len / (3 * ei) + (shear ? pf * len / ga : 0.0);
      INFO(ne << " elements, shear " << shear << ": w " << w << " vs " << w_exact);
      REQUIRE(w == Approx(w_exact - h * h * pf * len / (12 * ei)).epsilon(1e-8));
      REQUIRE(std::abs(w - w_exact) / w_exact < 1.0 / (4.0 * ne * ne) + 1e-8);
      REQUIRE(rot == Approx(pf * len * len / (2 * ei)).epsilon(1e-8));
    }
    // Tip moment about -y (bends toward +z): deflection and rotation exact at any mesh.
    const auto beam = cantilever(ne, 1e12, 1e12, ei, 0, {{ne, vec3::Zero(), vec3(0, -mo, 0)}});
    auto s = beam.rest_state();
    auto ws = beam.make_workspace();
    beam.solve_static(s, ws, 1.0);
    REQUIRE(beam.displacement(s, ne).z() == Approx(mo * len * len / (2 * ei)).epsilon(1e-8));
    REQUIRE(-beam.rotation_vectors(s).back().y() == Approx(mo * len / ei).epsilon(1e-8));
  }
}

TEST_CASE("Bad beam input gives clear errors", "[beam]") {
  hodges_beam_params p;
  beam_segment s;
  s.end = vec3(1, 0, 0);
  s.elements = 4;
  p.segments = {s};
  p.sections = {beam_section::diagonal(1, 1, 1, 1, 1, 1, 0, vec3::Zero())};
  // Singular stiffness.
  REQUIRE_THROWS_AS(beam_section::diagonal(1, 1, 1, 0, 1, 1, 0, vec3::Zero()), parameter_error);
  mat6 k = mat6::Identity();
  k(3, 3) = 0;
  REQUIRE_THROWS_WITH(beam_section::from_stiffness(k, mat6::Zero()), Catch::Contains("singular"));
  // Zero-length segment.
  {
    auto q = p;
    q.segments.push_back(q.segments[0]);  // starts and ends at (1, 0, 0)
    REQUIRE_THROWS_WITH(hodges_beam(q),
                        Catch::Contains("segment[1].end") && Catch::Contains("zero length"));
  }
  // Under-constrained: free-free, and pinned-pinned (rotation about the axis free).
  for (auto root : {end_condition::free(), end_condition::pinned()}) {
    auto q = p;
    q.root = root;
    q.tip = end_condition::pinned();
    if (root.count() == 0) q.tip = end_condition::free();
    const hodges_beam beam(q);
    auto st = beam.rest_state();
    auto ws = beam.make_workspace();
    REQUIRE_THROWS_WITH(beam.solve_static(st, ws, 1.0), Catch::Contains("under-constrained"));
  }
  // Loads on nodes that do not exist; non-orthonormal condition axes.
  {
    auto q = p;
    q.point_loads.push_back({9, vec3(1, 0, 0), vec3::Zero()});
    REQUIRE_THROWS_WITH(hodges_beam(q), Catch::Contains("load[0].at"));
  }
  {
    auto q = p;
    q.root.rotation_axes(0, 1) = 0.5;
    REQUIRE_THROWS_AS(hodges_beam(q), parameter_error);
  }
  // Newton that cannot converge: the message names the load factor and what to try; the state
  // is left at the last converged factor (no NaN).
  {
    auto q = p;
    q.point_loads.push_back({4, vec3(0, 0, 50), vec3::Zero()});
    const hodges_beam beam(q);
    auto st = beam.rest_state();
    auto ws = beam.make_workspace();
    newton_settings ns;
    ns.max_iterations = 2;
    ns.max_bisections = 0;
    REQUIRE_THROWS_WITH(beam.solve_static(st, ws, 1.0, ns),
                        Catch::Contains("load factor 1") && Catch::Contains("Try"));
    REQUIRE(st.x.allFinite());
    REQUIRE(st.load_factor == 0);
  }
}

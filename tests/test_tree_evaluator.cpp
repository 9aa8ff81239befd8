// The evaluators as values: concept probes, automatic choice, the tree behind field_integrator and
// induced_velocity against the direct SIMD sum.
#include <catch2/catch.hpp>
#include <cmath>
#include <numbers>
#include <vector>

#include "azimuth/detail/config.hpp"
#include "azimuth/wake/vortex_particles/dynamics.hpp"
#include "azimuth/wake/vortex_particles/evaluators.hpp"
#include "azimuth/wake/vortex_particles/particle_field.hpp"

using azimuth::vec3;
using namespace azimuth::vpm;

namespace {

// the sanitizer build runs ~30x slower: a third of the particles
#if AZIMUTH_ASAN
constexpr int scale = 3;
#else
constexpr int scale = 1;
#endif

// probe types of the concept
struct no_output {
  template <class Kernel, class S>
  void induce(const source_view<S>&, const target_view<S>&, induced_view<S>,
              const induction_options&) {}
};
struct wrong_signature {
  template <class S>
  using output = S;
  template <class Kernel, class S>
  void induce(const source_view<S>&, induced_view<S>) {}
};
struct no_default {
  template <class S>
  using output = S;
  explicit no_default(int) {}
  template <class Kernel, class S>
  void induce(const source_view<S>&, const target_view<S>&, induced_view<S>,
              const induction_options&) {}
};
static_assert(!induction_evaluator<int>);
static_assert(!induction_evaluator<no_output>);
static_assert(!induction_evaluator<wrong_signature>);
static_assert(!induction_evaluator<no_default>);
static_assert(induction_evaluator<reference_evaluator>);
static_assert(induction_evaluator<simd_evaluator>);
static_assert(induction_evaluator<tree_evaluator>);

/// Three helical filaments of particles around the z axis (a rotor-wake-like field), n_per
/// particles per filament.
template <class S>
particle_field<S> helices(int n_per) {
  particle_field<S> f;
  const double pi = std::numbers::pi, turns = 3, pitch = 0.3;
  for (int b = 0; b < 3; ++b)
    for (int k = 0; k < n_per; ++k) {
      const double t = 2 * pi * turns * (k + 0.5) / n_per, psi = t + 2 * pi * b / 3;
      const vec3 x(std::cos(psi), std::sin(psi), -pitch * t / (2 * pi));
      const vec3 tan(-std::sin(psi), std::cos(psi), -pitch / (2 * pi));
      const double ds = 2 * pi * turns * tan.norm() / n_per;
      f.add(x, tan.normalized() * ds, 1.5 * ds);
    }
  return f;
}

template <class S>
double rel_rms(const std::vector<vec3>& a, const std::vector<vec3>& b) {
  double e = 0, r = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    e += (a[i] - b[i]).squaredNorm();
    r += b[i].squaredNorm();
  }
  return std::sqrt(e / r);
}

}  // namespace

TEST_CASE("tree_evaluator picks the tree above its crossover, overridable", "[tree][evaluator]") {
  tree_evaluator ev;
  CHECK(ev.uses_tree(ev.crossover, ev.crossover_targets));
  CHECK_FALSE(ev.uses_tree(ev.crossover - 1, 1u << 20));
  CHECK_FALSE(ev.uses_tree(1u << 20, ev.crossover_targets - 1));
  ev.crossover = 0;
  ev.crossover_targets = 0;
  CHECK(ev.uses_tree(10, 10));
  ev.crossover = tree_evaluator::never_tree;
  CHECK_FALSE(ev.uses_tree(std::size_t(1) << 40, std::size_t(1) << 40));
  tree_params bad;
  bad.theta = 2;
  CHECK_THROWS_AS(tree_evaluator(bad), azimuth::parameter_error);

  // the choice as seen by a field_integrator
  field_dynamics_params p;
  p.integrator = time_scheme::euler;
  field_integrator<winckelmans_leonard, float, tree_evaluator> small(p);
  auto f = helices<float>(100);
  small.step(f, 1e-3);
  CHECK_FALSE(small.evaluator().last_was_tree());  // 300 particles: direct
  tree_evaluator always;
  always.crossover = 0;
  always.crossover_targets = 0;
  field_integrator<winckelmans_leonard, float, tree_evaluator> forced(p, always);
  forced.step(f, 1e-3);
  CHECK(forced.evaluator().last_was_tree());
}

TEMPLATE_TEST_CASE("field_integrator with the tree follows the direct SIMD sum",
                   "[tree][evaluator]", float, double) {
  // 3 RK3 steps of a rotor-wake-like field of 3600 particles (1200 under the sanitizers) with
  // stretching and relaxation (velocity and gradient every stage), tree (forced) against the direct
  // SIMD kernel. The step keeps u dt / ds ~ 0.5 (with 0.01, ~2.8, the integration itself is
  // unstable and amplifies any difference, the tree's or round-off's, 15-fold per step).
  field_dynamics_params p;
  p.stretching = stretching_scheme::transposed;
  p.relaxation = 0.05;
  tree_evaluator tree;
  tree.crossover = 0;
  tree.crossover_targets = 0;
  field_integrator<winckelmans_leonard, TestType, tree_evaluator> it(p, tree);
  field_integrator<winckelmans_leonard, TestType, simd_evaluator> id(p);
  auto ft = helices<TestType>(1200 / scale), fd = ft;
  const double dt = 0.002;
  for (int k = 0; k < 3; ++k) {
    it.step(ft, dt);
    id.step(fd, dt);
  }
  CHECK(it.evaluator().last_was_tree());
  CHECK(it.evaluator().template stats<TestType>().m2l > 0);
  std::vector<vec3> ut, ud, at, ad, dxt, dxd;
  const auto f0 = helices<TestType>(1200 / scale);
  for (std::size_t i = 0; i < ft.size(); ++i) {
    ut.push_back(it.last_velocity(i));
    ud.push_back(id.last_velocity(i));
    dxt.push_back(ft.position(i) - f0.position(i));
    dxd.push_back(fd.position(i) - f0.position(i));
    at.push_back(ft.alpha(i));
    ad.push_back(fd.alpha(i));
  }
  INFO("velocity " << rel_rms<TestType>(ut, ud) << ", displacement " << rel_rms<TestType>(dxt, dxd)
                   << ", alpha " << rel_rms<TestType>(at, ad));
  CHECK(rel_rms<TestType>(ut, ud) < 1e-4);
  CHECK(rel_rms<TestType>(dxt, dxd) < 1e-4);
  CHECK(rel_rms<TestType>(at, ad) < 1e-5);  // alpha changes by stretching, a small fraction
}

TEST_CASE("induced_velocity with a tree evaluator at blade stations", "[tree][evaluator]") {
  const auto f = helices<float>(2000 / scale);
  // 600 stations on three "blades" in the rotor plane, and a few far points
  std::vector<vec3> pts;
  for (int b = 0; b < 3; ++b)
    for (int k = 0; k < 200; ++k) {
      const double r = 0.2 + 0.8 * (k + 0.5) / 200, psi = 0.3 + 2 * std::numbers::pi * b / 3;
      pts.emplace_back(r * std::cos(psi), r * std::sin(psi), 0.02);
    }
  pts.emplace_back(50, 0, 0);
  pts.emplace_back(0, 0, -40);
  std::vector<vec3> ut(pts.size()), ud(pts.size()), us(pts.size()), again(pts.size());
  tree_evaluator ev;
  ev.crossover = 0;
  ev.crossover_targets = 0;
  point_workspace<float, float> ws;
  induced_velocity<winckelmans_leonard>(f, pts, ut, ws, ev);
  CHECK(ev.last_was_tree());
  // the reference: the scalar double sum (the float direct sum has its own round-off, ~1e-5 of
  // the small velocity at the far points, where the filaments' contributions cancel)
  induced_velocity<winckelmans_leonard, reference_evaluator>(f, pts, ud);
  induced_velocity<winckelmans_leonard, simd_evaluator>(f, pts, us);
  CHECK(rel_rms<float>(ut, ud) < 1e-4);
  // the far points see the far field only
  for (std::size_t k = pts.size() - 2; k < pts.size(); ++k) {
    INFO("far point " << k << ": tree " << (ut[k] - ud[k]).norm() / ud[k].norm()
                      << ", float direct " << (us[k] - ud[k]).norm() / ud[k].norm());
    CHECK((ut[k] - ud[k]).norm() < 1e-4 * ud[k].norm());
  }
  // a second call reuses the buffers and gives the same result, bit for bit
  induced_velocity<winckelmans_leonard>(f, pts, again, ws, ev);
  for (std::size_t k = 0; k < pts.size(); ++k) CHECK(again[k] == ut[k]);
  // an rvalue evaluator, and a default-constructed one (6000 sources < crossover: direct)
  induced_velocity<winckelmans_leonard>(f, pts, again, tree_evaluator{});
  CHECK(rel_rms<float>(again, us) < 1e-7);  // the direct SIMD sum
  induced_velocity<winckelmans_leonard, tree_evaluator>(f, pts, again, ws);
  CHECK(rel_rms<float>(again, us) < 1e-7);
}

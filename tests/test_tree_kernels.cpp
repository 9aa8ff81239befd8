// Treecode against the direct sum for every kernel of the particle field, both core choices,
// self and external targets, velocity and velocity + gradient.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstddef>
#include <string>
#include <type_traits>
#include <vector>

#include "azimuth/detail/config.hpp"
#include "azimuth/wake/vortex_particles/induction_simd.hpp"
#include "azimuth/wake/vortex_particles/treecode.hpp"
#include "vpm_test_fields.hpp"

using namespace azimuth::vpm;
using namespace vpm_test;

// Every kernel in the Release build; under the sanitizers (where the memory accesses do not
// depend on the kernel's formula) the singular one and the library's default, which halves
// that build's compile time of this file.
#if AZIMUTH_ASAN
#define AZIMUTH_TREE_TEST_KERNELS singular, winckelmans_leonard
#else
#define AZIMUTH_TREE_TEST_KERNELS singular, rosenhead_moore, winckelmans_leonard, gaussian
#endif

TEMPLATE_TEST_CASE("tree matches the direct sum for every kernel, core choice and path", "[tree]",
                   AZIMUTH_TREE_TEST_KERNELS) {
  // cores of 0.4 h: with symmetric cores Winckelmans-Leonard's rho_c s is 8.1 sqrt(2) sigma, and
  // the far field must still have cells that far apart in a field of a few thousand particles
  const field f = random_field(sized(3000), 0.4, 8);
  // external targets (e.g. blade stations), not scaled down under the sanitizers: with a few
  // hundred targets the target cells are too large for any cell pair to pass the MAC
  const field ext = random_field(900, 0.4, 9);
  const buffers<float> bf(f.rounded<float>()), ef(ext.rounded<float>());
  const buffers<double> bd(f.rounded<float>()), ed(ext.rounded<float>());
  for (bool self : {true, false})
    for (bool sym : {false, true})
      for (bool grad : {true, false}) {
        const std::size_t m = self ? f.size() : ext.size();
        induction_options opt;
        opt.self = self;
        opt.symmetric_core = sym;
        opt.threads = 2;
        output<float> t(m, grad);
        output<double> d(m, grad);
        tree_workspace<float> ws;
        induce_tree<TestType, float, float>(bf.src(), self ? bf.tgt() : ef.tgt(), t.view(), opt,
                                            tree_params{}, ws);
        induce_simd<TestType, double, double>(bd.src(), self ? bd.tgt() : ed.tgt(), d.view(), opt);
        INFO(TestType::name << " self " << self << " sym " << sym << " grad " << grad);
        REQUIRE(all_finite(t));
        // the far field is in use, except for Rosenhead-Moore: its regularization matters out to
        // rho_c = 50 cores, beyond this field (the tree is then the direct sum)
        if (!std::is_same_v<TestType, rosenhead_moore>) CHECK(ws.stats.m2l > 0);
        CHECK(rel_rms(t, d, 0, 3) < 1e-4);
        if (grad) CHECK(rel_rms(t, d, 3, 12) < 3e-4);
      }
}

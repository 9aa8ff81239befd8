// The instruction set is part of the SIMD kernel's identity: a baseline translation unit and an
// AVX2 one, linked together, get distinct kernel symbols (not one symbol with two bodies) and
// both compute the same induction.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "azimuth/wake/vortex_particles/induction_reference.hpp"
#include "azimuth/wake/vortex_particles/induction_simd.hpp"
#include "azimuth/wake/vortex_particles/treecode.hpp"
#include "test_vpm_isa_probe.hpp"

namespace isa_probe {

probe baseline_probe() {
  using namespace azimuth::vpm;
  return {simd_arch::name(), &induce_simd<winckelmans_leonard, float, float>, &run<false>,
          &run<true>};
}

}  // namespace isa_probe

namespace {

/// Velocity of small_field(n) by the scalar double reference.
std::vector<double> reference(std::size_t n) {
  using namespace azimuth::vpm;
  const isa_probe::small_field f(n);
  std::vector<double> u(3 * n);
  induction_options opt;
  opt.self = true;
  induce_reference<winckelmans_leonard>(
      f.src(), f.tgt(), induced_view<double>{u.data(), u.data() + n, u.data() + 2 * n, {}}, opt);
  return u;
}

double rel_rms(const std::vector<float>& a, const std::vector<double>& b) {
  double e = 0, r = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    e += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
    r += b[i] * b[i];
  }
  return std::sqrt(e / r);
}

}  // namespace

TEST_CASE("each instruction set has its own kernel symbols", "[vpm][isa]") {
  const isa_probe::probe base = isa_probe::baseline_probe();
  const std::size_t n = 1500;
  const auto ref = reference(n);
  CHECK(rel_rms(base.direct(n), ref) < 1e-5);
  CHECK(rel_rms(base.tree(n), ref) < 1e-4);
#if defined(AZIMUTH_TEST_HAS_AVX2_TU)
  const isa_probe::probe avx2 = isa_probe::avx2_probe();
  INFO("baseline unit: " << base.arch << ", AVX2 unit: " << avx2.arch);
  CHECK(std::string(base.arch) != std::string(avx2.arch));
  // one instantiation per instruction set: without the inline namespace of detail/simd_isa.hpp
  // both units would name the same symbol and the linker would keep one body for both
  CHECK(base.kernel != avx2.kernel);
  CHECK(base.direct != avx2.direct);
#else
  WARN("the compiler lacks -mavx2 -mfma: single translation unit (" << base.arch << ")");
#endif
}

#if defined(AZIMUTH_TEST_HAS_AVX2_TU)
// Runs AVX2 code: ctest runs this case through tests/isa_gate.cpp (a skip without AVX2 + FMA).
TEST_CASE("the AVX2 unit's kernels compute the induction", "[vpm][isa][avx2]") {
  const isa_probe::probe avx2 = isa_probe::avx2_probe();
  const std::size_t n = 1500;
  const auto ref = reference(n);
  CHECK(rel_rms(avx2.direct(n), ref) < 1e-5);
  CHECK(rel_rms(avx2.tree(n), ref) < 1e-4);
}
#endif

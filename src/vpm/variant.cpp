// A precompiled variant's table of kernels and its entry, azimuth_vpm_variant_<isa>, the one
// symbol the variant's object exports (CMakeLists.txt).
#include <type_traits>

#include "variant.hpp"

#define AZIMUTH_VPM_JOIN2(a, b) a##b
#define AZIMUTH_VPM_JOIN(a, b) AZIMUTH_VPM_JOIN2(a, b)
#define AZIMUTH_VPM_VARIANT_ENTRY AZIMUTH_VPM_JOIN(azimuth_vpm_variant_, AZIMUTH_VPM_VARIANT)

namespace {

namespace vd = azimuth::detail::vpm_dispatch;
using azimuth::vpm::instruction_set;
using azimuth::vpm::simd_arch;

constexpr instruction_set variant_isa = instruction_set::AZIMUTH_VPM_VARIANT;

// The -m flags of CMakeLists.txt must give the architecture the dispatcher checks the CPU for.
static_assert(variant_isa != instruction_set::avx2 ||
                  std::is_same_v<simd_arch, xsimd::fma3<xsimd::avx2>>,
              "the avx2 variant must be compiled for xsimd::fma3<avx2> (-mavx2 -mfma)");
static_assert(variant_isa != instruction_set::avx512 || std::is_same_v<simd_arch, xsimd::avx512bw>,
              "the avx512 variant must be compiled for xsimd::avx512bw (-mavx512f -mavx512cd "
              "-mavx512dq -mavx512bw -mavx512vl)");

vd::kernel_variant make_variant() {
  namespace d = azimuth::vpm::detail;
  vd::kernel_variant v;
  v.isa = variant_isa;
  v.architecture = simd_arch::name();
  d::fill_simd_float(v);
  d::fill_simd_double(v);
  d::fill_tree_float(v);
  d::fill_tree_double(v);
  return v;
}

}  // namespace

/// The kernels of this variant (src/vpm/dispatch.cpp calls it once the CPU is known to run them).
extern "C" const vd::kernel_variant* AZIMUTH_VPM_VARIANT_ENTRY() {
  static const vd::kernel_variant v = make_variant();
  return &v;
}

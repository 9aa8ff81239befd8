// A precompiled variant's direct sums (induce_simd) in double, for every shipped kernel.
#include "variant.hpp"

namespace azimuth::vpm {
inline namespace AZIMUTH_VPM_ISA {
namespace detail {

void fill_simd_double(vd::kernel_variant& v) {
  fill_simd<double, AZIMUTH_VPM_SHIPPED_KERNELS>(v);
}

}  // namespace detail
}  // namespace AZIMUTH_VPM_ISA
}  // namespace azimuth::vpm

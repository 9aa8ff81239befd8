// A precompiled variant's treecodes (induce_tree) in float, for every shipped kernel.
#include "variant.hpp"

namespace azimuth::vpm {
inline namespace AZIMUTH_VPM_ISA {
namespace detail {

void fill_tree_float(vd::kernel_variant& v) {
  fill_tree<float, AZIMUTH_VPM_SHIPPED_KERNELS>(v);
}

}  // namespace detail
}  // namespace AZIMUTH_VPM_ISA
}  // namespace azimuth::vpm

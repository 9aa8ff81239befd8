// A precompiled variant's treecodes (induce_tree) in double, for every shipped kernel.
#include "variant.hpp"

namespace azimuth::vpm {
inline namespace AZIMUTH_VPM_ISA {
namespace detail {

void fill_tree_double(vd::kernel_variant& v) {
  fill_tree<double, AZIMUTH_VPM_SHIPPED_KERNELS>(v);
}

}  // namespace detail
}  // namespace AZIMUTH_VPM_ISA
}  // namespace azimuth::vpm

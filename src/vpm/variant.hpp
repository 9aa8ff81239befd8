// One instruction set's precompiled particle kernels (a variant of azimuth::compiled): what its
// translation units share.
#pragma once

#include "azimuth/wake/vortex_particles/detail/dispatch_table.hpp"
#include "azimuth/wake/vortex_particles/induction_simd.hpp"
#include "azimuth/wake/vortex_particles/kernels.hpp"
#include "azimuth/wake/vortex_particles/treecode.hpp"

// CMake compiles these units once per instruction set, with its -m flags and
// AZIMUTH_VPM_VARIANT=baseline|avx2|avx512 (CMakeLists.txt: azimuth_vpm_<isa>), then links each
// set's objects into one relocatable object and makes every symbol local except its entry,
// azimuth_vpm_variant_<isa> (variant.cpp): inline functions that are not in the instruction set's
// namespace (the standard library, the octree, the Morton order) are then not shared between the
// variants, so the linker cannot give a baseline caller an AVX-512 copy of them.
#if !defined(AZIMUTH_VPM_VARIANT)
#error "src/vpm is compiled by CMake with AZIMUTH_VPM_VARIANT=baseline|avx2|avx512"
#endif
#if defined(AZIMUTH_VPM_DISPATCH)
#error "a precompiled variant instantiates the kernels: compile it without AZIMUTH_VPM_DISPATCH"
#endif

/// The kernels every variant holds (detail/dispatch_table.hpp: shipped_kernel_index).
#define AZIMUTH_VPM_SHIPPED_KERNELS singular, rosenhead_moore, winckelmans_leonard, gaussian

namespace azimuth::vpm {
inline namespace AZIMUTH_VPM_ISA {
namespace detail {

namespace vd = azimuth::detail::vpm_dispatch;

/// Tag of this variant's tree buffers in a caller's variant_cache (its address is the identity).
inline constexpr char variant_tag = 0;

/// The direct sum of the header (induce_simd_local), output in the field's scalar.
template <class Kernel, class S>
void simd_entry(const source_view<S>& src, const target_view<S>& tgt, induced_view<S> out,
                const induction_options& opt) {
  induce_simd_local<Kernel, S, S, default_simd_tuning>(src, tgt, out, opt);
}

/// The treecode of the header (induce_tree_local) on this variant's buffers, kept in the caller's
/// cache; the statistics of the evaluation are copied to the caller's workspace.
template <class Kernel, class S>
void tree_entry(const source_view<S>& src, const target_view<S>& tgt, induced_view<S> out,
                const induction_options& opt, const tree_params& p, vd::variant_cache& cache,
                tree_stats& stats) {
  tree_buffers<S>& buf = cache.get<tree_buffers<S>>(&variant_tag);
  induce_tree_local<Kernel, S, S, default_simd_tuning>(src, tgt, out, opt, p, buf);
  stats = buf.stats;
}

template <class S>
vd::variant_entries<S>* entries_of(vd::kernel_variant& v) noexcept {
  if constexpr (std::is_same_v<S, float>)
    return v.f;
  else
    return v.d;
}

/// Sets the direct-sum entries of scalar S for the kernels K...
template <class S, class... K>
void fill_simd(vd::kernel_variant& v) {
  ((entries_of<S>(v)[vd::shipped_kernel_index<K>].simd = &simd_entry<K, S>), ...);
}

/// Sets the treecode entries of scalar S for the kernels K...
template <class S, class... K>
void fill_tree(vd::kernel_variant& v) {
  ((entries_of<S>(v)[vd::shipped_kernel_index<K>].tree = &tree_entry<K, S>), ...);
}

// One translation unit each (compiled side by side): simd_float.cpp, simd_double.cpp,
// tree_float.cpp, tree_double.cpp.
void fill_simd_float(vd::kernel_variant& v);
void fill_simd_double(vd::kernel_variant& v);
void fill_tree_float(vd::kernel_variant& v);
void fill_tree_double(vd::kernel_variant& v);

}  // namespace detail
}  // namespace AZIMUTH_VPM_ISA
}  // namespace azimuth::vpm

// The table of precompiled kernels of one instruction set (azimuth::compiled) and the opaque cache
// of its tree buffers.
#pragma once

#include <memory>
#include <type_traits>

#include "azimuth/wake/vortex_particles/dispatch.hpp"
#include "azimuth/wake/vortex_particles/kernels.hpp"
#include "azimuth/wake/vortex_particles/tree_params.hpp"
#include "azimuth/wake/vortex_particles/views.hpp"

// Outside the instruction set's inline namespace: the callers (any instruction set) and the
// precompiled variants (each its own, src/vpm/) share these types. Not in azimuth::vpm::detail,
// which would make `detail` ambiguous inside azimuth::vpm beside the inline namespace's own.
namespace azimuth::detail::vpm_dispatch {

using vpm::induced_view;
using vpm::induction_options;
using vpm::instruction_set;
using vpm::source_view;
using vpm::target_view;
using vpm::tree_params;
using vpm::tree_stats;

/// Index of a kernel in the precompiled tables (the kernels of kernels.hpp), -1 for any other.
template <class Kernel>
inline constexpr int shipped_kernel_index = -1;
template <>
inline constexpr int shipped_kernel_index<vpm::singular> = 0;
template <>
inline constexpr int shipped_kernel_index<vpm::rosenhead_moore> = 1;
template <>
inline constexpr int shipped_kernel_index<vpm::winckelmans_leonard> = 2;
template <>
inline constexpr int shipped_kernel_index<vpm::gaussian> = 3;
inline constexpr int shipped_kernel_count = 4;

/// A cache owned by the caller's tree workspace, holding the tree buffers of the variant that
/// last used it (their type is the variant's own, unknown to the caller). A variant whose tag
/// differs from the owner's replaces the buffers. Copying gives an empty cache, like the
/// workspace it belongs to.
class variant_cache {
 public:
  variant_cache() = default;
  variant_cache(const variant_cache&) noexcept {}
  variant_cache& operator=(const variant_cache&) noexcept { return *this; }
  variant_cache(variant_cache&&) noexcept = default;
  variant_cache& operator=(variant_cache&&) noexcept = default;

  /// The buffers of type T of the variant tagged `owner`, created on first use.
  template <class T>
  T& get(const void* owner) {
    if (owner_ != owner || !p_) {
      p_.reset();
      p_ = holder(new T, [](void* q) noexcept { delete static_cast<T*>(q); });
      owner_ = owner;
    }
    return *static_cast<T*>(p_.get());
  }

 private:
  using holder = std::unique_ptr<void, void (*)(void*)>;
  holder p_{nullptr, nullptr};
  const void* owner_ = nullptr;
};

/// The precompiled direct sum (induce_simd<K, S, S>) and treecode (induce_tree<K, S, S>) of one
/// kernel and scalar. The tree entry keeps its buffers in `cache` and copies their statistics
/// of the evaluation into `stats`.
template <class S>
struct variant_entries {
  void (*simd)(const source_view<S>&, const target_view<S>&, induced_view<S>,
               const induction_options&) = nullptr;
  void (*tree)(const source_view<S>&, const target_view<S>&, induced_view<S>,
               const induction_options&, const tree_params&, variant_cache& cache,
               tree_stats& stats) = nullptr;
};

/// The kernels of one instruction set, indexed by shipped_kernel_index.
struct kernel_variant {
  instruction_set isa = instruction_set::baseline;
  const char* architecture = "";  ///< xsimd's name of the variant's architecture
  variant_entries<float> f[shipped_kernel_count];
  variant_entries<double> d[shipped_kernel_count];

  template <class S>
  const variant_entries<S>& entries(int kernel) const noexcept {
    if constexpr (std::is_same_v<S, float>)
      return f[kernel];
    else
      return d[kernel];
  }
};

/// The variant of the active instruction set (src/vpm/dispatch.cpp; see active_instruction_set).
const kernel_variant& active_variant();

}  // namespace azimuth::detail::vpm_dispatch

// Treecode (fast multipole) vortex particle induction: O(N) far field, SIMD direct near field.
#pragma once

#include <cstddef>
#include <string>
#include <type_traits>

#include "azimuth/core/error.hpp"
#include "azimuth/wake/vortex_particles/detail/dispatch_table.hpp"
#include "azimuth/wake/vortex_particles/detail/tree_eval.hpp"
#include "azimuth/wake/vortex_particles/induction_simd.hpp"
#include "azimuth/wake/vortex_particles/kernels.hpp"
#include "azimuth/wake/vortex_particles/simd_tuning.hpp"
#include "azimuth/wake/vortex_particles/tree_params.hpp"
#include "azimuth/wake/vortex_particles/views.hpp"

namespace azimuth::vpm {
inline namespace AZIMUTH_VPM_ISA {

/// Reusable buffers of induce_tree for scalar S (trees, packed sources, moments). Copying one
/// gives an empty workspace (it is a cache, not state).
template <class S>
using tree_workspace = detail::tree_buffers<S>;

namespace detail {

/// The treecode compiled in this translation unit, for its instruction set (induce_tree, which
/// calls it unless the call is dispatched to azimuth::compiled).
template <class Kernel, class S, class A, simd_tuning Tuning>
void induce_tree_local(const source_view<S>& src, const target_view<S>& tgt, induced_view<A> out,
                       const induction_options& opt, const tree_params& p, tree_buffers<S>& ws) {
  p.validate();
  require(!opt.self || src.n == tgt.n, "induce_tree.opt.self", "targets must be the sources");
  require(!opt.symmetric_core || tgt.sigma != nullptr, "induce_tree.opt.symmetric_core",
          "the targets need core sizes");
  if (tgt.n == 0) return;
  const bool grad = out.has_gradient();
  if (src.n == 0) {
    for (std::size_t i = 0; i < tgt.n; ++i) {
      out.u[i] = out.v[i] = out.w[i] = A(0);
      if (grad)
        for (auto* g : out.grad) g[i] = A(0);
    }
    return;
  }
  int threads = opt.threads;
#if defined(_OPENMP)
  if (threads <= 0) threads = omp_get_max_threads();
#endif
  if (threads <= 0) threads = 1;
  tree_settings set;
  set.theta = p.theta;
  set.order = p.order;
  set.leaf_size = p.leaf_size;
  set.regularization_tolerance = p.regularization_tolerance;
  if (grad && opt.symmetric_core)
    induce_tree_impl<Kernel, true, true, Tuning>(src, tgt, out, opt.self, threads, set, ws);
  else if (grad)
    induce_tree_impl<Kernel, true, false, Tuning>(src, tgt, out, opt.self, threads, set, ws);
  else if (opt.symmetric_core)
    induce_tree_impl<Kernel, false, true, Tuning>(src, tgt, out, opt.self, threads, set, ws);
  else
    induce_tree_impl<Kernel, false, false, Tuning>(src, tgt, out, opt.self, threads, set, ws);
}

}  // namespace detail

/// Velocity (and, if out.has_gradient(), velocity gradient grad[3a + b] = du_a/dx_b) induced at
/// every target by all sources, by the treecode: same definitions, units, frames, options and
/// output layout as induce_simd / induce_reference (opt.self: targets are the sources, pair
/// (i, i) skipped; opt.symmetric_core: s^2 = sigma_i^2 + sigma_j^2; opt.threads: OpenMP threads,
/// 0 = all). Near pairs use Kernel through the SIMD register blocks; far cells act through
/// Cartesian expansions of the singular kernel of order p.order (docs/treecode.md). Results do
/// not depend on the thread count. Throws parameter_error for invalid parameters. With
/// AZIMUTH_VPM_DISPATCH (linking azimuth::compiled) the shipped kernels (float, double; A = S;
/// default Tuning) run precompiled for the instruction set chosen at run time (dispatch.hpp).
template <class Kernel, class S, class A = S, simd_tuning Tuning = default_simd_tuning>
requires regularization<Kernel>
void induce_tree(const source_view<S>& src, const target_view<S>& tgt, induced_view<A> out,
                 const induction_options& opt, const tree_params& p, tree_workspace<S>& ws) {
  static_assert(std::is_same_v<S, float> || std::is_same_v<S, double>);
  static_assert(std::is_same_v<A, S> || (std::is_same_v<S, float> && std::is_same_v<A, double>),
                "output type must be S, or double for float storage");
  if constexpr (detail::dispatched<Kernel, S, A, Tuning>) {
    p.validate();
    require(!opt.self || src.n == tgt.n, "induce_tree.opt.self", "targets must be the sources");
    require(!opt.symmetric_core || tgt.sigma != nullptr, "induce_tree.opt.symmetric_core",
            "the targets need core sizes");
    azimuth::detail::vpm_dispatch::active_variant()
        .entries<S>(azimuth::detail::vpm_dispatch::shipped_kernel_index<Kernel>)
        .tree(src, tgt, out, detail::caller_options(opt), p, ws.dispatched, ws.stats);
  } else {
    detail::induce_tree_local<Kernel, S, A, Tuning>(src, tgt, out, opt, p, ws);
  }
}

/// As above with a workspace for this call only.
template <class Kernel, class S, class A = S, simd_tuning Tuning = default_simd_tuning>
requires regularization<Kernel>
void induce_tree(const source_view<S>& src, const target_view<S>& tgt, induced_view<A> out,
                 const induction_options& opt = {}, const tree_params& p = {}) {
  tree_workspace<S> ws;
  induce_tree<Kernel, S, A, Tuning>(src, tgt, out, opt, p, ws);
}

}  // namespace AZIMUTH_VPM_ISA
}  // namespace azimuth::vpm

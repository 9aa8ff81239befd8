// SIMD (xsimd) + OpenMP direct-summation vortex particle induction: velocity and its gradient.
#pragma once

#include <cstddef>
#include <type_traits>

#include "azimuth/wake/vortex_particles/detail/dispatch_table.hpp"
#include "azimuth/wake/vortex_particles/detail/simd_drivers.hpp"
#include "azimuth/wake/vortex_particles/dispatch.hpp"
#include "azimuth/wake/vortex_particles/kernels.hpp"
#include "azimuth/wake/vortex_particles/simd_tuning.hpp"
#include "azimuth/wake/vortex_particles/views.hpp"

namespace azimuth::vpm {
inline namespace AZIMUTH_VPM_ISA {

namespace detail {

/// Whether a call of induce_simd / induce_tree with these arguments runs the kernels precompiled
/// in azimuth::compiled (dispatch.hpp): this unit is compiled with AZIMUTH_VPM_DISPATCH, the
/// kernel is one of kernels.hpp, the output is in the field's scalar and the tuning is the default.
template <class Kernel, class S, class A, simd_tuning Tuning>
inline constexpr bool dispatched =
    kernels_dispatched&& azimuth::detail::vpm_dispatch::shipped_kernel_index<Kernel> >= 0 &&
    std::is_same_v<A, S>&& Tuning == default_simd_tuning;

/// The options a dispatched call passes on: a unit compiled without OpenMP runs its kernels
/// serially (as the header code does there), whatever opt.threads says.
inline induction_options caller_options(const induction_options& opt) noexcept {
  induction_options o = opt;
#if !defined(_OPENMP)
  o.threads = 1;
#endif
  return o;
}

/// The direct sum compiled in this translation unit, for its instruction set (induce_simd, which
/// calls it unless the call is dispatched to azimuth::compiled).
template <class Kernel, class S, class A, simd_tuning Tuning>
void induce_simd_local(const source_view<S>& src, const target_view<S>& tgt, induced_view<A> out,
                       const induction_options& opt) {
  if (tgt.n == 0) return;
  int threads = opt.threads;
#if defined(_OPENMP)
  if (threads <= 0) threads = omp_get_max_threads();
#endif
  if (threads <= 0) threads = 1;
  const bool grad = out.has_gradient();
  // velocity: Morton-ordered compact blocks (centred formulation) unless there are too few
  // sources for the sort and the per-block precomputation to pay
  constexpr bool can_sort = has_q_form<Kernel, xsimd::batch<S>> && Tuning.centred;
  if constexpr (can_sort) {
    if (!grad && src.n >= 64 && tgt.n >= 2 * xsimd::batch<S>::size &&
        tgt.n < (std::size_t(1) << 32) && (!opt.self || src.n == tgt.n)) {
      if (opt.symmetric_core)
        induce_velocity_sorted<Kernel, true, Tuning>(src, tgt, out, opt.self, threads);
      else
        induce_velocity_sorted<Kernel, false, Tuning>(src, tgt, out, opt.self, threads);
      return;
    }
  }
  source_pack<S> pack(src, nullptr);
  pack.template precompute<Kernel>();
  if (grad && opt.symmetric_core)
    induce_simd_impl<Kernel, true, true, Tuning>(pack, tgt, out, opt.self, threads);
  else if (grad)
    induce_simd_impl<Kernel, true, false, Tuning>(pack, tgt, out, opt.self, threads);
  else if (opt.symmetric_core)
    induce_simd_impl<Kernel, false, true, Tuning>(pack, tgt, out, opt.self, threads);
  else
    induce_simd_impl<Kernel, false, false, Tuning>(pack, tgt, out, opt.self, threads);
}

}  // namespace detail

/// Velocity (and, if out.has_gradient(), velocity gradient grad[3a + b] = du_a/dx_b) induced at
/// every target by all sources; same definitions, units and frames as induce_reference.
/// SIMD over targets (xsimd::batch<S> of the compile target: SSE2, AVX2, AVX-512), each source
/// broadcast once per block of target batches (sorted velocity: 2 batches, unsorted velocity: 4,
/// gradient: 1; Tuning). Velocity with >= 64 sources (kernels with the q form) runs on
/// Morton-ordered targets in the centred formulation where blocks are compact
/// (docs/vortex_kernels.md). Remainder targets are padded in a local buffer (nothing is read past
/// the arrays); OpenMP over target blocks with opt.threads threads (0 = all). Each target's sum
/// runs in a fixed source order, so results do not depend on the thread count. S = float or
/// double (pair arithmetic in S); A = S, or A = double with S = float: float partial sums over
/// chunks of sources (Tuning.chunk_direct, Tuning.chunk_float on the sorted velocity path),
/// accumulated in double. Declared in the inline namespace of the instruction set
/// (detail/simd_isa.hpp). With AZIMUTH_VPM_DISPATCH (linking azimuth::compiled) the shipped kernels
/// (float, double; A = S; default Tuning) run precompiled for the instruction set chosen at run
/// time (dispatch.hpp).
template <class Kernel, class S, class A = S, simd_tuning Tuning = default_simd_tuning>
requires regularization<Kernel>
void induce_simd(const source_view<S>& src, const target_view<S>& tgt, induced_view<A> out,
                 const induction_options& opt = {}) {
  static_assert(std::is_same_v<S, float> || std::is_same_v<S, double>);
  static_assert(std::is_same_v<A, S> || (std::is_same_v<S, float> && std::is_same_v<A, double>),
                "accumulation type must be S, or double for float storage");
  if constexpr (detail::dispatched<Kernel, S, A, Tuning>)
    azimuth::detail::vpm_dispatch::active_variant()
        .entries<S>(azimuth::detail::vpm_dispatch::shipped_kernel_index<Kernel>)
        .simd(src, tgt, out, detail::caller_options(opt));
  else
    detail::induce_simd_local<Kernel, S, A, Tuning>(src, tgt, out, opt);
}

}  // namespace AZIMUTH_VPM_ISA
}  // namespace azimuth::vpm

// SIMD (xsimd) + OpenMP direct-summation vortex particle induction: velocity and its gradient.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <type_traits>
#include <vector>

#include "azimuth/detail/simd.hpp"
#include "azimuth/wake/vortex_particles/kernels.hpp"
#include "azimuth/wake/vortex_particles/views.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace azimuth::vpm {

namespace detail {

/// K arrays of n_pad values in one 4096-byte aligned buffer, array k starting 5 k cache lines
/// past a page boundary: the pair loops stream up to 15 arrays at once, and arrays that share
/// their offset modulo 4096 would share an L1 set (12 ways), evicting each other's lines.
template <class S>
struct staggered_arrays {
  std::vector<S, xsimd::aligned_allocator<S, 4096>> buf;
  std::size_t stride = 0;
  void init(std::size_t k, std::size_t n_pad, std::size_t first) {
    const std::size_t page = 4096 / sizeof(S), line = 64 / sizeof(S);
    stride = (n_pad + page - 1) / page * page + 5 * line;
    buf.assign(k * stride + 5 * line * first, S(0));
    offset0 = 5 * line * first;
  }
  S* operator[](std::size_t k) noexcept { return buf.data() + offset0 + k * stride; }
  std::size_t offset0 = 0;
};

/// Sources repacked once per call: contiguous, aligned, in the compute type S, with s^2 and the
/// kernel's per-source constant (has_q_pre_form), optionally permuted (perm[k] = caller's index
/// of packed source k). Padded with inert sources (alpha = 0, s^2 = 1) to a multiple of the batch
/// width, so per-source precomputations run on whole batches; the pair loops stop at n.
template <class S>
struct source_pack {
  staggered_arrays<S> mem;
  S *x, *y, *z, *ax, *ay, *az, *s2, *pre;
  std::size_t n = 0, n_pad = 0;

  source_pack(const source_view<S>& s, const std::uint32_t* perm)
      : n(s.n),
        n_pad((s.n + xsimd::batch<S>::size - 1) / xsimd::batch<S>::size * xsimd::batch<S>::size) {
    mem.init(8, n_pad, 0);
    S** p[8] = {&x, &y, &z, &ax, &ay, &az, &s2, &pre};
    for (std::size_t k = 0; k < 8; ++k) *p[k] = mem[k];
    std::fill(s2, s2 + n_pad, S(1));
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t j = perm ? perm[k] : k;
      x[k] = s.x[j];
      y[k] = s.y[j];
      z[k] = s.z[j];
      ax[k] = s.ax[j];
      ay[k] = s.ay[j];
      az[k] = s.az[j];
      s2[k] = s.sigma[j] * s.sigma[j];
    }
  }
  template <class Kernel>
  void precompute() {
    using batch = xsimd::batch<S>;
    if constexpr (has_q_pre_form<Kernel, batch>)
      for (std::size_t k = 0; k < n_pad; k += batch::size)
        Kernel::velocity_pre(batch::load_aligned(s2 + k)).store_aligned(pre + k);
  }
};

/// Per-block source data of the centred velocity formulation, relative to the block centre c:
/// beta_j = (x_j - c) x alpha_j and, for the expanded distance, p_j = x_j - c and
/// k_j = |p_j|^2 + s_j^2 (staggered after the 8 arrays of source_pack). Holds one tile of
/// sources, [base, base + capacity): entry j - base is source j. Reused at the same addresses
/// for every tile, the arrays stay in L1/L2 instead of streaming fresh lines (write-allocate)
/// for each tile.
template <class S>
struct centred_sources {
  staggered_arrays<S> mem;
  S *bx = nullptr, *by = nullptr, *bz = nullptr, *px = nullptr, *py = nullptr, *pz = nullptr,
    *k = nullptr;
  std::size_t base = 0;  ///< index of the first source held
  void init(std::size_t capacity, bool expanded) {
    mem.init(expanded ? 7 : 3, capacity, 8);
    S** p[7] = {&bx, &by, &bz, &px, &py, &pz, &k};
    for (std::size_t i = 0; i < (expanded ? 7u : 3u); ++i) *p[i] = mem[i];
  }
};

/// Forces inlining of the pair loops (GCC gives up on them inside the large driver functions,
/// and a call boundary sends the accumulators through memory). Not under AddressSanitizer: the
/// instrumented, force-inlined copies take minutes to compile and the checks do not need them.
#if defined(__GNUC__) && !defined(__SANITIZE_ADDRESS__)
#define AZIMUTH_VPM_INLINE [[gnu::always_inline]] inline
#define AZIMUTH_VPM_LAMBDA_INLINE __attribute__((always_inline))
#else
#define AZIMUTH_VPM_INLINE inline
#define AZIMUTH_VPM_LAMBDA_INLINE
#endif

// Tuning knobs (compile-time).
// AZIMUTH_VPM_CENTRED: centred velocity formulation on spatially compact target blocks (1,
// default) or never (0). AZIMUTH_VPM_EXPANDED (double) and AZIMUTH_VPM_EXPANDED_FLOAT (float):
// the centred blocks also expand |x_i - x_j|^2 = |p_i|^2 + |p_j|^2 - 2 p_i.p_j (1, default; 0:
// never; round-off eps (R / s)^2, bounded through AZIMUTH_VPM_KAPPA_*).
#ifndef AZIMUTH_VPM_CENTRED
#define AZIMUTH_VPM_CENTRED 1
#endif
#ifndef AZIMUTH_VPM_EXPANDED
#define AZIMUTH_VPM_EXPANDED 1
#endif
#ifndef AZIMUTH_VPM_EXPANDED_FLOAT
#define AZIMUTH_VPM_EXPANDED_FLOAT 1
#endif
#ifndef AZIMUTH_VPM_BLOCK_VELOCITY
#define AZIMUTH_VPM_BLOCK_VELOCITY 4
#endif
#ifndef AZIMUTH_VPM_BLOCK_CENTRED
#define AZIMUTH_VPM_BLOCK_CENTRED 2
#endif
#ifndef AZIMUTH_VPM_BLOCK_GRADIENT
#define AZIMUTH_VPM_BLOCK_GRADIENT 1
#endif
/// Float velocity: sources per float partial sum of a target (then added in double).
#ifndef AZIMUTH_VPM_CHUNK_FLOAT
#define AZIMUTH_VPM_CHUNK_FLOAT 128
#endif
/// Double: sources per tile of the centred blocks (the tile's 11 arrays of per-source data,
/// 44 KB at 512, are swept by every register block of a superblock).
#ifndef AZIMUTH_VPM_TILE_DOUBLE
#define AZIMUTH_VPM_TILE_DOUBLE 512
#endif
/// Register blocks sharing one centre (and one per-block source precomputation).
#ifndef AZIMUTH_VPM_SUPERBLOCK_FLOAT
#define AZIMUTH_VPM_SUPERBLOCK_FLOAT 2
#endif
#ifndef AZIMUTH_VPM_SUPERBLOCK_DOUBLE
#define AZIMUTH_VPM_SUPERBLOCK_DOUBLE 16
#endif
/// Compactness bound of the centred blocks: used where the block's half-diagonal R satisfies
/// R <= kappa s_min (s_min: smallest source core), else the direct formulation.
#ifndef AZIMUTH_VPM_KAPPA_FLOAT
#define AZIMUTH_VPM_KAPPA_FLOAT 6.0
#endif
#ifndef AZIMUTH_VPM_KAPPA_DOUBLE
#define AZIMUTH_VPM_KAPPA_DOUBLE 16.0
#endif
/// Below this many pair interactions (or fewer than two blocks per thread) the call runs serially:
/// the OpenMP fork/join and spin-waits cost more than they save.
#ifndef AZIMUTH_VPM_SERIAL_PAIRS
#define AZIMUTH_VPM_SERIAL_PAIRS (1 << 20)
#endif

/// Hides a value's origin from the optimizer (no instruction): stops GCC from turning a
/// per-source broadcast times a constant into a scalar multiply plus a port-5 broadcast.
template <class B>
inline void opaque(B& x) noexcept {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  auto r = typename B::register_type(x);
  __asm__("" : "+x"(r));
  x = B(r);
#else
  (void)x;
#endif
}

/// Velocity factor f of a pair from q (or r^2, kernels without the q form), with the per-source
/// constant pre_j where the kernel has one.
template <class Kernel, bool Sym, class batch>
inline batch pair_velocity_factor(const batch& rq, const batch& s2, const batch& pre) noexcept {
  if constexpr (has_q_pre_form<Kernel, batch>) {
    if constexpr (Sym)
      return Kernel::velocity_factor_from_q_pre(rq, Kernel::velocity_pre(s2));
    else
      return Kernel::velocity_factor_from_q_pre(rq, pre);
  } else if constexpr (has_q_form<Kernel, batch>) {
    return Kernel::velocity_factor_from_q(rq, s2);
  } else {
    return Kernel::velocity_factor(rq, s2);
  }
}

/// Register-blocked inner loop of the direct formulation: B batches of W targets (W = batch
/// width) against a range of sources, each source broadcast once and used by all B batches;
/// accumulators stay in registers. Velocity: sum f r x alpha (3 accumulators); gradient: u (3),
/// sum f alpha (3), sum df c_i r_m (8 of the 9: the trace is zero), with c = r x alpha.
template <class Kernel, bool Grad, bool Sym, int B, class S>
struct target_block {
  using batch = xsimd::batch<S>;
  static constexpr std::size_t W = batch::size;
  static constexpr int NB = B;              ///< target batches
  static constexpr std::size_t NT = B * W;  ///< targets
  static constexpr int NC = Grad ? 14 : 3;  ///< accumulators per batch
  static constexpr bool q_form = has_q_form<Kernel, batch>;
  static constexpr bool q_pre = !Grad && !Sym && has_q_pre_form<Kernel, batch>;

  batch tx[B], ty[B], tz[B], ts2[B], lane[B];
  batch acc[B][NC];

  /// Loads the targets of local buffers (T = B W entries each).
  void load(const S* lx, const S* ly, const S* lz, const S* ls2, const S* ll) noexcept {
    for (int b = 0; b < B; ++b) {
      tx[b] = batch::load_aligned(lx + b * W);
      ty[b] = batch::load_aligned(ly + b * W);
      tz[b] = batch::load_aligned(lz + b * W);
      ts2[b] = batch::load_aligned(ls2 + b * W);
      lane[b] = batch::load_aligned(ll + b * W);
    }
  }

  void zero() noexcept {
#pragma GCC unroll 4
    for (int b = 0; b < B; ++b)
#pragma GCC unroll 15
      for (int c = 0; c < NC; ++c) acc[b][c] = batch(S(0));
  }

  /// Adds sources [j0, j1). Masked: the source whose index equals the target index is skipped
  /// (self-interaction); jbase is the global index of lane 0 of batch 0. Targets and
  /// accumulators in locals, as in centred_block::run.
  template <bool Masked>
  AZIMUTH_VPM_INLINE void run(const source_pack<S>& s, const centred_sources<S>& /*unused*/,
                              std::size_t j0, std::size_t j1, std::size_t jbase) noexcept {
    if (j1 <= j0) return;
    batch px[B], py[B], pz[B], ps2[B], a[B][NC];
#pragma GCC unroll 4
    for (int b = 0; b < B; ++b) {
      px[b] = tx[b];
      py[b] = ty[b];
      pz[b] = tz[b];
      ps2[b] = ts2[b];
#pragma GCC unroll 15
      for (int c = 0; c < NC; ++c) a[b][c] = acc[b][c];
    }
    struct pair_state {
      batch dx, dy, dz, f, df;
    };
    // distance and kernel factors of source j for every target batch
    auto f_stage = [&](std::size_t j, pair_state(&st)[B]) AZIMUTH_VPM_LAMBDA_INLINE {
      const batch sx(s.x[j]), sy(s.y[j]), sz(s.z[j]);
      batch ss2(s.s2[j]);
      batch pre(S(0));
      if constexpr (q_pre)
        pre = batch(s.pre[j]);
      else
        opaque(ss2);  // keep s^2 a vector: products with it stay one vector op per source
#pragma GCC unroll 4
      for (int b = 0; b < B; ++b) {
        const batch dx = px[b] - sx, dy = py[b] - sy, dz = pz[b] - sz;
        batch s2 = ss2;
        if constexpr (Sym) s2 = ps2[b] + ss2;
        // q = r^2 + s^2 (kernels of q) or r^2
        const batch rq =
            xsimd::fma(dz, dz, xsimd::fma(dy, dy, q_form ? xsimd::fma(dx, dx, s2) : dx * dx));
        st[b].dx = dx;
        st[b].dy = dy;
        st[b].dz = dz;
        if constexpr (!Grad) {
          st[b].f = pair_velocity_factor<Kernel, Sym>(rq, s2, pre);
        } else {
          kernel_factors<batch> kf;
          if constexpr (q_form)
            kf = Kernel::factors_from_q(rq, s2);
          else
            kf = Kernel::factors(rq, s2);
          st[b].f = kf.f;
          st[b].df = kf.df;
        }
      }
    };
    // accumulate source j
    auto a_stage = [&](std::size_t j, const pair_state(&st)[B]) AZIMUTH_VPM_LAMBDA_INLINE {
      const batch ax(s.ax[j]), ay(s.ay[j]), az(s.az[j]);
#pragma GCC unroll 4
      for (int b = 0; b < B; ++b) {
        const batch dx = st[b].dx, dy = st[b].dy, dz = st[b].dz, f = st[b].f;
        if constexpr (!Grad) {
          a[b][0] = xsimd::fma(f, xsimd::fms(dy, az, dz * ay), a[b][0]);
          a[b][1] = xsimd::fma(f, xsimd::fms(dz, ax, dx * az), a[b][1]);
          a[b][2] = xsimd::fma(f, xsimd::fms(dx, ay, dy * ax), a[b][2]);
        } else {
          const batch df = st[b].df;
          // c = r x alpha
          const batch cx = xsimd::fms(dy, az, dz * ay);
          const batch cy = xsimd::fms(dz, ax, dx * az);
          const batch cz = xsimd::fms(dx, ay, dy * ax);
          a[b][0] = xsimd::fma(f, cx, a[b][0]);
          a[b][1] = xsimd::fma(f, cy, a[b][1]);
          a[b][2] = xsimd::fma(f, cz, a[b][2]);
          a[b][3] = xsimd::fma(f, ax, a[b][3]);
          a[b][4] = xsimd::fma(f, ay, a[b][4]);
          a[b][5] = xsimd::fma(f, az, a[b][5]);
          const batch t[3] = {df * cx, df * cy, df * cz};
          const batch r[3] = {dx, dy, dz};
          // sum df c_i r_m without (i, m) = (z, z): c . r = (r x alpha) . r = 0, so the trace
          // vanishes and the driver forms the zz entry from the xx and yy ones (saves an FMA
          // and an accumulator register per pair)
#pragma GCC unroll 8
          for (int q = 0; q < 8; ++q) a[b][6 + q] = xsimd::fma(t[q / 3], r[q % 3], a[b][6 + q]);
        }
      }
    };
    pair_state st[B];
    if constexpr (Masked) {
      for (std::size_t j = j0; j < j1; ++j) {
        const batch jj(S(j - jbase));
        f_stage(j, st);
#pragma GCC unroll 4
        for (int b = 0; b < B; ++b) {
          const auto keep = lane[b] != jj;
          st[b].f = xsimd::select(keep, st[b].f, batch(S(0)));
          if constexpr (Grad) st[b].df = xsimd::select(keep, st[b].df, batch(S(0)));
        }
        a_stage(j, st);
      }
    } else {
      // plain loop: software pipelining (as in centred_block) measured slower here, 0.60 -> 0.49
      // of the peak for the float gradient in the driver (faster on the loop alone)
      for (std::size_t j = j0; j < j1; ++j) {
        f_stage(j, st);
        a_stage(j, st);
      }
    }
#pragma GCC unroll 4
    for (int b = 0; b < B; ++b)
#pragma GCC unroll 15
      for (int c = 0; c < NC; ++c) acc[b][c] = a[b][c];
  }
};

/// Register-blocked inner loop of the centred velocity formulation. With the block centre c,
/// p_i = x_i - c, p_j = x_j - c and beta_j = p_j x alpha_j,
///   sum_j f r x alpha_j = p_i x sum_j f alpha_j - sum_j f beta_j,
/// so a pair costs 6 FMAs (accumulators sum f alpha, sum f beta) instead of a cross product and 3
/// FMAs. Expanded (double): q = |p_i|^2 + k_j - 2 p_i.p_j, k_j = |p_j|^2 + s_j^2, 4 operations
/// instead of 3 subtractions and 3 FMAs; the targets are held as -2 p_i and |p_i|^2 (+ sigma_i^2).
/// Round-off: relative ~ eps R / s (cross) and eps (R / s)^2 (expanded q) for a block of
/// half-diagonal R, which is why the driver uses it only on compact blocks.
template <class Kernel, bool Sym, bool Expanded, int B, class S>
struct centred_block {
  using batch = xsimd::batch<S>;
  static constexpr std::size_t W = batch::size;
  static constexpr int NB = B;              ///< target batches
  static constexpr std::size_t NT = B * W;  ///< targets
  static constexpr int NC = 6;
  static constexpr bool q_pre = !Sym && has_q_pre_form<Kernel, batch>;
  static_assert(has_q_form<Kernel, batch>, "centred blocks need the q form");

  batch tx[B], ty[B], tz[B], ta[B], ts2[B], lane[B];
  batch acc[B][NC];

  /// Targets from local buffers: original coordinates (or, Expanded, already -2 p_i), ta:
  /// Expanded |p_i|^2 (+ sigma_i^2 if Sym); ls2: sigma_i^2 (Sym).
  void load(const S* lx, const S* ly, const S* lz, const S* la, const S* ls2,
            const S* ll) noexcept {
    for (int b = 0; b < B; ++b) {
      tx[b] = batch::load_aligned(lx + b * W);
      ty[b] = batch::load_aligned(ly + b * W);
      tz[b] = batch::load_aligned(lz + b * W);
      ta[b] = batch::load_aligned(la + b * W);
      ts2[b] = batch::load_aligned(ls2 + b * W);
      lane[b] = batch::load_aligned(ll + b * W);
    }
  }

  void zero() noexcept {
#pragma GCC unroll 4
    for (int b = 0; b < B; ++b)
#pragma GCC unroll 6
      for (int c = 0; c < NC; ++c) acc[b][c] = batch(S(0));
  }

  /// Adds sources [j0, j1); Masked skips the source whose index equals the target's (jbase: global
  /// index of lane 0 of batch 0). Unmasked ranges are software-pipelined over sources: iteration j
  /// accumulates source j, forms the factor of j + 1 and the distance of j + 2, so that the three
  /// dependent chains of a pair (about 50 cycles) overlap without relying on the out-of-order
  /// window (its scheduler fills up otherwise). Same operations in the same order per target as
  /// a plain loop, so the same results. Targets and accumulators are copied to locals for the
  /// loop (members would be reloaded and stored around every source: the source arrays may alias
  /// them as far as the compiler knows).
  template <bool Masked>
  AZIMUTH_VPM_INLINE void run(const source_pack<S>& s, const centred_sources<S>& cs, std::size_t j0,
                              std::size_t j1, std::size_t jbase) noexcept {
    if (j1 <= j0) return;
    const std::size_t o = cs.base;  // cs holds the tile: source j at j - o
    batch px[B], py[B], pz[B], pa[B], ps2[B], a[B][NC];
#pragma GCC unroll 4
    for (int b = 0; b < B; ++b) {
      px[b] = tx[b];
      py[b] = ty[b];
      pz[b] = tz[b];
      pa[b] = ta[b];
      ps2[b] = ts2[b];
#pragma GCC unroll 6
      for (int c = 0; c < NC; ++c) a[b][c] = acc[b][c];
    }
    // stage 1: q = r^2 + s^2 of source j for every target batch
    auto q_stage = [&](std::size_t j, batch(&q)[B]) AZIMUTH_VPM_LAMBDA_INLINE {
#pragma GCC unroll 4
      for (int b = 0; b < B; ++b) {
        if constexpr (Expanded) {
          q[b] = xsimd::fma(
              pz[b], batch(cs.pz[j - o]),
              xsimd::fma(py[b], batch(cs.py[j - o]),
                         xsimd::fma(px[b], batch(cs.px[j - o]), pa[b] + batch(cs.k[j - o]))));
        } else {
          const batch dx = px[b] - batch(s.x[j]), dy = py[b] - batch(s.y[j]),
                      dz = pz[b] - batch(s.z[j]);
          batch s2(s.s2[j]);
          if constexpr (Sym) s2 = ps2[b] + s2;
          q[b] = xsimd::fma(dz, dz, xsimd::fma(dy, dy, xsimd::fma(dx, dx, s2)));
        }
      }
    };
    // stage 2: the velocity factor f of source j from q
    auto f_stage = [&](std::size_t j, const batch(&q)[B], batch(&f)[B]) AZIMUTH_VPM_LAMBDA_INLINE {
#pragma GCC unroll 4
      for (int b = 0; b < B; ++b) {
        batch s2(S(0));
        if constexpr (Sym) s2 = ps2[b] + batch(s.s2[j]);
        if constexpr (!Sym && !q_pre) s2 = batch(s.s2[j]);
        f[b] = pair_velocity_factor<Kernel, Sym>(q[b], s2, q_pre ? batch(s.pre[j]) : batch(S(0)));
      }
    };
    // stage 3: accumulate f alpha_j and f beta_j
    auto a_stage = [&](std::size_t j, const batch(&f)[B]) AZIMUTH_VPM_LAMBDA_INLINE {
#pragma GCC unroll 4
      for (int b = 0; b < B; ++b) {
        a[b][0] = xsimd::fma(f[b], batch(s.ax[j]), a[b][0]);
        a[b][1] = xsimd::fma(f[b], batch(s.ay[j]), a[b][1]);
        a[b][2] = xsimd::fma(f[b], batch(s.az[j]), a[b][2]);
        a[b][3] = xsimd::fma(f[b], batch(cs.bx[j - o]), a[b][3]);
        a[b][4] = xsimd::fma(f[b], batch(cs.by[j - o]), a[b][4]);
        a[b][5] = xsimd::fma(f[b], batch(cs.bz[j - o]), a[b][5]);
      }
    };
    batch q[B], f[B];
    if constexpr (Masked) {
      for (std::size_t j = j0; j < j1; ++j) {
        const batch jj(S(j - jbase));
        q_stage(j, q);
        f_stage(j, q, f);
#pragma GCC unroll 4
        for (int b = 0; b < B; ++b) f[b] = xsimd::select(lane[b] != jj, f[b], batch(S(0)));
        a_stage(j, f);
      }
    } else if (j1 - j0 < 2) {
      q_stage(j0, q);
      f_stage(j0, q, f);
      a_stage(j0, f);
    } else {
      batch qn[B], fn[B];
      q_stage(j0, q);
      f_stage(j0, q, f);
      q_stage(j0 + 1, q);
      std::size_t j = j0;
      for (; j + 2 < j1; ++j) {
        f_stage(j + 1, q, fn);
        q_stage(j + 2, qn);
        a_stage(j, f);
#pragma GCC unroll 4
        for (int b = 0; b < B; ++b) {
          q[b] = qn[b];
          f[b] = fn[b];
        }
      }
      f_stage(j + 1, q, fn);
      a_stage(j, f);
      a_stage(j + 1, fn);
    }
#pragma GCC unroll 4
    for (int b = 0; b < B; ++b)
#pragma GCC unroll 6
      for (int c = 0; c < NC; ++c) acc[b][c] = a[b][c];
  }
};

/// dst[l] += v[l] for the W lanes of v, widened to A (double for float partial sums). AVX-512
/// float -> double: two 512-bit conversions (the auto-vectorized loop uses 256-bit ones).
template <class A, class S, class Arch>
AZIMUTH_VPM_INLINE void add_widened(const xsimd::batch<S, Arch>& v, A* dst) noexcept {
  constexpr std::size_t W = xsimd::batch<S, Arch>::size;
#if defined(__AVX512F__)
  if constexpr (std::is_same_v<S, float> && std::is_same_v<A, double> && W == 16) {
    const __m512 r = v;
    const __m512d lo = _mm512_cvtps_pd(_mm512_castps512_ps256(r));
    const __m512d hi =
        _mm512_cvtps_pd(_mm256_castpd_ps(_mm512_extractf64x4_pd(_mm512_castps_pd(r), 1)));
    _mm512_store_pd(dst, _mm512_add_pd(_mm512_load_pd(dst), lo));
    _mm512_store_pd(dst + 8, _mm512_add_pd(_mm512_load_pd(dst + 8), hi));
    return;
  }
#endif
  if constexpr (std::is_same_v<A, S>) {
    (xsimd::batch<S, Arch>::load_aligned(dst) + v).store_aligned(dst);
  } else {
    alignas(64) S tmp[W];
    v.store_aligned(tmp);
    for (std::size_t l = 0; l < W; ++l) dst[l] += A(tmp[l]);
  }
}

/// Sources [c0, c1) on a register block (its accumulators zeroed first) whose targets are
/// [i0, i0 + nt); with self, the sources of the same indices take the masked loop. The block's
/// partial sums are then added into sum[q][l] (type A: S, or double for float partial sums).
template <class Blk, class S, class A>
AZIMUTH_VPM_INLINE void sweep_sources(Blk& blk, const source_pack<S>& src,
                                      const centred_sources<S>& cs, std::size_t c0, std::size_t c1,
                                      std::size_t i0, std::size_t nt, bool self,
                                      A (&sum)[Blk::NC][Blk::NT]) noexcept {
  std::size_t lo = src.n, hi = src.n;
  if (self && i0 < src.n) {
    lo = i0;
    hi = std::min(i0 + nt, src.n);
  }
  const std::size_t a = std::clamp(lo, c0, c1), e = std::clamp(hi, c0, c1);
  blk.zero();
  blk.template run<false>(src, cs, c0, a, i0);
  blk.template run<true>(src, cs, a, e, i0);
  blk.template run<false>(src, cs, e, c1, i0);
  for (int q = 0; q < Blk::NC; ++q)
    for (int b = 0; b < Blk::NB; ++b) add_widened(blk.acc[b][q], sum[q] + std::size_t(b) * Blk::W);
}

/// Morton (Z-order) permutation of the targets on a 2^10 grid over their bounding box; ties
/// broken by index (deterministic).
template <class S>
std::vector<std::uint32_t> morton_order(const target_view<S>& t) {
  const std::size_t n = t.n;
  S lo[3], hi[3];
  const S* c[3] = {t.x, t.y, t.z};
  for (int d = 0; d < 3; ++d) {
    const auto [mn, mx] = std::minmax_element(c[d], c[d] + n);
    lo[d] = *mn;
    hi[d] = *mx;
  }
  const double ext =
      std::max({double(hi[0] - lo[0]), double(hi[1] - lo[1]), double(hi[2] - lo[2]), 1e-300});
  const double scale = 1023.0 / ext;
  auto spread = [](std::uint64_t v) {  // 10 bits -> every third bit
    v = (v | (v << 16)) & 0x030000FFull;
    v = (v | (v << 8)) & 0x0300F00Full;
    v = (v | (v << 4)) & 0x030C30C3ull;
    v = (v | (v << 2)) & 0x09249249ull;
    return v;
  };
  std::vector<std::uint32_t> key(n);
  for (std::size_t i = 0; i < n; ++i) {
    std::uint64_t m = 0;
    for (int d = 0; d < 3; ++d) {
      const double u = std::clamp((double(c[d][i]) - double(lo[d])) * scale, 0.0, 1023.0);
      m |= spread(std::uint64_t(u)) << d;
    }
    key[i] = std::uint32_t(m);  // 30 bits
  }
  // Stable LSD radix sort of (code, index) by the 30-bit code, 3 passes of 10 bits (ties keep
  // index order, as a comparison sort of (code, index) would; with the codes, ~3x faster than the
  // std::sort it replaces, which was ~1 % of a 16k-particle call, serial).
  std::vector<std::uint32_t> perm(n), tmp(n), tkey(n);
  for (std::size_t i = 0; i < n; ++i) perm[i] = std::uint32_t(i);
  std::vector<std::size_t> count(1025);
  for (int pass = 0; pass < 3; ++pass) {
    const int shift = 10 * pass;
    std::fill(count.begin(), count.end(), std::size_t(0));
    for (std::size_t i = 0; i < n; ++i) ++count[((key[i] >> shift) & 1023u) + 1];
    for (std::size_t b = 0; b < 1024; ++b) count[b + 1] += count[b];
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t d = count[(key[i] >> shift) & 1023u]++;
      tmp[d] = perm[i];
      tkey[d] = key[i];
    }
    perm.swap(tmp);
    key.swap(tkey);
  }
  return perm;
}

/// Whether a call of n_t targets x n_s sources in nblk blocks runs on several threads.
inline bool run_parallel(std::size_t n_t, std::size_t n_s, std::size_t nblk, int threads) {
  return threads > 1 && double(n_t) * double(n_s) >= double(AZIMUTH_VPM_SERIAL_PAIRS) &&
         nblk >= 2 * std::size_t(threads);
}

/// Direct formulation in the caller's target order: velocity (when the centred path does not
/// apply) and velocity + gradient.
template <class Kernel, bool Grad, bool Sym, class S, class A>
void induce_simd_impl(const source_pack<S>& src, const target_view<S>& tgt, induced_view<A> out,
                      bool self, int threads) {
  constexpr int B = Grad ? AZIMUTH_VPM_BLOCK_GRADIENT : AZIMUTH_VPM_BLOCK_VELOCITY;
  using blk_t = target_block<Kernel, Grad, Sym, B, S>;
  constexpr std::size_t W = blk_t::W;
  constexpr std::size_t T = B * W;  // targets per block
  constexpr int NC = blk_t::NC;
  // Float pair arithmetic with double accumulation: float partial sums over chunks of sources,
  // added into double per chunk (cheap, bounds the float round-off growth by the chunk length).
  constexpr std::size_t chunk = std::is_same_v<A, S> ? std::size_t(-1) : std::size_t(512);
  const std::size_t nblk = (tgt.n + T - 1) / T;
  const A k = A(-1.0 / (4.0 * std::numbers::pi));
  const long long nb = static_cast<long long>(nblk);
  [[maybe_unused]] const bool par = run_parallel(tgt.n, src.n, nblk, threads);
  (void)threads;
  const centred_sources<S> none{};
#if defined(_OPENMP)
#pragma omp parallel for schedule(static) num_threads(threads) if (par)
#endif
  for (long long ib = 0; ib < nb; ++ib) {
    const std::size_t i0 = std::size_t(ib) * T;
    const std::size_t nt = std::min(T, tgt.n - i0);
    blk_t blk;
    {
      alignas(64) S lx[T], ly[T], lz[T], bs[T], bl[T];
      for (std::size_t l = 0; l < T; ++l) {
        const std::size_t i = i0 + std::min(l, nt - 1);  // pad with the last valid target
        lx[l] = tgt.x[i];
        ly[l] = tgt.y[i];
        lz[l] = tgt.z[i];
        bs[l] = Sym ? tgt.sigma[i] * tgt.sigma[i] : S(0);
        bl[l] = S(l);
      }
      blk.load(lx, ly, lz, bs, bl);
    }
    alignas(64) A sum[NC][T] = {};
    for (std::size_t c0 = 0; c0 < src.n;) {
      const std::size_t c1 = (src.n - c0 > chunk) ? c0 + chunk : src.n;
      sweep_sources(blk, src, none, c0, c1, i0, nt, self, sum);
      c0 = c1;
    }
    for (std::size_t l = 0; l < nt; ++l) {
      const std::size_t i = i0 + l;
      out.u[i] = k * sum[0][l];
      out.v[i] = k * sum[1][l];
      out.w[i] = k * sum[2][l];
      if constexpr (Grad) {
        // grad_im = k (2 sum df c_i r_m + f eps_imk alpha_k)
        const A ax = sum[3][l], ay = sum[4][l], az = sum[5][l];
        const A eps[9] = {0, az, -ay, -az, 0, ax, ay, -ax, 0};
        for (int q = 0; q < 8; ++q)
          out.grad[std::size_t(q)][i] = k * (A(2) * sum[6 + q][l] + eps[q]);
        // trace-free: sum df c_z r_z = -(sum df c_x r_x + sum df c_y r_y)
        out.grad[8][i] = k * (A(-2) * (sum[6][l] + sum[10][l]) + eps[8]);
      }
    }
  }
}

/// Velocity on Morton-ordered targets: superblocks of G register blocks share a centre c and one
/// per-source precomputation; where the superblock is compact (half-diagonal R <= kappa s_min)
/// the centred formulation runs on all its blocks. Otherwise (a superblock straddling a jump of
/// the Morton curve) each register block is tested on its own: compact ones run centred about
/// their own centre, the rest run the direct formulation. Results are scattered back to the
/// caller's order.
template <class Kernel, bool Sym, class S, class A>
void induce_velocity_sorted(const source_view<S>& sv, const target_view<S>& tgt_in,
                            induced_view<A> out, bool self, int threads) {
  using batch = xsimd::batch<S>;
  constexpr bool is_double = std::is_same_v<S, double>;
  constexpr bool Expanded = is_double ? AZIMUTH_VPM_EXPANDED != 0 : AZIMUTH_VPM_EXPANDED_FLOAT != 0;
  constexpr int BC = AZIMUTH_VPM_BLOCK_CENTRED;
  using cblk_t = centred_block<Kernel, Sym, Expanded, BC, S>;
  using dblk_t = target_block<Kernel, false, Sym, BC, S>;  // same block size as the centred one
  constexpr std::size_t W = batch::size;
  constexpr std::size_t TC = BC * W;  // targets per register block
  constexpr std::size_t G =
      is_double ? AZIMUTH_VPM_SUPERBLOCK_DOUBLE : AZIMUTH_VPM_SUPERBLOCK_FLOAT;
  constexpr std::size_t TS = G * TC;  // targets per superblock
  constexpr double kappa = is_double ? AZIMUTH_VPM_KAPPA_DOUBLE : AZIMUTH_VPM_KAPPA_FLOAT;
  // Float: partial sums over chunks of AZIMUTH_VPM_CHUNK_FLOAT (128) sources added in double,
  // whatever A. The centred sums carry terms ~ R / r larger than their result, and their float
  // round-off grows with the chunk length: 128 keeps the centred blocks' error at or below the
  // direct formulation's (measured: 512 gave up to 1.6e-5 normwise on a sparse field, 128
  // 4.6e-6) for ~2 % of the time.
  using AS = std::conditional_t<is_double, A, double>;
  constexpr std::size_t chunk = is_double ? std::size_t(-1) : std::size_t(AZIMUTH_VPM_CHUNK_FLOAT);
  // sources per tile of the centred blocks (float: the chunk; double: AZIMUTH_VPM_TILE_DOUBLE)
  constexpr std::size_t tile = is_double ? std::size_t(AZIMUTH_VPM_TILE_DOUBLE) : chunk;
  static_assert(tile % W == 0,
                "AZIMUTH_VPM_TILE_DOUBLE / AZIMUTH_VPM_CHUNK_FLOAT must be a "
                "multiple of the batch width (tiles start on whole batches)");
  const AS kpi = AS(-1.0 / (4.0 * std::numbers::pi));

  const std::size_t n = tgt_in.n;
  const std::vector<std::uint32_t> perm = morton_order(tgt_in);
  // permuted targets
  using vec = std::vector<S, xsimd::aligned_allocator<S>>;
  vec tx(n), ty(n), tz(n), ts2(Sym ? n : 0);
  for (std::size_t i = 0; i < n; ++i) {
    tx[i] = tgt_in.x[perm[i]];
    ty[i] = tgt_in.y[perm[i]];
    tz[i] = tgt_in.z[perm[i]];
    if constexpr (Sym) ts2[i] = tgt_in.sigma[perm[i]] * tgt_in.sigma[perm[i]];
  }
  // self: the sources are the targets, permuted alike, so the pair (i, i) stays on the diagonal
  source_pack<S> src(sv, self ? perm.data() : nullptr);
  src.template precompute<Kernel>();
  double smin2 = 1e300;
  for (std::size_t j = 0; j < src.n; ++j) smin2 = std::min(smin2, double(src.s2[j]));
  const double kappa2_smin2 = kappa * kappa * smin2;

  std::vector<AS> ou(n), ov(n), ow(n);
  const std::size_t nsb = (n + TS - 1) / TS;
  const long long nb = static_cast<long long>(nsb);
  [[maybe_unused]] const bool par = run_parallel(n, src.n, nsb, threads);
  (void)threads;
#if defined(_OPENMP)
#pragma omp parallel num_threads(threads) if (par)
#endif
  {
    centred_sources<S> cs;
    cs.init(std::min(tile, src.n_pad), Expanded);
    // centre c of the bounding box of targets [a, b) and whether it is compact
    auto compact = [&](std::size_t a, std::size_t b, S(&c)[3]) {
      double r2 = 0;
      const S* lp[3] = {tx.data(), ty.data(), tz.data()};
      for (int d = 0; d < 3; ++d) {
        const auto [mn, mx] = std::minmax_element(lp[d] + a, lp[d] + b);
        c[d] = S(0.5) * (*mn + *mx);
        const double h = 0.5 * (double(*mx) - double(*mn));
        r2 += h * h;
      }
      return AZIMUTH_VPM_CENTRED != 0 && r2 <= kappa2_smin2;
    };
    // per-source data of the centred formulation about c for the tile of sources [j0, j1): j0 a
    // multiple of the batch width, whole batches (the source arrays are padded to n_pad, the
    // tile buffers hold min(tile, n_pad) entries)
    auto prepare = [&](const S(&c)[3], std::size_t j0, std::size_t j1) {
      // pointers in locals: stores through S* could alias the members as far as GCC knows
      const S *sx = src.x + j0, *sy = src.y + j0, *sz = src.z + j0, *sax = src.ax + j0,
              *say = src.ay + j0, *saz = src.az + j0, *ss2 = src.s2 + j0;
      S *bx = cs.bx, *by = cs.by, *bz = cs.bz, *px_ = cs.px, *py_ = cs.py, *pz_ = cs.pz, *pk = cs.k;
      cs.base = j0;
      const batch cx(c[0]), cy(c[1]), cz(c[2]);
      for (std::size_t j = 0; j < j1 - j0; j += W) {
        const batch px = batch::load_aligned(sx + j) - cx;
        const batch py = batch::load_aligned(sy + j) - cy;
        const batch pz = batch::load_aligned(sz + j) - cz;
        const batch ax = batch::load_aligned(sax + j);
        const batch ay = batch::load_aligned(say + j);
        const batch az = batch::load_aligned(saz + j);
        xsimd::fms(py, az, pz * ay).store_aligned(bx + j);
        xsimd::fms(pz, ax, px * az).store_aligned(by + j);
        xsimd::fms(px, ay, py * ax).store_aligned(bz + j);
        if constexpr (Expanded) {
          px.store_aligned(px_ + j);
          py.store_aligned(py_ + j);
          pz.store_aligned(pz_ + j);
          xsimd::fma(px, px, xsimd::fma(py, py, xsimd::fma(pz, pz, batch::load_aligned(ss2 + j))))
              .store_aligned(pk + j);
        }
      }
    };
    // local, padded copy of the register block of targets [i0, i0 + nt) (about c if centred)
    struct block_targets {
      alignas(64) S x[TC], y[TC], z[TC], a[TC], s2[TC], lane[TC];
    };
    auto gather = [&](std::size_t i0, std::size_t nt, bool centred, const S(&c)[3],
                      block_targets& t) {
      for (std::size_t l = 0; l < TC; ++l) {
        const std::size_t i = i0 + std::min(l, nt - 1);  // pad with the last valid target
        t.x[l] = tx[i];
        t.y[l] = ty[i];
        t.z[l] = tz[i];
        t.s2[l] = Sym ? ts2[i] : S(0);
        t.lane[l] = S(l);
        t.a[l] = S(0);
        if (centred && Expanded) {
          const S px = tx[i] - c[0], py = ty[i] - c[1], pz = tz[i] - c[2];
          t.x[l] = S(-2) * px;
          t.y[l] = S(-2) * py;
          t.z[l] = S(-2) * pz;
          t.a[l] = px * px + py * py + pz * pz + t.s2[l];
        }
      }
    };
    // Centred: the register blocks of targets [s0, s1) about c. Tiled over the sources: each tile's
    // per-source data is prepared right before all blocks sweep it, so it is read back from L1
    // (prepared whole, its 7 arrays stream through L2 and cost ~6 % of the time in float).
    auto run_centred = [&](std::size_t s0, std::size_t s1, const S(&c)[3]) {
      const std::size_t nbk = (s1 - s0 + TC - 1) / TC;  // <= G
      cblk_t blk[G];
      alignas(64) AS sum[G][6][TC];
      for (std::size_t k = 0; k < nbk; ++k) {
        const std::size_t i0 = s0 + k * TC;
        block_targets t;
        gather(i0, std::min(TC, s1 - i0), true, c, t);
        blk[k].load(t.x, t.y, t.z, t.a, t.s2, t.lane);
        for (auto& row : sum[k])
          for (auto& v : row) v = AS(0);
      }
      for (std::size_t c0 = 0; c0 < src.n;) {
        const std::size_t c1 = (src.n - c0 > tile) ? c0 + tile : src.n;
        prepare(c, c0, c1);
        for (std::size_t k = 0; k < nbk; ++k) {
          const std::size_t i0 = s0 + k * TC;
          sweep_sources(blk[k], src, cs, c0, c1, i0, std::min(TC, s1 - i0), self, sum[k]);
        }
        c0 = c1;
      }
      for (std::size_t k = 0; k < nbk; ++k)
        for (std::size_t l = 0; l < std::min(TC, s1 - s0 - k * TC); ++l) {
          const std::size_t i = s0 + k * TC + l;
          // u = k (p_i x sum f alpha - sum f beta)
          const AS px = AS(tx[i] - c[0]), py = AS(ty[i] - c[1]), pz = AS(tz[i] - c[2]);
          const auto& sm = sum[k];
          ou[i] = kpi * (py * sm[2][l] - pz * sm[1][l] - sm[3][l]);
          ov[i] = kpi * (pz * sm[0][l] - px * sm[2][l] - sm[4][l]);
          ow[i] = kpi * (px * sm[1][l] - py * sm[0][l] - sm[5][l]);
        }
    };
    // Direct: one register block, all sources (chunked partial sums in float)
    auto run_direct = [&](std::size_t i0, std::size_t nt) {
      const S c0[3] = {S(0), S(0), S(0)};
      block_targets t;
      gather(i0, nt, false, c0, t);
      dblk_t blk;
      blk.load(t.x, t.y, t.z, t.s2, t.lane);
      alignas(64) AS sum[3][TC] = {};
      for (std::size_t j0 = 0; j0 < src.n;) {
        const std::size_t j1 = (src.n - j0 > chunk) ? j0 + chunk : src.n;
        sweep_sources(blk, src, cs, j0, j1, i0, nt, self, sum);
        j0 = j1;
      }
      for (std::size_t l = 0; l < nt; ++l) {
        ou[i0 + l] = kpi * sum[0][l];
        ov[i0 + l] = kpi * sum[1][l];
        ow[i0 + l] = kpi * sum[2][l];
      }
    };
#if defined(_OPENMP)
#pragma omp for schedule(dynamic, 1)
#endif
    for (long long ib = 0; ib < nb; ++ib) {
      const std::size_t s0 = std::size_t(ib) * TS;
      const std::size_t s1 = std::min(n, s0 + TS);
      S c[3];
      if (compact(s0, s1, c)) {
        run_centred(s0, s1, c);
      } else {
        for (std::size_t i0 = s0; i0 < s1; i0 += TC) {
          const std::size_t nt = std::min(TC, s1 - i0);
          S cb[3];
          if (compact(i0, i0 + nt, cb))
            run_centred(i0, i0 + nt, cb);
          else
            run_direct(i0, nt);
        }
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    out.u[perm[i]] = A(ou[i]);
    out.v[perm[i]] = A(ov[i]);
    out.w[perm[i]] = A(ow[i]);
  }
}

}  // namespace detail

/// Velocity (and, if out.has_gradient(), velocity gradient grad[3a + b] = du_a/dx_b) induced at
/// every target by all sources; same definitions, units and frames as induce_reference.
/// SIMD over targets (xsimd::batch<S> of the compile target: SSE2, AVX2, AVX-512), each source
/// broadcast once per block of target batches (sorted velocity: 2 batches, unsorted velocity: 4,
/// gradient: 1). Velocity with >= 64 sources (kernels with the q form) runs on Morton-ordered
/// targets in the centred formulation where blocks are compact (docs/vortex_kernels.md). Remainder
/// targets are padded in a local buffer (nothing is read past the arrays); OpenMP over target
/// blocks with opt.threads threads (0 = all). Each target's sum runs in a fixed source order, so
/// results do not depend on the thread count. S = float or double (pair arithmetic in S); A = S, or
/// A = double with S = float: float partial sums over chunks of sources (512 direct,
/// AZIMUTH_VPM_CHUNK_FLOAT on the sorted velocity path), accumulated in double.
template <class Kernel, class S, class A = S>
requires regularization<Kernel>
void induce_simd(const source_view<S>& src, const target_view<S>& tgt, induced_view<A> out,
                 const induction_options& opt = {}) {
  static_assert(std::is_same_v<S, float> || std::is_same_v<S, double>);
  static_assert(std::is_same_v<A, S> || (std::is_same_v<S, float> && std::is_same_v<A, double>),
                "accumulation type must be S, or double for float storage");
  if (tgt.n == 0) return;
  int threads = opt.threads;
#if defined(_OPENMP)
  if (threads <= 0) threads = omp_get_max_threads();
#endif
  if (threads <= 0) threads = 1;
  const bool grad = out.has_gradient();
  // velocity: Morton-ordered compact blocks (centred formulation) unless there are too few
  // sources for the sort and the per-block precomputation to pay
  constexpr bool can_sort = has_q_form<Kernel, xsimd::batch<S>> && AZIMUTH_VPM_CENTRED != 0;
  if constexpr (can_sort) {
    if (!grad && src.n >= 64 && tgt.n >= 2 * xsimd::batch<S>::size &&
        tgt.n < (std::size_t(1) << 32) && (!opt.self || src.n == tgt.n)) {
      if (opt.symmetric_core)
        detail::induce_velocity_sorted<Kernel, true>(src, tgt, out, opt.self, threads);
      else
        detail::induce_velocity_sorted<Kernel, false>(src, tgt, out, opt.self, threads);
      return;
    }
  }
  detail::source_pack<S> pack(src, nullptr);
  pack.template precompute<Kernel>();
  if (grad && opt.symmetric_core)
    detail::induce_simd_impl<Kernel, true, true>(pack, tgt, out, opt.self, threads);
  else if (grad)
    detail::induce_simd_impl<Kernel, true, false>(pack, tgt, out, opt.self, threads);
  else if (opt.symmetric_core)
    detail::induce_simd_impl<Kernel, false, true>(pack, tgt, out, opt.self, threads);
  else
    detail::induce_simd_impl<Kernel, false, false>(pack, tgt, out, opt.self, threads);
}

}  // namespace azimuth::vpm

// Treecode driver: trees, upward pass, dual-tree descent with M2L / P2P lists, leaf evaluation.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "azimuth/wake/vortex_particles/detail/dispatch_table.hpp"
#include "azimuth/wake/vortex_particles/detail/tree_far.hpp"
#include "azimuth/wake/vortex_particles/detail/tree_near.hpp"
#include "azimuth/wake/vortex_particles/octree.hpp"
#include "azimuth/wake/vortex_particles/tree_params.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace azimuth::vpm {
inline namespace AZIMUTH_VPM_ISA {
namespace detail {

/// Distance ratio rho_c = |r| / s from which the far field may use the singular kernel: the
/// smallest rho_c at which the estimated relative RMS error of replacing the kernel by the
/// singular one for every pair farther than rho_c s, in a uniform field of random strengths,
///   e_u(rho_c)^2 = int_{rho_c}^inf (1 - g)^2 rho^-2 drho / int_0^inf g^2 rho^-2 drho   (velocity)
///   e_g(rho_c)^2 = int_{rho_c}^inf [(1 - g)^2 + (1 - h)^2] rho^-4 drho
///                  / int_0^inf (g^2 + h^2) rho^-4 drho                                (gradient)
/// with g = f |r|^3 and h = df |r|^5 / (-3/2), is at most tol for both. (Derivation and the check
/// against brute-force sums in docs/treecode.md.) 0 for the singular kernel. One pass of 8000
/// points on a logarithmic grid, rho in [1e-3, 1e5].
template <class Kernel>
double far_field_rho(double tol) {
  constexpr int n = 8000;
  const double u0 = std::log(1e-3), u1 = std::log(1e5), du = (u1 - u0) / n;
  std::vector<double> fu(n + 1), fg(n + 1), du_(n + 1), dg(n + 1);
  double tu = 0, tg = 0;
  for (int k = 0; k <= n; ++k) {
    const double rho = std::exp(u0 + k * du);
    const kernel_factors<double> kf = Kernel::factors(rho * rho, 1.0);
    const double r3 = rho * rho * rho;
    const double g = kf.f * r3, h = kf.df * r3 * rho * rho / -1.5;
    const double i2 = 1.0 / (rho * rho), i4 = i2 * i2;
    // integrands in u = ln rho (d rho = rho du)
    fu[std::size_t(k)] = (1 - g) * (1 - g) * i2 * rho;
    fg[std::size_t(k)] = ((1 - g) * (1 - g) + (1 - h) * (1 - h)) * i4 * rho;
    du_[std::size_t(k)] = g * g * i2 * rho;
    dg[std::size_t(k)] = (g * g + h * h) * i4 * rho;
    if (k > 0) {
      tu += 0.5 * du * (du_[std::size_t(k)] + du_[std::size_t(k - 1)]);
      tg += 0.5 * du * (dg[std::size_t(k)] + dg[std::size_t(k - 1)]);
    }
  }
  double eu = 0, eg = 0;
  double rho_c = 0;
  for (int k = n; k > 0; --k) {
    eu += 0.5 * du * (fu[std::size_t(k)] + fu[std::size_t(k - 1)]);
    eg += 0.5 * du * (fg[std::size_t(k)] + fg[std::size_t(k - 1)]);
    if (eu > tol * tol * tu || eg > tol * tol * tg) return std::exp(u0 + k * du);
    rho_c = std::exp(u0 + (k - 1) * du);
  }
  return rho_c <= 1.0001e-3 ? 0.0 : rho_c;
}

/// Settings of one tree evaluation (validated by the public tree_params).
struct tree_settings {
  double theta = 0.5;
  int order = 6;
  std::size_t leaf_size = 48;
  double regularization_tolerance = 5e-5;
  /// A leaf pair accepted by the MAC still interacts directly when n_A n_B <= this (the M2L
  /// would cost more than the pairs).
  double direct_pairs_below = 0.0;
};

/// Reusable buffers of the treecode for one scalar S (a cache: copying gives an empty one).
template <class S>
struct tree_buffers {
  tree_stats stats;  ///< of the last evaluation
  octree sources, targets;
  source_pack<S> pack;
  std::vector<S, xsimd::aligned_allocator<S, 64>> tx, ty, tz, ts2;
  std::vector<double> moments;  ///< M (upward pass, double)
  std::vector<S> moments_m2l;   ///< M' in S on the reduced set, read by the M2L
  std::unique_ptr<far_tables> tables;
  std::vector<double> top_locals;
  // far_field_rho of the last kernel and tolerance (computing it takes ~0.5 ms)
  std::string_view rho_kernel;
  double rho_tol = -1, rho_c = 0;
  /// The buffers of a precompiled variant, when the calls go through the run-time dispatch
  /// (azimuth::compiled; this object then only holds them and the stats).
  azimuth::detail::vpm_dispatch::variant_cache dispatched;

  tree_buffers() = default;
  tree_buffers(const tree_buffers&) : tree_buffers() {}
  tree_buffers& operator=(const tree_buffers&) { return *this; }
  tree_buffers(tree_buffers&&) noexcept = default;
  tree_buffers& operator=(tree_buffers&&) noexcept = default;

  const far_tables& tables_for(int order) {
    if (!tables || tables->order != order) tables = std::make_unique<far_tables>(order);
    return *tables;
  }
};

/// Per-thread scratch of the descent (M2L in scalar F).
template <class F>
struct descent_scratch {
  struct level {
    std::vector<double> local;
    std::vector<std::uint32_t> next, near, m2l;
  };
  std::vector<level> levels;
  std::vector<std::uint32_t> stack;
  std::vector<source_range> ranges;
  std::size_t m2l_count = 0;
  double near_pairs = 0, near_lane_pairs = 0;
  std::vector<double> mono, useries, gseries;
  std::vector<xsimd::batch<double>, xsimd::aligned_allocator<xsimd::batch<double>>> mono_batch;
  m2l_simd<F> m2l;
  std::vector<std::array<double, 3>> dvec;
  std::vector<const F*> mptr;

  /// Scratch for a target tree of the given depth (levels are allocated up front: the descent
  /// holds references to the levels above it).
  descent_scratch(const far_tables& t, std::size_t depth)
      : levels(depth + 1),
        mono(l2l_scratch_size(t)),
        useries(3 * t.n_velocity),
        gseries(9 * t.n_gradient),
        mono_batch(t.n_velocity),
        m2l(t),
        dvec(m2l_simd<F>::W),
        mptr(m2l_simd<F>::W) {
    for (auto& l : levels) l.local.assign(3 * t.n_locals, 0.0);
  }
};

/// Writes a target leaf's results: the near field's kernel sums (called by near_direct for every
/// target i with its block's sums) plus the leaf's far field, evaluated per batch of double lanes
/// from its local expansion when the leaf has one.
template <bool Grad, class S, class A>
struct leaf_emitter {
  using batchd = xsimd::batch<double>;
  static constexpr std::size_t WD = batchd::size;
  const far_tables& tab;
  const octree_node& a;
  const S *tx, *ty, *tz;      // sorted targets
  const std::uint32_t* perm;  // sorted -> caller's index
  induced_view<A> out;
  const double *useries, *gseries;  // the leaf's velocity and gradient series
  batchd* mono_batch;
  bool has_local;
  alignas(64) double far[12][WD] = {};
  std::size_t far_base = std::size_t(-1);

  double far_at(std::size_t i, std::size_t q) {
    if (!has_local) return 0.0;
    const std::size_t base = a.begin + (i - a.begin) / WD * WD;
    if (base != far_base) {
      alignas(64) double zs[3][WD];
      for (std::size_t l = 0; l < WD; ++l) {
        const std::size_t k = std::min<std::size_t>(base + l, a.end - 1);
        zs[0][l] = double(tx[k]) - a.centre[0];
        zs[1][l] = double(ty[k]) - a.centre[1];
        zs[2][l] = double(tz[k]) - a.centre[2];
      }
      const batchd z[3] = {batchd::load_aligned(zs[0]), batchd::load_aligned(zs[1]),
                           batchd::load_aligned(zs[2])};
      batchd res[12];
      l2p_simd(tab, useries, gseries, z, Grad, res, mono_batch);
      for (std::size_t c = 0; c < (Grad ? 12u : 3u); ++c) res[c].store_aligned(far[c]);
      far_base = base;
    }
    return far[q][i - base];
  }

  template <class Sums>
  void operator()(std::size_t i, const Sums& sum, std::size_t l) {
    const double kpi = -1.0 / (4.0 * std::numbers::pi);
    const std::size_t o = perm[i];
    out.u[o] = A(kpi * sum[0][l] + far_at(i, 0));
    out.v[o] = A(kpi * sum[1][l] + far_at(i, 1));
    out.w[o] = A(kpi * sum[2][l] + far_at(i, 2));
    if constexpr (Grad) {
      // grad_im = k (2 sum df c_i r_m + f eps_imk alpha_k), trace-free zz
      const double ax = sum[3][l], ay = sum[4][l], az = sum[5][l];
      const double eps[9] = {0, az, -ay, -az, 0, ax, ay, -ax, 0};
      for (int q = 0; q < 8; ++q)
        out.grad[std::size_t(q)][o] =
            A(kpi * (2.0 * sum[6 + q][l] + eps[q]) + far_at(i, 3 + std::size_t(q)));
      out.grad[8][o] = A(kpi * (-2.0 * (sum[6][l] + sum[10][l]) + eps[8]) + far_at(i, 11));
    }
  }
};

/// What of a treecode evaluation depends on the kernel, as plain functions: its name, the
/// sources' precomputation, the far field's distance ratio (far_field_rho) and a leaf's near
/// field (near_direct). The rest (trees, upward pass, descent, M2L, L2P: induce_tree_run) does
/// not, and is compiled once per scalar, instruction set and (Grad, Sym), not once per kernel.
template <bool Grad, bool Sym, simd_tuning Tn, class S, class A>
struct tree_kernel_hooks {
  std::string_view name;
  void (*precompute)(source_pack<S>&);
  double (*rho)(double tolerance);
  void (*near)(const source_pack<S>&, const S* tx, const S* ty, const S* tz, const S* ts2,
               std::size_t t0, std::size_t t1, const source_range* ranges, std::size_t nr,
               bool self, leaf_emitter<Grad, S, A>& emit);
};

/// tree_kernel_hooks::precompute of Kernel: the sources' kernel-specific precomputation.
template <class Kernel, class S>
void precompute_pack(source_pack<S>& pack) {
  pack.template precompute<Kernel>();
}

/// tree_kernel_hooks::near of Kernel: a target leaf's near field against its source ranges.
template <class Kernel, bool Grad, bool Sym, simd_tuning Tn, class S, class A>
void near_leaf(const source_pack<S>& src, const S* tx, const S* ty, const S* tz, const S* ts2,
               std::size_t t0, std::size_t t1, const source_range* ranges, std::size_t nr,
               bool self, leaf_emitter<Grad, S, A>& emit) {
  near_direct<Kernel, Grad, Sym, Tn>(src, tx, ty, tz, ts2, t0, t1, ranges, nr, self, emit);
}

/// The evaluation of one call: sources (sorted, packed), targets (sorted), trees, moments.
template <bool Grad, bool Sym, simd_tuning Tn, class S, class A>
struct tree_evaluation {
  using batchd = xsimd::batch<double>;
  const tree_kernel_hooks<Grad, Sym, Tn, S, A>& kernel;
  const tree_settings& set;
  tree_buffers<S>& buf;
  const octree& st;  // source tree
  const octree& tt;  // target tree (== st for self)
  const far_tables& tab;
  const S *tx, *ty, *tz, *ts2;  // sorted targets
  bool self;
  int threads;
  induced_view<A> out;
  double rho_c;

  // --- multipole acceptance -------------------------------------------------------------------

  /// Far-field acceptance of (target node a, source node b): the opening angle
  /// R_a + R_b < theta d (strict: theta = 0 accepts nothing), and a separation of the closest
  /// possible points of at least rho_c times the largest core s of the pair.
  bool accept(const octree_node& a, const octree_node& b) const noexcept {
    double d2 = 0;
    for (std::size_t k = 0; k < 3; ++k) {
      const double t = a.centre[k] - b.centre[k];
      d2 += t * t;
    }
    const double rr = a.radius + b.radius;
    if (!(rr * rr < set.theta * set.theta * d2)) return false;
    double g2 = 0;  // the box gap only for the pairs that pass the opening angle
    for (std::size_t k = 0; k < 3; ++k) {
      const double gap = std::max({0.0, a.lo[k] - b.hi[k], b.lo[k] - a.hi[k]});
      g2 += gap * gap;
    }
    // separation max(gap, d - R_a - R_b) >= rho_c s, without square roots
    const double s2 =
        Sym ? a.sigma_max * a.sigma_max + b.sigma_max * b.sigma_max : b.sigma_max * b.sigma_max;
    const double need2 = rho_c * rho_c * s2;
    if (g2 >= need2) return true;
    const double need = std::sqrt(need2) + rr;
    return d2 >= need * need;
  }

  /// Sorts the candidates of target node a into M2L (accepted), near (leaf pairs, or cheap
  /// accepted pairs on a target leaf) and next (deferred to a's children) lists; opens source
  /// nodes as needed (the larger node of a pair is the one split).
  void interact(const octree_node& a, const std::vector<std::uint32_t>& cand,
                descent_scratch<S>& sc, typename descent_scratch<S>::level& lv) const {
    const auto& sn = st.nodes();
    lv.next.clear();
    lv.near.clear();
    lv.m2l.clear();
    auto& stack = sc.stack;
    stack.assign(cand.rbegin(), cand.rend());
    while (!stack.empty()) {
      const std::uint32_t ib = stack.back();
      stack.pop_back();
      const octree_node& b = sn[ib];
      if (accept(a, b)) {
        if (a.leaf() && double(a.size()) * double(b.size()) <= set.direct_pairs_below)
          lv.near.push_back(ib);
        else
          lv.m2l.push_back(ib);
      } else if (a.leaf() && b.leaf()) {
        lv.near.push_back(ib);
      } else if (a.leaf() || (!b.leaf() && b.radius > a.radius)) {
        for (unsigned c = b.children; c-- > 0;) stack.push_back(b.first_child + c);
      } else {
        lv.next.push_back(ib);
      }
    }
  }

  /// M2L of the list onto node a's local expansion (SIMD over source nodes).
  void apply_m2l(const octree_node& a, const std::vector<std::uint32_t>& list, double* local,
                 descent_scratch<S>& sc) const {
    if (list.empty()) return;
    const auto& sn = st.nodes();
    const std::size_t W = m2l_simd<S>::W, nr3 = 3 * tab.n_rmoments;
    sc.m2l_count += list.size();
    // length scale: the closest centre distance of the list (|d'| >= 1 in the M2L)
    double dmin2 = std::numeric_limits<double>::infinity();
    for (const std::uint32_t ib : list) {
      double d2 = 0;
      for (std::size_t k = 0; k < 3; ++k)
        d2 += (a.centre[k] - sn[ib].centre[k]) * (a.centre[k] - sn[ib].centre[k]);
      dmin2 = std::min(dmin2, d2);
    }
    sc.m2l.begin(std::sqrt(dmin2));
    const S* mbase = buf.moments_m2l.data();
    for (std::size_t l = 0; l < std::min(W, list.size()); ++l)
      sc.m2l.prefetch(mbase + std::size_t(list[l]) * nr3);
    for (std::size_t i = 0; i < list.size(); i += W) {
      const std::size_t cnt = std::min(W, list.size() - i);
      // the next batch's moments arrive while this one runs
      for (std::size_t l = i + W; l < std::min(i + 2 * W, list.size()); ++l)
        sc.m2l.prefetch(mbase + std::size_t(list[l]) * nr3);
      for (std::size_t l = 0; l < cnt; ++l) {
        const octree_node& b = sn[list[i + l]];
        for (std::size_t k = 0; k < 3; ++k) sc.dvec[l][k] = a.centre[k] - b.centre[k];
        sc.mptr[l] = buf.moments_m2l.data() + std::size_t(list[i + l]) * nr3;
      }
      sc.m2l.add(sc.dvec.data(), buf.moments_m2l.data(), sc.mptr.data(), cnt);
    }
    sc.m2l.reduce(local);
  }

  /// Near field and far field of a target leaf, written to the caller's arrays.
  void evaluate_leaf(const octree_node& a, const std::vector<std::uint32_t>& near,
                     const double* local, bool has_local, descent_scratch<S>& sc) const {
    const auto& sn = st.nodes();
    // merged, sorted source ranges of the near list
    auto& rg = sc.ranges;
    rg.clear();
    for (const std::uint32_t ib : near) rg.push_back({sn[ib].begin, sn[ib].end});
    std::sort(rg.begin(), rg.end(),
              [](const source_range& x, const source_range& y) { return x.begin < y.begin; });
    std::size_t w = 0;
    for (std::size_t r = 0; r < rg.size(); ++r) {
      if (w > 0 && rg[w - 1].end == rg[r].begin)
        rg[w - 1].end = rg[r].end;
      else
        rg[w++] = rg[r];
    }
    rg.resize(w);
    {
      const double lanes =
          double(near_lanes(a.size(), std::size_t(Tn.block(Grad, false)), xsimd::batch<S>::size,
                            xsimd::batch<S, simd_half_arch>::size));
      for (const auto& r : rg) {
        sc.near_pairs += double(r.end - r.begin) * double(a.size());
        sc.near_lane_pairs += double(r.end - r.begin) * lanes;
      }
    }
    if (has_local) velocity_series(tab, local, sc.useries.data(), sc.gseries.data());
    leaf_emitter<Grad, S, A> emit{tab,
                                  a,
                                  tx,
                                  ty,
                                  tz,
                                  tt.permutation().data(),
                                  out,
                                  sc.useries.data(),
                                  sc.gseries.data(),
                                  sc.mono_batch.data(),
                                  has_local};
    kernel.near(buf.pack, tx, ty, tz, ts2, a.begin, a.end, rg.data(), rg.size(), self, emit);
  }

  /// Descent of target node ia with its candidates and its parent's local expansion.
  void descend(std::uint32_t ia, const std::vector<std::uint32_t>& cand, const double* parent_local,
               std::size_t depth, descent_scratch<S>& sc) const {
    const octree_node& a = tt.nodes()[ia];
    auto& lv = sc.levels[depth];
    bool has_local = parent_local != nullptr;
    if (has_local) {
      std::fill(lv.local.begin(), lv.local.end(), 0.0);
      const octree_node& p = tt.nodes()[a.parent];
      const std::array<double, 3> t{a.centre[0] - p.centre[0], a.centre[1] - p.centre[1],
                                    a.centre[2] - p.centre[2]};
      l2l(tab, t, parent_local, lv.local.data(), sc.mono.data());
    }
    interact(a, cand, sc, lv);
    if (!lv.m2l.empty()) {
      if (!has_local) std::fill(lv.local.begin(), lv.local.end(), 0.0);
      apply_m2l(a, lv.m2l, lv.local.data(), sc);
      has_local = true;
    }
    if (a.leaf()) {
      evaluate_leaf(a, lv.near, lv.local.data(), has_local, sc);
      return;
    }
    // lv.next and lv.local stay valid: the children use deeper levels
    for (unsigned c = 0; c < a.children; ++c)
      descend(a.first_child + c, lv.next, has_local ? lv.local.data() : nullptr, depth + 1, sc);
  }
};

/// Treecode evaluation of src on tgt (see induce_tree): builds the trees, packs the sources in
/// Morton order, runs the upward pass (P2M at the leaves, M2M by depth), the top of the descent
/// serially down to a frontier of subtrees (independent of the thread count) and the subtrees
/// in parallel (dynamic schedule), each by one thread in a fixed order.
template <bool Grad, bool Sym, simd_tuning Tn, class S, class A>
void induce_tree_run(const source_view<S>& src, const target_view<S>& tgt, induced_view<A> out,
                     bool self, int threads, const tree_settings& set, tree_buffers<S>& buf,
                     const tree_kernel_hooks<Grad, Sym, Tn, S, A>& kernel) {
  using clock = std::chrono::steady_clock;
  auto since = [](clock::time_point t) {
    return std::chrono::duration<double>(clock::now() - t).count();
  };
  const auto t_build = clock::now();
  tree_stats& stats = buf.stats;
  stats = tree_stats{};
  const far_tables& tab = buf.tables_for(set.order);
  octree_params op;
  op.leaf_size = set.leaf_size;
  op.branching = 2;
  buf.sources.build(src.x, src.y, src.z, src.sigma, src.n, op, threads);
  if (!self)
    buf.targets.build(tgt.x, tgt.y, tgt.z, Sym ? tgt.sigma : static_cast<const S*>(nullptr), tgt.n,
                      op, threads);
  const octree& st = buf.sources;
  const octree& tt = self ? buf.sources : buf.targets;
  buf.pack.assign(src, st.permutation().data(), threads);
  kernel.precompute(buf.pack);
  const S *tx = buf.pack.x, *ty = buf.pack.y, *tz = buf.pack.z, *ts2 = buf.pack.s2;
  if (!self) {
    const std::size_t m = tgt.n;
    buf.tx.resize(m);
    buf.ty.resize(m);
    buf.tz.resize(m);
    buf.ts2.resize(Sym ? m : 0);
    const auto& tp = tt.permutation();
    for (std::size_t i = 0; i < m; ++i) {
      buf.tx[i] = tgt.x[tp[i]];
      buf.ty[i] = tgt.y[tp[i]];
      buf.tz[i] = tgt.z[tp[i]];
      if constexpr (Sym) buf.ts2[i] = tgt.sigma[tp[i]] * tgt.sigma[tp[i]];
    }
    tx = buf.tx.data();
    ty = buf.ty.data();
    tz = buf.tz.data();
    ts2 = Sym ? buf.ts2.data() : nullptr;
  }

  stats.build_s = since(t_build);
  const auto t_up = clock::now();
  // upward pass: P2M at the leaves, M2M to the parents, then the moments scaled for the M2L (in
  // S). Subtrees of at most `sub` points are done in parallel, each by one thread in post-order
  // (one parallel loop, no barrier per level), the nodes above them serially.
  const auto& sn = st.nodes();
  const std::size_t nm3 = 3 * tab.n_moments;
  buf.moments.assign(sn.size() * nm3, 0.0);
  const std::size_t nr3 = 3 * tab.n_rmoments;
  buf.moments_m2l.resize(sn.size() * nr3);
  {
    const source_pack<S>& pk = buf.pack;
    auto finish = [&](std::uint32_t q) {
      scale_moments(tab, buf.moments.data() + std::size_t(q) * nm3,
                    buf.moments_m2l.data() + std::size_t(q) * nr3);
    };
    auto from_children = [&](std::uint32_t q, double* mono) {
      const octree_node& c = sn[q];
      for (unsigned k = 0; k < c.children; ++k) {
        const std::uint32_t ch = c.first_child + k;
        const std::array<double, 3> t{sn[ch].centre[0] - c.centre[0],
                                      sn[ch].centre[1] - c.centre[1],
                                      sn[ch].centre[2] - c.centre[2]};
        m2m(tab, t, buf.moments.data() + std::size_t(ch) * nm3,
            buf.moments.data() + std::size_t(q) * nm3, mono);
      }
    };
    // post-order over a subtree with an explicit stack: a node is pushed once to descend (its
    // children go above it) and handled when popped the second time (its children are done)
    auto subtree = [&](std::uint32_t root, double* mono,
                       std::vector<std::pair<std::uint32_t, bool>>& stack) {
      stack.assign(1, {root, false});
      while (!stack.empty()) {
        const auto [q, children_done] = stack.back();
        const octree_node& c = sn[q];
        if (c.leaf()) {
          stack.pop_back();
          p2m(tab, c.centre, pk.x, pk.y, pk.z, pk.ax, pk.ay, pk.az, c.begin, c.end,
              buf.moments.data() + std::size_t(q) * nm3, mono);
          finish(q);
        } else if (children_done) {
          stack.pop_back();
          from_children(q, mono);
          finish(q);
        } else {
          stack.back().second = true;
          for (unsigned k = c.children; k-- > 0;) stack.push_back({c.first_child + k, false});
        }
      }
    };
    // the subtrees and the nodes above them
    const std::size_t sub = std::max<std::size_t>(4096, src.n / 64);
    std::vector<std::uint32_t> roots, top;
    {
      std::vector<std::uint32_t> q{0};
      for (std::size_t i = 0; i < q.size(); ++i) {
        const octree_node& c = sn[q[i]];
        if (c.leaf() || c.size() <= sub) {
          roots.push_back(q[i]);
        } else {
          top.push_back(q[i]);
          for (unsigned k = 0; k < c.children; ++k) q.push_back(c.first_child + k);
        }
      }
    }
    const long long nr = static_cast<long long>(roots.size());
#if defined(_OPENMP)
#pragma omp parallel num_threads(threads) if (threads > 1 && nr > 1 && src.n >= 16384)
#endif
    {
      std::vector<double> mono(tab.n_locals);
      std::vector<std::pair<std::uint32_t, bool>> stack;
#if defined(_OPENMP)
#pragma omp for schedule(dynamic, 1)
#endif
      for (long long i = 0; i < nr; ++i) subtree(roots[std::size_t(i)], mono.data(), stack);
    }
    std::vector<double> mono(tab.n_locals);
    for (std::size_t i = top.size(); i-- > 0;) {  // breadth first, so children before parents
      from_children(top[i], mono.data());
      finish(top[i]);
    }
  }
  stats.upward_s = since(t_up);
  const auto t_down = clock::now();
  tree_evaluation<Grad, Sym, Tn, S, A> ev{kernel, set, buf, st,   tt,      tab, tx,
                                          ty,     tz,  ts2, self, threads, out, 0.0};
  if (buf.rho_kernel != kernel.name || buf.rho_tol != set.regularization_tolerance) {
    buf.rho_c = kernel.rho(set.regularization_tolerance);
    buf.rho_kernel = kernel.name;
    buf.rho_tol = set.regularization_tolerance;
  }
  ev.rho_c = buf.rho_c;
  // top of the descent, serial, down to subtrees of at most `frontier` targets
  const auto& tn = tt.nodes();
  const std::size_t frontier = std::max<std::size_t>(4 * set.leaf_size, tgt.n / 256);
  struct task {
    std::uint32_t node;
    std::uint32_t parent_local;  // index into top_locals, or -1
    std::vector<std::uint32_t> cand;
  };
  std::vector<task> queue, tasks;
  std::size_t m2l_count = 0;
  double near_pairs = 0, near_lane_pairs = 0;
  queue.push_back({0, std::uint32_t(-1), {0}});
  const std::size_t nl3 = 3 * tab.n_locals;
  buf.top_locals.clear();
  descent_scratch<S> top(tab, 0);
  for (std::size_t qi = 0; qi < queue.size(); ++qi) {
    const octree_node& a = tn[queue[qi].node];
    if (a.leaf() || a.size() <= frontier) {
      tasks.push_back(std::move(queue[qi]));
      continue;
    }
    auto& lv = top.levels[0];
    std::fill(lv.local.begin(), lv.local.end(), 0.0);
    bool has_local = queue[qi].parent_local != std::uint32_t(-1);
    if (has_local) {
      const octree_node& p = tn[a.parent];
      const std::array<double, 3> t{a.centre[0] - p.centre[0], a.centre[1] - p.centre[1],
                                    a.centre[2] - p.centre[2]};
      l2l(tab, t, buf.top_locals.data() + std::size_t(queue[qi].parent_local) * nl3,
          lv.local.data(), top.mono.data());
    }
    ev.interact(a, queue[qi].cand, top, lv);
    if (!lv.m2l.empty()) {
      ev.apply_m2l(a, lv.m2l, lv.local.data(), top);
      has_local = true;
    }
    std::uint32_t li = std::uint32_t(-1);
    if (has_local) {
      li = std::uint32_t(buf.top_locals.size() / nl3);
      buf.top_locals.insert(buf.top_locals.end(), lv.local.begin(), lv.local.end());
    }
    for (unsigned c = 0; c < a.children; ++c) queue.push_back({a.first_child + c, li, lv.next});
  }
  // the subtrees, in parallel
  const long long nt = static_cast<long long>(tasks.size());
  const std::size_t depth = std::size_t(tt.depth()) + 1;
#if defined(_OPENMP)
#pragma omp parallel num_threads(threads) if (threads > 1 && nt > 1)
#endif
  {
    descent_scratch<S> sc(tab, depth);
#if defined(_OPENMP)
#pragma omp for schedule(dynamic, 1)
#endif
    for (long long k = 0; k < nt; ++k) {
      const task& t = tasks[std::size_t(k)];
      const double* pl = t.parent_local == std::uint32_t(-1)
                             ? nullptr
                             : buf.top_locals.data() + std::size_t(t.parent_local) * nl3;
      ev.descend(t.node, t.cand, pl, 0, sc);
    }
#if defined(_OPENMP)
#pragma omp critical(azimuth_tree_stats)
#endif
    {
      m2l_count += sc.m2l_count;
      near_pairs += sc.near_pairs;
      near_lane_pairs += sc.near_lane_pairs;
    }
  }
  stats.m2l = m2l_count + top.m2l_count;
  stats.near_pairs = near_pairs;
  stats.near_lane_pairs = near_lane_pairs + top.near_lane_pairs;
  stats.descent_s = since(t_down);
  stats.source_nodes = st.nodes().size();
  stats.target_nodes = tt.nodes().size();
  stats.source_leaves = st.leaves().size();
  stats.target_leaves = tt.leaves().size();
}

/// Treecode evaluation of src on tgt with Kernel (see induce_tree): induce_tree_run with the
/// kernel's hooks.
template <class Kernel, bool Grad, bool Sym, simd_tuning Tn, class S, class A>
void induce_tree_impl(const source_view<S>& src, const target_view<S>& tgt, induced_view<A> out,
                      bool self, int threads, const tree_settings& set, tree_buffers<S>& buf) {
  static constexpr tree_kernel_hooks<Grad, Sym, Tn, S, A> hooks{
      Kernel::name, &precompute_pack<Kernel, S>, &far_field_rho<Kernel>,
      &near_leaf<Kernel, Grad, Sym, Tn, S, A>};
  induce_tree_run(src, tgt, out, self, threads, set, buf, hooks);
}

}  // namespace detail
}  // namespace AZIMUTH_VPM_ISA
}  // namespace azimuth::vpm

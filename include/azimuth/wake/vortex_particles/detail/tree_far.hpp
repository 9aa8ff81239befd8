// Far field of the treecode: P2M, M2M, M2L (SIMD over source cells), L2L and L2P operators.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <type_traits>
#include <vector>

#include "azimuth/wake/vortex_particles/detail/expansions.hpp"
#include "azimuth/wake/vortex_particles/detail/simd_isa.hpp"

namespace azimuth::vpm {
inline namespace AZIMUTH_VPM_ISA {
namespace detail {

/// The expansion tables rearranged for the operators: the M2L terms grouped by local index n
/// (a row of (k, m, coef) per n, so the three local accumulators of n stay in registers), the
/// derivative recurrence as branch-free lists, and the L2P tables of the velocity series.
///
/// Far field of a source cell B at x = c_A + z (singular kernel, exact identity):
///   u(x) = 1/(4 pi) curl Psi,  Psi(x) = sum_j alpha_j / |x - x_j|,
///   Psi_c(c_A + z) = sum_n L_{c,n} z^n   (L from M2L and L2L, |n| <= q),
///   u_a(c_A + z)   = sum_{|n| <= q-1} U_{a,n} z^n,  U_{a,n} = 1/(4 pi) eps_abc (n_b + 1)
///   L_{c,n+e_b}, du_a/dx_m      = sum_{|n| <= q-2} (n_m + 1) U_{a,n+e_m} z^n.
struct far_tables : expansion_tables {
  /// The M2L runs on the harmonic (reduced) index sets. 1/r is harmonic away from 0, so its
  /// derivatives satisfy D_{m+2e_x} + D_{m+2e_y} + D_{m+2e_z} = 0 for every m, and:
  ///  - a moment M'_k with k_z >= 2 acts exactly like -M'_k on k - 2e_z + 2e_x and on
  ///    k - 2e_z + 2e_y (same degree): folded down (scale_moments), only the 2|k| + 1 moments
  ///    of each degree with k_z <= 1 remain (49 instead of 84 at p = 6);
  ///  - the local coefficients T_n = n! L_n (derivatives of Psi at c_A) with n_z >= 2 follow
  ///    from T_n = -T_{n-2e_z+2e_x} - T_{n-2e_z+2e_y} (m2l_simd::reduce), so the contraction
  ///    forms only the rows n_z <= 1;
  ///  - those rows need the derivatives D_m with m_z <= 2 only, a set closed under the
  ///    recurrence (109 of 165 at p = 6).
  /// The result equals the full contraction in exact arithmetic (1239 instead of 2730 terms at
  /// p = 6, the gathers 1.7x fewer).
  ///
  /// Rows of the M2L contraction in blocks of G = 4 consecutive reduced local indices n (graded
  /// order, |n| >= 1, n_z <= 1; the last block padded with dummy rows n_locals): for block g,
  /// rows n = row[G g .. G g + G - 1], reduced moments j < kcount[g] (the range of its first,
  /// lowest-degree row), and the derivative slot of n + k(j) at dslot[doff[g] + G j + r]
  /// (n_locals: the zero slot, also for the k beyond a row's own range |n| + |k| <= q).
  static constexpr std::size_t G = 4;
  std::vector<std::uint16_t> row, kcount;
  std::vector<std::uint32_t> doff;
  std::vector<std::uint16_t> dslot;
  std::size_t n_rmoments = 0;          ///< reduced moments: |k| <= p, k_z <= 1, (p + 1)^2
  std::vector<std::uint16_t> rmoment;  ///< slot of each reduced moment (graded order)
  /// Fold of the moments onto the reduced set, in order (k_z descending): for each entry
  /// (k, a, b), M'_a -= M'_k and M'_b -= M'_k.
  std::vector<std::array<std::uint16_t, 3>> fold;
  /// Recovery of the local coefficients, in order (n_z ascending): T_n = -T_a - T_b.
  std::vector<std::array<std::uint16_t, 3>> recover;
  std::vector<std::uint16_t> rrow;  ///< the rows n_z <= 1, |n| >= 1 (unpadded)
  std::vector<std::uint16_t> dset;  ///< derivative slots m_z <= 2, |m| >= 1 (graded order)
  /// Recurrence of the derivatives D_m = D^m (1/r)(d):
  ///   |m| r^2 D_m = -(2|m| - 1) sum_a m_a d_a D_{m-e_a} - (|m| - 1) sum_a m_a (m_a - 1) D_{m-2e_a}
  /// as c1[3 i + a] D[i1[3 i + a]] d_a + c2[3 i + a] D[i2[3 i + a]] (0 coefficients point at 0).
  std::vector<double> c1, c2;
  std::vector<std::uint16_t> i1, i2;
  std::vector<double> inv_factorial;  ///< 1 / n! per slot
  std::vector<double> moment_scale;   ///< (-1)^|k| / k! per moment slot
  std::size_t n_velocity = 0;         ///< coefficient_count(q - 1): terms of the velocity series
  std::size_t n_gradient = 0;         ///< coefficient_count(q - 2): terms of the gradient series
  std::size_t m2l_terms = 0;          ///< terms of the contraction (without padding)
  /// One-axis shifts of a local expansion (l2l): along axis a, out_m = sum over the terms
  /// k in [start[m], start[m + 1]) of coef[k] t_a^power[k] in_{in[k]}, coef = C(m_a + j, j),
  /// in = m + j e_a, power = j, j = 0 .. q - |m|.
  struct shift_table {
    std::vector<std::uint32_t> start;
    std::vector<std::uint16_t> in;
    std::vector<std::uint8_t> power;
    std::vector<double> coef;
  };
  std::array<shift_table, 3> axis_shift;

  explicit far_tables(int p = 4, int q = -1) : expansion_tables(p, q) {
    q = local_degree;
    for (std::size_t k = 0; k < n_moments; ++k)
      if (index[k][2] <= 1) rmoment.push_back(std::uint16_t(k));
    n_rmoments = rmoment.size();
    for (int kz = p; kz >= 2; --kz)
      for (std::size_t k = 0; k < n_moments; ++k)
        if (index[k][2] == kz) {
          const auto& v = index[k];
          fold.push_back({std::uint16_t(k), std::uint16_t(slot_of(v[0] + 2, v[1], v[2] - 2)),
                          std::uint16_t(slot_of(v[0], v[1] + 2, v[2] - 2))});
        }
    for (int nz = 2; nz <= q; ++nz)
      for (std::size_t n = 0; n < n_locals; ++n)
        if (index[n][2] == nz) {
          const auto& v = index[n];
          recover.push_back({std::uint16_t(n), std::uint16_t(slot_of(v[0] + 2, v[1], v[2] - 2)),
                             std::uint16_t(slot_of(v[0], v[1] + 2, v[2] - 2))});
        }
    for (std::size_t n = 1; n < n_locals; ++n) {
      if (index[n][2] <= 1) rrow.push_back(std::uint16_t(n));
      if (index[n][2] <= 2) dset.push_back(std::uint16_t(n));
    }
    // reduced moments of degree <= d: the first (d + 1)^2 of rmoment
    auto rcount = [](int d) { return std::size_t(d + 1) * std::size_t(d + 1); };
    for (std::size_t g0 = 0; g0 < rrow.size(); g0 += G) {
      const int dn = degree[rrow[g0]];
      const std::size_t kc = rcount(std::min(p, q - dn));
      doff.push_back(std::uint32_t(dslot.size()));
      kcount.push_back(std::uint16_t(kc));
      for (std::size_t r = 0; r < G; ++r)
        row.push_back(std::uint16_t(g0 + r < rrow.size() ? rrow[g0 + r] : n_locals));
      for (std::size_t j = 0; j < kc; ++j)
        for (std::size_t r = 0; r < G; ++r) {
          std::size_t m = n_locals;
          const std::size_t k = rmoment[j];
          if (g0 + r < rrow.size() && degree[rrow[g0 + r]] + degree[k] <= q) {
            const auto& nn = index[rrow[g0 + r]];
            const auto& kk = index[k];
            m = slot_of(nn[0] + kk[0], nn[1] + kk[1], nn[2] + kk[2]);
            ++m2l_terms;
          }
          dslot.push_back(std::uint16_t(m));
        }
    }
    c1.assign(3 * n_locals, 0.0);
    c2.assign(3 * n_locals, 0.0);
    i1.assign(3 * n_locals, 0);
    i2.assign(3 * n_locals, 0);
    inv_factorial.assign(n_locals, 1.0);
    for (std::size_t i = 0; i < n_locals; ++i) {
      double f = 1;
      for (int a = 0; a < 3; ++a)
        for (int k = 2; k <= index[i][std::size_t(a)]; ++k) f *= k;
      inv_factorial[i] = 1.0 / f;
      if (i == 0) continue;
      const double m = degree[i];
      for (std::size_t a = 0; a < 3; ++a) {
        const double ma = index[i][a];
        if (down[i][a] >= 0) {
          c1[3 * i + a] = (2.0 * m - 1.0) * ma / m;
          i1[3 * i + a] = std::uint16_t(down[i][a]);
        }
        if (down2[i][a] >= 0) {
          c2[3 * i + a] = (m - 1.0) * ma * (ma - 1.0) / m;
          i2[3 * i + a] = std::uint16_t(down2[i][a]);
        }
      }
    }
    moment_scale.assign(n_moments, 0.0);
    for (std::size_t k = 0; k < n_moments; ++k)
      moment_scale[k] = (degree[k] % 2 ? -1.0 : 1.0) * inv_factorial[k];
    n_velocity = coefficient_count(q - 1);
    n_gradient = coefficient_count(q - 2);
    for (std::size_t a = 0; a < 3; ++a) {
      shift_table& sh = axis_shift[a];
      for (std::size_t m = 0; m < n_locals; ++m) {
        sh.start.push_back(std::uint32_t(sh.in.size()));
        double c = 1;
        int n = int(m);
        for (int j = 0; n >= 0; ++j, n = up[std::size_t(n)][a]) {
          if (j > 0) c = c * double(index[m][a] + j) / double(j);
          sh.in.push_back(std::uint16_t(n));
          sh.power.push_back(std::uint8_t(j));
          sh.coef.push_back(c);
        }
      }
      sh.start.push_back(std::uint32_t(sh.in.size()));
    }
  }

 private:
  std::size_t slot_of(int a, int b, int c) const {
    // graded order: the slots of degree d start at coefficient_count(d - 1), then a descending,
    // then b descending
    const int d = a + b + c;
    std::size_t s = coefficient_count(d - 1);
    for (int aa = d; aa > a; --aa) s += std::size_t(d - aa + 1);
    s += std::size_t(d - a - b);
    return s;
  }
};

/// Moments M_{c,k} = sum_j alpha_{j,c} (x_j - centre)^k, |k| <= p, of the points [b, e) of
/// the SoA arrays, added into m[c * n_moments + k]. mono: scratch of n_moments doubles.
template <class S>
void p2m(const far_tables& t, const std::array<double, 3>& centre, const S* x, const S* y,
         const S* z, const S* ax, const S* ay, const S* az, std::size_t b, std::size_t e, double* m,
         double* mono) noexcept {
  const std::size_t nm = t.n_moments;
  for (std::size_t j = b; j < e; ++j) {
    const double y3[3] = {double(x[j]) - centre[0], double(y[j]) - centre[1],
                          double(z[j]) - centre[2]};
    t.monomials(y3, t.order, mono);
    const double a0 = double(ax[j]), a1 = double(ay[j]), a2 = double(az[j]);
    for (std::size_t k = 0; k < nm; ++k) {
      m[k] += a0 * mono[k];
      m[nm + k] += a1 * mono[k];
      m[2 * nm + k] += a2 * mono[k];
    }
  }
}

/// Adds the moments mc of a child about its centre, shifted to the parent's centre (shift
/// t = c_child - c_parent), into mp: M_k += C(k, l) t^(k - l) M'_l. mono: n_moments scratch.
inline void m2m(const far_tables& t, const std::array<double, 3>& shift, const double* mc,
                double* mp, double* mono) noexcept {
  const double s3[3] = {shift[0], shift[1], shift[2]};
  t.monomials(s3, t.order, mono);
  const std::size_t nm = t.n_moments;
  for (const auto& e : t.m2m) {
    const double w = e.coef * mono[e.s];
    mp[e.out] += w * mc[e.in];
    mp[nm + e.out] += w * mc[nm + e.in];
    mp[2 * nm + e.out] += w * mc[2 * nm + e.in];
  }
}

/// Scratch doubles that l2l needs: two intermediate expansions.
inline std::size_t l2l_scratch_size(const far_tables& t) noexcept {
  return 6 * t.n_locals;
}

/// L2L: the local expansion lp of the parent, re-centred at the child (shift t = c_child -
/// c_parent), added into lc: L'_m += sum_{n >= m} C(n, m) t^(n - m) L_n (|n| <= q). The shift
/// factorizes into three one-axis shifts, L'_m = sum_j C(m_a + j, j) t_a^j L_{m + j e_a}, done
/// in turn along x, y, z (far_tables::axis_shift; the truncation |n| <= q is the same: the
/// composition is the full shift term by term): 495 terms per axis at q = 8 against 3003 for
/// the direct shift. scratch: l2l_scratch_size(t) doubles.
inline void l2l(const far_tables& t, const std::array<double, 3>& shift, const double* lp,
                double* lc, double* scratch) noexcept {
  const std::size_t nl = t.n_locals;
  const int q = t.local_degree;
  const double* in = lp;
  for (std::size_t a = 0; a < 3; ++a) {
    double pw[16];
    pw[0] = 1.0;
    for (int j = 1; j <= q; ++j) pw[j] = pw[j - 1] * shift[a];
    const bool last = a == 2;
    double* out = last ? lc : scratch + (a % 2) * 3 * nl;
    const auto& sh = t.axis_shift[a];
    for (std::size_t m = 0; m < nl; ++m) {
      double s0 = 0, s1 = 0, s2 = 0;
      for (std::uint32_t k = sh.start[m]; k < sh.start[m + 1]; ++k) {
        const double w = sh.coef[k] * pw[sh.power[k]];
        const std::size_t n = sh.in[k];
        s0 += w * in[n];
        s1 += w * in[nl + n];
        s2 += w * in[2 * nl + n];
      }
      if (last) {
        out[m] += s0;
        out[nl + m] += s1;
        out[2 * nl + m] += s2;
      } else {
        out[m] = s0;
        out[nl + m] = s1;
        out[2 * nl + m] = s2;
      }
    }
    in = out;
  }
}

/// Moments for the M2L (after the upward pass): M'_{c,k} = (-1)^|k| M_{c,k} / k!, so that
/// n! L_{c,n} = sum_k M'_{c,k} D_{n+k} with the true derivatives D of 1/r, folded onto the
/// reduced set (far_tables: k_z <= 1) and stored in scalar F as out[c * n_rmoments + j].
template <class F>
void scale_moments(const far_tables& t, const double* m, F* out) noexcept {
  const std::size_t nm = t.n_moments, nr = t.n_rmoments;
  double w[coefficient_count(10)];
  for (std::size_t c = 0; c < 3; ++c) {
    for (std::size_t k = 0; k < nm; ++k) w[k] = m[c * nm + k] * t.moment_scale[k];
    for (const auto& f : t.fold) {
      w[f[1]] -= w[f[0]];
      w[f[2]] -= w[f[0]];
    }
    for (std::size_t j = 0; j < nr; ++j) out[c * nr + j] = F(w[t.rmoment[j]]);
  }
}

/// Gathers src[idx[l]] into lane l. xsimd 8.1's batch::gather misses its own AVX2 / AVX-512
/// float and double overloads (it names two template arguments where they take one) and falls
/// back to 16 scalar inserts with blends, 8 % of the whole tree evaluation at p = 6; this calls
/// the gather instructions directly where they exist.
template <class F, class IB>
AZIMUTH_VPM_INLINE xsimd::batch<F> gather_lanes(const F* src, const IB& idx) noexcept {
  using batch = xsimd::batch<F>;
#if defined(__AVX512F__)
  if constexpr (std::is_same_v<F, float> && batch::size == 16)
    return batch(_mm512_i32gather_ps(idx, src, 4));
  if constexpr (std::is_same_v<F, double> && batch::size == 8)
    return batch(_mm512_i64gather_pd(idx, src, 8));
#endif
#if defined(__AVX2__)
  if constexpr (std::is_same_v<F, float> && batch::size == 8)
    return batch(_mm256_i32gather_ps(src, idx, 4));
  if constexpr (std::is_same_v<F, double> && batch::size == 4)
    return batch(_mm256_i64gather_pd(src, idx, 8));
#endif
  return batch::gather(src, idx);
}

/// M2L of up to W source cells onto one target cell, in scalar F (float: 16 lanes with AVX-512,
/// double: 8), one source cell per lane, on the reduced index sets of far_tables. Lengths are
/// scaled by the target cell's length l (begin(l)): with d' = d / l and the scaled moments
/// M''_k = M'_k l^-|k|,
///   n! L_n l^(|n| + 1) = sum_k M''_k D_{n+k}(d'),
/// a sum of terms of order one whatever the cell size, so float neither overflows nor underflows
/// for any reasonable tree. The accumulators acc (3 (n_locals + 1) batches, component-major,
/// the last row a dummy for padded rows; only the rows n_z <= 1 are used) hold the left side;
/// reduce() adds the lanes, recovers the rows n_z >= 2 and adds them, times l^-(|n| + 1) / n!,
/// into a double local expansion. d[lane]: c_A - c_B (non-zero); moments[lane]: the cell's
/// reduced scaled moments (scale_moments, 3 n_rmoments values of F); unused lanes get
/// d' = (1, 0, 0) and zero moments.
template <class F>
struct m2l_simd {
  using batch = xsimd::batch<F>;
  using ibatch =
      xsimd::batch<std::conditional_t<std::is_same_v<F, float>, std::int32_t, std::int64_t>>;
  using index_t = typename ibatch::value_type;
  static constexpr std::size_t W = batch::size;
  const far_tables* t = nullptr;
  std::vector<batch, xsimd::aligned_allocator<batch>> acc, dv, mg;
  std::vector<F> kscale;   // l^-|k| per reduced moment
  std::vector<double> tn;  // T_n l^(|n| + 1) of reduce, 3 n_locals
  std::vector<F> c1, c2;   // the recurrence coefficients of far_tables in F
  double length = 1;

  explicit m2l_simd(const far_tables& tables)
      : t(&tables),
        acc(3 * (tables.n_locals + 1), batch(F(0))),
        dv(tables.n_locals + 1, batch(F(0))),
        mg(3 * tables.n_rmoments),
        kscale(tables.n_rmoments, F(1)),
        tn(3 * tables.n_locals, 0.0),
        c1(tables.c1.begin(), tables.c1.end()),
        c2(tables.c2.begin(), tables.c2.end()) {}

  /// Prefetches the reduced moments of a cell (3 n_rmoments values of F) towards L1: the M2L
  /// of a batch reads 16 cells scattered over the moment array (34 MB at N = 2^20, p = 6), and
  /// the gathers stalled on them (a quarter of the M2L's time).
  void prefetch(const F* m) const noexcept {
    const std::size_t bytes = 3 * t->n_rmoments * sizeof(F);
    const char* p = reinterpret_cast<const char*>(m);
    for (std::size_t o = 0; o < bytes; o += 64) __builtin_prefetch(p + o);
    __builtin_prefetch(p + bytes - 1);
  }

  /// Starts the M2L of one target cell with length scale l > 0 (clears the accumulators).
  void begin(double l) noexcept {
    length = l;
    std::fill(acc.begin(), acc.end(), batch(F(0)));
    const double il = 1.0 / l;
    double pw[16];
    pw[0] = 1.0;
    for (std::size_t d = 1; d < 16; ++d) pw[d] = pw[d - 1] * il;
    for (std::size_t j = 0; j < kscale.size(); ++j) kscale[j] = F(pw[t->degree[t->rmoment[j]]]);
  }

  /// Adds the cells of one batch (count <= W lanes used); moments[l] points into the array that
  /// starts at base (offsets below 2^31 elements for float).
  void add(const std::array<double, 3>* d, const F* base, const F* const* moments,
           std::size_t count) noexcept {
    const far_tables& tb = *t;
    const std::size_t nl = tb.n_locals, nr = tb.n_rmoments, nl1 = nl + 1;
    alignas(64) F stage[4][W];
    alignas(64) index_t off[W];
    const double il = 1.0 / length;
    for (std::size_t l = 0; l < W; ++l) {
      const bool used = l < count;
      for (std::size_t a = 0; a < 3; ++a) stage[a][l] = used ? F(d[l][a] * il) : F(a == 0 ? 1 : 0);
      stage[3][l] = used ? F(1) : F(0);  // unused lanes read lane 0's moments, times 0
      off[l] = index_t((used ? moments[l] : moments[0]) - base);
    }
    const batch d0 = batch::load_aligned(stage[0]), d1 = batch::load_aligned(stage[1]),
                d2 = batch::load_aligned(stage[2]), used = batch::load_aligned(stage[3]);
    // gather the moments (lane l = cell l) and scale them by l^-|k|
    const ibatch ob = ibatch::load_aligned(off);
    for (std::size_t j = 0; j < nr; ++j) {
      const batch sk = used * batch(kscale[j]);
      for (std::size_t c = 0; c < 3; ++c) mg[c * nr + j] = gather_lanes(base + c * nr + j, ob) * sk;
    }
    // derivatives of 1/r at d' (recurrence of far_tables, per lane; the slots m_z <= 2)
    const batch r2 = xsimd::fma(d0, d0, xsimd::fma(d1, d1, d2 * d2));
    const batch ir2 = batch(F(1)) / r2;
    dv[0] = xsimd::sqrt(ir2);
    dv[nl] = batch(F(0));
    const F *f1 = c1.data(), *f2 = c2.data();
    const std::uint16_t *i1 = tb.i1.data(), *i2 = tb.i2.data();
    for (const std::uint16_t i : tb.dset) {
      const std::size_t j = 3 * std::size_t(i);
      batch s = batch(f1[j]) * d0 * dv[i1[j]];
      s = xsimd::fma(batch(f1[j + 1]) * d1, dv[i1[j + 1]], s);
      s = xsimd::fma(batch(f1[j + 2]) * d2, dv[i1[j + 2]], s);
      s = xsimd::fma(batch(f2[j]), dv[i2[j]], s);
      s = xsimd::fma(batch(f2[j + 1]), dv[i2[j + 1]], s);
      s = xsimd::fma(batch(f2[j + 2]), dv[i2[j + 2]], s);
      dv[i] = -s * ir2;
    }
    // contraction in blocks of G reduced rows: n! L_{c,n} += sum_k M'_{c,k} D_{n+k}
    constexpr std::size_t G = far_tables::G;
    const std::size_t ng = tb.kcount.size();
    for (std::size_t g = 0; g < ng; ++g) {
      const std::uint16_t* rw = tb.row.data() + G * g;
      const std::uint16_t* ds = tb.dslot.data() + tb.doff[g];
      batch a[G][3];
#pragma GCC unroll 4
      for (std::size_t r = 0; r < G; ++r)
#pragma GCC unroll 3
        for (std::size_t c = 0; c < 3; ++c) a[r][c] = acc[c * nl1 + rw[r]];
      const std::size_t kc = tb.kcount[g];
      for (std::size_t k = 0; k < kc; ++k) {
        const batch m0 = mg[k], m1 = mg[nr + k], m2 = mg[2 * nr + k];
#pragma GCC unroll 4
        for (std::size_t r = 0; r < G; ++r) {
          const batch dd = dv[ds[G * k + r]];
          a[r][0] = xsimd::fma(dd, m0, a[r][0]);
          a[r][1] = xsimd::fma(dd, m1, a[r][1]);
          a[r][2] = xsimd::fma(dd, m2, a[r][2]);
        }
      }
#pragma GCC unroll 4
      for (std::size_t r = 0; r < G; ++r)
#pragma GCC unroll 3
        for (std::size_t c = 0; c < 3; ++c) acc[c * nl1 + rw[r]] = a[r][c];
    }
  }

  /// Adds the lanes of the accumulators (the rows n_z <= 1), recovers the rows n_z >= 2 from
  /// T_n = -T_{n-2e_z+2e_x} - T_{n-2e_z+2e_y}, and adds all, times l^-(|n| + 1) / n!, into the
  /// local expansion l.
  void reduce(double* l) noexcept {
    const far_tables& tb = *t;
    const std::size_t nl = tb.n_locals;
    for (const std::uint16_t n : tb.rrow)
      for (std::size_t c = 0; c < 3; ++c) {
        alignas(64) F lanes[W];
        acc[c * (nl + 1) + n].store_aligned(lanes);
        double sum = 0;  // lanes added in double, in lane order
        for (std::size_t q = 0; q < W; ++q) sum += double(lanes[q]);
        tn[c * nl + n] = sum;
      }
    for (const auto& r : tb.recover)
      for (std::size_t c = 0; c < 3; ++c)
        tn[c * nl + r[0]] = -(tn[c * nl + r[1]] + tn[c * nl + r[2]]);
    const double il = 1.0 / length;
    double pw[16];
    pw[0] = il;
    for (std::size_t d = 1; d < 16; ++d) pw[d] = pw[d - 1] * il;
    for (std::size_t n = 1; n < nl; ++n) {
      const double f = pw[tb.degree[n]] * tb.inv_factorial[n];
      for (std::size_t c = 0; c < 3; ++c) l[c * nl + n] += tn[c * nl + n] * f;
    }
  }
};

/// Velocity and gradient series of a local expansion l (see far_tables): u[a * n_velocity + n]
/// and g[(3 a + m) * n_gradient + n] (du_a/dx_m), with the factor 1/(4 pi) included.
inline void velocity_series(const far_tables& t, const double* l, double* u, double* g) noexcept {
  const std::size_t nl = t.n_locals, nv = t.n_velocity, ng = t.n_gradient;
  const double k = 1.0 / (4.0 * std::numbers::pi);
  for (std::size_t n = 0; n < nv; ++n) {
    double dpsi[3][3];  // dpsi[c][b] = coefficient of z^n in d Psi_c / d x_b
    for (std::size_t b = 0; b < 3; ++b) {
      const int up = t.up[n][b];
      const double f = double(t.index[n][b]) + 1.0;
      for (std::size_t c = 0; c < 3; ++c) dpsi[c][b] = f * l[c * nl + std::size_t(up)];
    }
    u[n] = k * (dpsi[2][1] - dpsi[1][2]);
    u[nv + n] = k * (dpsi[0][2] - dpsi[2][0]);
    u[2 * nv + n] = k * (dpsi[1][0] - dpsi[0][1]);
  }
  for (std::size_t a = 0; a < 3; ++a)
    for (std::size_t m = 0; m < 3; ++m)
      for (std::size_t n = 0; n < ng; ++n) {
        const int up = t.up[n][m];
        g[(3 * a + m) * ng + n] = (double(t.index[n][m]) + 1.0) * u[a * nv + std::size_t(up)];
      }
}

/// Evaluates the velocity series (and, if grad, the gradient series) at W points z (offsets from
/// the expansion centre), one per lane: out[0..2] velocity, out[3 + 3 a + m] = du_a/dx_m.
inline void l2p_simd(const far_tables& t, const double* u, const double* g,
                     const xsimd::batch<double> z[3], bool grad, xsimd::batch<double>* out,
                     xsimd::batch<double>* mono) noexcept {
  using batch = xsimd::batch<double>;
  const std::size_t nv = t.n_velocity, ng = t.n_gradient;
  mono[0] = batch(1.0);
  for (std::size_t i = 1; i < nv; ++i) {
    const int e = t.index[i][0] ? 0 : (t.index[i][1] ? 1 : 2);
    mono[i] = mono[std::size_t(t.down[i][std::size_t(e)])] * z[e];
  }
  for (std::size_t a = 0; a < 3; ++a) {
    batch s(0.0);
    for (std::size_t n = 0; n < nv; ++n) s = xsimd::fma(batch(u[a * nv + n]), mono[n], s);
    out[a] = s;
  }
  if (!grad) return;
  for (std::size_t q = 0; q < 9; ++q) {
    batch s(0.0);
    for (std::size_t n = 0; n < ng; ++n) s = xsimd::fma(batch(g[q * ng + n]), mono[n], s);
    out[3 + q] = s;
  }
}

}  // namespace detail
}  // namespace AZIMUTH_VPM_ISA
}  // namespace azimuth::vpm

// The treecode's far-field operators against independent scalar references: the M2L on the
// harmonic (reduced) index sets against the full Cartesian contraction of expansion_tables, and
// the L2L by one-axis shifts against the full shift table, for several orders.
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "azimuth/wake/vortex_particles/treecode.hpp"

using namespace azimuth::vpm;
using namespace azimuth::vpm::detail;

namespace {

/// A cluster of points about a centre (offsets in [-h, h]^3) with strengths in [-1, 1]^3.
struct cluster {
  std::vector<double> x, y, z, ax, ay, az;
  std::array<double, 3> centre{};
  cluster(std::size_t n, const std::array<double, 3>& c, double h, std::mt19937_64& g)
      : x(n), y(n), z(n), ax(n), ay(n), az(n), centre(c) {
    std::uniform_real_distribution<double> u(-1, 1);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = c[0] + h * u(g);
      y[i] = c[1] + h * u(g);
      z[i] = c[2] + h * u(g);
      ax[i] = u(g);
      ay[i] = u(g);
      az[i] = u(g);
    }
  }
  std::vector<double> moments(const far_tables& t) const {
    std::vector<double> m(3 * t.n_moments, 0.0), mono(t.n_moments);
    p2m(t, centre, x.data(), y.data(), z.data(), ax.data(), ay.data(), az.data(), 0, x.size(),
        m.data(), mono.data());
    return m;
  }
};

/// Full Cartesian M2L (expansion_tables): L_{c,n} += sum_k (-1)^|k| C(n+k, n) M_{c,k} b_{n+k}
/// with the Taylor coefficients b of 1/r at d, every n with |n| >= 1.
void m2l_reference(const far_tables& t, const std::array<double, 3>& d,
                   const std::vector<double>& m, std::vector<double>& l) {
  std::vector<double> b(t.n_locals);
  const double dd[3] = {d[0], d[1], d[2]};
  t.derivatives(dd, b.data());
  for (const auto& e : t.m2l)
    for (std::size_t c = 0; c < 3; ++c)
      l[c * t.n_locals + e.n] += e.coef * m[c * t.n_moments + e.k] * b[e.m];
}

/// The M2L of `cells` source clusters onto a target centre, through m2l_simd<F> in batches of
/// its width, against the sum of the references: max |difference| / max |reference|.
template <class F>
double m2l_error(int order, std::size_t cells, unsigned seed) {
  const far_tables t(order);
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::array<double, 3> ca{0.3, -0.2, 0.1};
  std::vector<cluster> src;
  std::vector<F> packed(cells * 3 * t.n_rmoments);
  std::vector<double> ref(3 * t.n_locals, 0.0);
  std::vector<std::array<double, 3>> dvec(cells);
  double dmin = 1e300;
  for (std::size_t i = 0; i < cells; ++i) {
    // source cells of half-width 0.5 at distances 3 .. 6 in random directions
    std::array<double, 3> dir{u(g), u(g), u(g)};
    const double nd = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    const double r = 3.0 + 3.0 * (0.5 + 0.5 * u(g));
    std::array<double, 3> cb{};
    for (std::size_t k = 0; k < 3; ++k) cb[k] = ca[k] - r * dir[k] / nd;
    src.emplace_back(12, cb, 0.5, g);
    const std::vector<double> m = src.back().moments(t);
    scale_moments(t, m.data(), packed.data() + i * 3 * t.n_rmoments);
    for (std::size_t k = 0; k < 3; ++k) dvec[i][k] = ca[k] - cb[k];
    dmin = std::min(dmin, r);
    m2l_reference(t, dvec[i], m, ref);
  }
  m2l_simd<F> op(t);
  op.begin(dmin);
  constexpr std::size_t W = m2l_simd<F>::W;
  std::vector<const F*> ptr(W);
  for (std::size_t i = 0; i < cells; i += W) {
    const std::size_t cnt = std::min(W, cells - i);
    for (std::size_t l = 0; l < cnt; ++l) ptr[l] = packed.data() + (i + l) * 3 * t.n_rmoments;
    op.add(dvec.data() + i, packed.data(), ptr.data(), cnt);
  }
  std::vector<double> local(3 * t.n_locals, 0.0);
  op.reduce(local.data());
  double err = 0, scale = 0;
  for (std::size_t i = 0; i < local.size(); ++i) {
    err = std::max(err, std::abs(local[i] - ref[i]));
    scale = std::max(scale, std::abs(ref[i]));
  }
  return err / scale;
}

}  // namespace

TEST_CASE("reduced-set M2L equals the full Cartesian contraction", "[tree][operators]") {
  for (const int p : {2, 3, 4, 6, 8, 10}) {
    INFO("order " << p);
    // one cell (one lane used), one full batch, a batch and a remainder
    for (const std::size_t cells : {std::size_t(1), std::size_t(8), std::size_t(21)}) {
      INFO("cells " << cells);
      CHECK(m2l_error<double>(p, cells, 7u + unsigned(p)) < 1e-12);
      CHECK(m2l_error<float>(p, cells, 7u + unsigned(p)) < 2e-5);
    }
  }
}

TEST_CASE("reduced-set tables: sizes and the harmonic identity", "[tree][operators]") {
  for (const int p : {2, 6, 10}) {
    const far_tables t(p);
    CHECK(t.n_rmoments == std::size_t(p + 1) * std::size_t(p + 1));
    // the derivative slots m_z <= 2 are closed under the recurrence
    for (const std::uint16_t i : t.dset)
      for (std::size_t a = 0; a < 3; ++a) {
        if (t.c1[3 * i + a] != 0) CHECK(t.index[t.i1[3 * i + a]][2] <= 2);
        if (t.c2[3 * i + a] != 0) CHECK(t.index[t.i2[3 * i + a]][2] <= 2);
      }
    // Taylor coefficients b of 1/r: with T = m! b, T_{m+2x} + T_{m+2y} + T_{m+2z} = 0
    std::vector<double> b(t.n_locals);
    const double d[3] = {1.3, -0.4, 0.7};
    t.derivatives(d, b.data());
    for (const auto& r : t.recover) {
      const double tn = b[r[0]] / t.inv_factorial[r[0]];
      const double ta = b[r[1]] / t.inv_factorial[r[1]], tb = b[r[2]] / t.inv_factorial[r[2]];
      CHECK(std::abs(tn + ta + tb) <= 1e-11 * std::max({std::abs(tn), std::abs(ta), 1.0}));
    }
  }
}

TEST_CASE("L2L by one-axis shifts equals the full shift", "[tree][operators]") {
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (const int p : {2, 4, 6, 10}) {
    INFO("order " << p);
    const far_tables t(p);
    const std::size_t nl = t.n_locals;
    std::vector<double> lp(3 * nl), lc(3 * nl, 0.5), ref(3 * nl, 0.5), scratch(l2l_scratch_size(t)),
        mono(nl);
    for (auto& v : lp) v = u(g);
    const std::array<double, 3> s{0.3 * u(g), 0.3 * u(g), 0.3 * u(g)};
    l2l(t, s, lp.data(), lc.data(), scratch.data());
    const double s3[3] = {s[0], s[1], s[2]};
    t.monomials(s3, t.local_degree, mono.data());
    for (const auto& e : t.l2l)
      for (std::size_t c = 0; c < 3; ++c)
        ref[c * nl + e.out] += e.coef * mono[e.s] * lp[c * nl + e.in];
    for (std::size_t i = 0; i < 3 * nl; ++i) CHECK(lc[i] == Approx(ref[i]).margin(1e-13));
  }
}

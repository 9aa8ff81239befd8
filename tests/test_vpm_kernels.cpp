// Tests of the vortex particle induction kernels: SIMD vs scalar reference, closed forms, FD.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <random>
#include <vector>

#include "azimuth/wake/vortex_particles/induction_reference.hpp"
#include "azimuth/wake/vortex_particles/induction_simd.hpp"

// The header's kernels, compiled in this unit (the test does not link azimuth::compiled: the
// precompiled variants are tested by test_vpm_dispatch). Kernels under test: the AVX2 / AVX-512
// builds of this file (AZIMUTH_TEST_ISA_VARIANT) take the default kernel and the Gaussian (xsimd
// exp/erf) only, to keep compile time down; the baseline build takes all four. The AVX2 / AVX-512
// builds run through tests/isa_gate.cpp, which reports them as skipped (ctest) on a CPU without
// the instruction set.
#if defined(AZIMUTH_TEST_ISA_VARIANT)
#define AZIMUTH_TEST_KERNELS winckelmans_leonard, gaussian
#else
#define AZIMUTH_TEST_KERNELS singular, rosenhead_moore, winckelmans_leonard, gaussian
#endif

namespace {

using namespace azimuth::vpm;

/// A random particle set in [-1, 1]^3: strengths in [-1, 1]^3, cores 0.05 .. 0.15.
template <class S>
struct particles {
  std::vector<S> x, y, z, ax, ay, az, sigma;
  particles(std::size_t n, unsigned seed) : x(n), y(n), z(n), ax(n), ay(n), az(n), sigma(n) {
    std::mt19937_64 g(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = S(u(g));
      y[i] = S(u(g));
      z[i] = S(u(g));
      ax[i] = S(u(g));
      ay[i] = S(u(g));
      az[i] = S(u(g));
      sigma[i] = S(0.1 + 0.05 * u(g));
    }
  }
  /// Dense variant: cores of sigma_over_h times the mean spacing h = 2 / cbrt(n) (0.8 .. 1.2 of
  /// it), so that the cores overlap many neighbours, as in a resolved wake.
  particles(std::size_t n, unsigned seed, double sigma_over_h) : particles(n, seed) {
    std::mt19937_64 g(seed + 17);
    std::uniform_real_distribution<double> u(0.8, 1.2);
    const double h = 2.0 / std::cbrt(double(n));
    for (auto& s : sigma) s = S(sigma_over_h * h * u(g));
  }
  std::size_t size() const { return x.size(); }
  source_view<S> src() const {
    return {x.data(), y.data(), z.data(), ax.data(), ay.data(), az.data(), sigma.data(), size()};
  }
  target_view<S> tgt() const { return {x.data(), y.data(), z.data(), sigma.data(), size()}; }
};

/// Output storage: velocity (3 n) and, optionally, gradient (9 n).
template <class A>
struct result {
  std::vector<A> data;
  std::size_t n;
  bool grad;
  result(std::size_t n_, bool g) : data(12 * n_, A(-999)), n(n_), grad(g) {}
  induced_view<A> view() {
    induced_view<A> v{data.data(), data.data() + n, data.data() + 2 * n, {}};
    if (grad)
      for (std::size_t k = 0; k < 9; ++k) v.grad[k] = data.data() + (3 + k) * n;
    return v;
  }
  double at(std::size_t comp, std::size_t i) const { return double(data[comp * n + i]); }
};

/// Normwise relative error of components [c0, c1): max |a - b| / max |b| (absolute if b = 0).
template <class A>
double rel_error(const result<A>& a, const result<double>& b, std::size_t c0, std::size_t c1) {
  double e = 0, m = 0;
  for (std::size_t c = c0; c < c1; ++c)
    for (std::size_t i = 0; i < b.n; ++i) {
      e = std::max(e, std::abs(a.at(c, i) - b.at(c, i)));
      m = std::max(m, std::abs(b.at(c, i)));
    }
  return m > 0 ? e / m : e;
}

template <class A>
bool all_finite(const result<A>& r) {
  const std::size_t nc = r.grad ? 12 : 3;
  for (std::size_t k = 0; k < nc * r.n; ++k)
    if (!std::isfinite(double(r.data[k]))) return false;
  return true;
}

template <class Kernel, class S, class A>
void compare_simd_reference(double tol) {
  for (std::size_t n : {1, 7, 15, 17, 1003}) {
    const particles<S> p(n, 1234 + unsigned(n));
    const particles<S> ext(n + 2, 99 + unsigned(n));  // external targets, another remainder
    for (bool self : {true, false})
      for (bool sym : {false, true})
        for (bool grad : {false, true}) {
          const target_view<S> t = self ? p.tgt() : ext.tgt();
          induction_options opt;
          opt.self = self;
          opt.symmetric_core = sym;
          opt.threads = 2;
          result<double> ref(t.n, grad);
          result<A> simd(t.n, grad);
          induce_reference<Kernel>(p.src(), t, ref.view(), opt);
          induce_simd<Kernel, S, A>(p.src(), t, simd.view(), opt);
          INFO(Kernel::name << " n=" << n << " self=" << self << " sym=" << sym << " grad=" << grad
                            << " S=" << sizeof(S) << " A=" << sizeof(A));
          REQUIRE(all_finite(ref));
          REQUIRE(all_finite(simd));
          CHECK(rel_error(simd, ref, 0, 3) <= tol);
          if (grad) CHECK(rel_error(simd, ref, 3, 12) <= tol);
        }
  }
}

// Independent closed forms g(rho) of the kernels (test-side, not the library's formulas).
double g_closed(int kernel, double rho) {
  const double r2 = rho * rho;
  switch (kernel) {
    case 0:
      return 1.0;
    case 1:
      return rho * r2 / std::pow(r2 + 1.0, 1.5);
    case 2:
      return rho * r2 * (r2 + 2.5) / std::pow(r2 + 1.0, 2.5);
    default:
      return std::erf(rho / std::sqrt(2.0)) -
             std::sqrt(2.0 / std::numbers::pi) * rho * std::exp(-0.5 * r2);
  }
}

template <class Kernel>
int kernel_id() {
  if constexpr (std::is_same_v<Kernel, singular>) return 0;
  if constexpr (std::is_same_v<Kernel, rosenhead_moore>) return 1;
  if constexpr (std::is_same_v<Kernel, winckelmans_leonard>) return 2;
  return 3;
}

}  // namespace

TEMPLATE_TEST_CASE("SIMD induction matches the scalar reference", "[vpm][kernels]",
                   AZIMUTH_TEST_KERNELS) {
  SECTION("double") {
    compare_simd_reference<TestType, double, double>(1e-12);
  }
  SECTION("float") {
    compare_simd_reference<TestType, float, float>(1e-5);
  }
  SECTION("float storage, double accumulation") {
    compare_simd_reference<TestType, float, double>(1e-5);
  }
}

TEMPLATE_TEST_CASE("SIMD velocity on dense fields (centred blocks) matches the reference",
                   "[vpm][kernels]", double, float) {
  // Dense fields take the Morton-sorted centred formulation on compact blocks (and its direct
  // fallback on blocks that straddle a jump of the Morton curve); sparse ones mostly the direct
  // path, which the test above covers.
  const double tol = std::is_same_v<TestType, double> ? 1e-12 : 1e-5;
  for (double sigma_over_h : {0.7, 1.5, 3.0})
    for (bool sym : {false, true})
      for (bool self : {true, false}) {
        const std::size_t n = 2000;
        const particles<TestType> p(n, 31, sigma_over_h);
        const particles<TestType> ext(n / 2 + 5, 32, sigma_over_h);
        const target_view<TestType> t = self ? p.tgt() : ext.tgt();
        induction_options opt;
        opt.self = self;
        opt.symmetric_core = sym;
        result<double> ref(t.n, false);
        result<TestType> simd(t.n, false);
        induce_reference<winckelmans_leonard>(p.src(), t, ref.view(), opt);
        induce_simd<winckelmans_leonard, TestType, TestType>(p.src(), t, simd.view(), opt);
        INFO("sigma/h=" << sigma_over_h << " sym=" << sym << " self=" << self);
        REQUIRE(all_finite(simd));
        CHECK(rel_error(simd, ref, 0, 3) <= tol);
      }
}

TEMPLATE_TEST_CASE("coincident particles give no NaN", "[vpm][kernels]", AZIMUTH_TEST_KERNELS) {
  // 19 particles, each position used twice (pairs of coincident particles), and targets that
  // sit exactly on sources.
  particles<double> p(38, 7);
  for (std::size_t i = 19; i < 38; ++i) {
    p.x[i] = p.x[i - 19];
    p.y[i] = p.y[i - 19];
    p.z[i] = p.z[i - 19];
  }
  particles<float> pf(38, 7);
  for (std::size_t i = 0; i < 38; ++i) {
    pf.x[i] = float(p.x[i]);
    pf.y[i] = float(p.y[i]);
    pf.z[i] = float(p.z[i]);
  }
  for (bool self : {true, false})
    for (bool sym : {false, true}) {
      induction_options opt;
      opt.self = self;
      opt.symmetric_core = sym;
      result<double> ref(38, true), simd(38, true);
      result<float> simdf(38, true);
      induce_reference<TestType>(p.src(), p.tgt(), ref.view(), opt);
      induce_simd<TestType>(p.src(), p.tgt(), simd.view(), opt);
      induce_simd<TestType>(pf.src(), pf.tgt(), simdf.view(), opt);
      INFO(TestType::name << " self=" << self << " sym=" << sym);
      CHECK(all_finite(ref));
      CHECK(all_finite(simd));
      CHECK(all_finite(simdf));
      CHECK(rel_error(simd, ref, 0, 12) <= 1e-12);
    }
  // one source, one target on top of it: zero velocity (r = 0), finite gradient
  const double z0 = 0.0, a1 = 1.0, s1 = 0.2;
  const source_view<double> s{&z0, &z0, &z0, &a1, &a1, &a1, &s1, 1};
  const target_view<double> t{&z0, &z0, &z0, &s1, 1};
  result<double> one(1, true), one_simd(1, true);
  induce_reference<TestType>(s, t, one.view());
  induce_simd<TestType>(s, t, one_simd.view());
  for (std::size_t c = 0; c < 3; ++c) {
    CHECK(one.at(c, 0) == 0.0);
    CHECK(one_simd.at(c, 0) == 0.0);
  }
  CHECK(all_finite(one));
  CHECK(all_finite(one_simd));
}

TEMPLATE_TEST_CASE("single-particle velocity matches the kernel's closed form", "[vpm][kernels]",
                   AZIMUTH_TEST_KERNELS) {
  // Source at the origin with alpha = Gamma e_z; target at r e_x (+ a small tilt): with
  // r x alpha = (0, -r Gamma, 0), u = (0, Gamma g(rho) / (4 pi r^2), 0).
  const double gamma = 0.7, sigma = 0.3;
  for (bool sym : {false, true})
    for (double rho : {1e-3, 0.05, 0.3, 0.9, 0.999, 1.001, 1.2, 2.0, 3.5, 8.0}) {
      const double s = sym ? sigma * std::sqrt(2.0) : sigma;  // s^2 = sigma^2 + sigma^2
      const double r = rho * s;
      const double zero = 0.0, a = gamma;
      const double xs = 0.0, ys = 0.0, zs = 0.0;
      const source_view<double> src{&xs, &ys, &zs, &zero, &zero, &a, &sigma, 1};
      const target_view<double> tgt{&r, &zero, &zero, &sigma, 1};
      induction_options opt;
      opt.symmetric_core = sym;
      result<double> ref(1, false), simd(1, false);
      induce_reference<TestType>(src, tgt, ref.view(), opt);
      induce_simd<TestType>(src, tgt, simd.view(), opt);
      const double expect =
          gamma * g_closed(kernel_id<TestType>(), rho) / (4.0 * std::numbers::pi * r * r);
      // the test-side Gaussian closed form itself cancels like eps / rho^2 as rho -> 0
      const double tol = (kernel_id<TestType>() == 3 && rho < 0.1) ? 1e-9 : 1e-13;
      INFO(TestType::name << " rho=" << rho << " sym=" << sym);
      CHECK(ref.at(0, 0) == Approx(0.0).margin(1e-300));
      CHECK(ref.at(2, 0) == Approx(0.0).margin(1e-300));
      CHECK(ref.at(1, 0) == Approx(expect).epsilon(tol));
      CHECK(simd.at(1, 0) == Approx(expect).epsilon(std::max(tol, 1e-13)));
    }
}

TEST_CASE("Gaussian kernel tends to its core limit as r -> 0", "[vpm][kernels]") {
  // g = sqrt(2/pi) (rho^3/3 - rho^5/10 + ...), so f -> sqrt(2/pi) / (3 s^3) and
  // df/d(r^2) -> -sqrt(2/pi) / (10 s^5).
  const double s = 0.25, c = std::sqrt(2.0 / std::numbers::pi);
  for (double r2 : {0.0, 1e-20, 1e-12}) {
    const auto kf = gaussian::factors(r2, s * s);
    CHECK(kf.f == Approx(c / (3 * s * s * s)).epsilon(1e-10));
    CHECK(kf.df == Approx(-c / (10 * std::pow(s, 5))).epsilon(1e-10));
    const auto kb = gaussian::factors(xsimd::batch<double>(r2), xsimd::batch<double>(s * s));
    CHECK(kb.f.get(0) == Approx(kf.f).epsilon(1e-14));
    CHECK(kb.df.get(0) == Approx(kf.df).epsilon(1e-14));
  }
}

TEMPLATE_TEST_CASE("velocity gradient matches central differences of the velocity",
                   "[vpm][kernels]", AZIMUTH_TEST_KERNELS) {
  const particles<double> p(60, 11);
  const particles<double> t(9, 12);
  for (bool sym : {false, true}) {
    induction_options opt;
    opt.symmetric_core = sym;
    result<double> g(t.size(), true);
    induce_reference<TestType>(p.src(), t.tgt(), g.view(), opt);
    const double h = 1e-6;
    double err = 0, mag = 0;
    for (int b = 0; b < 3; ++b) {
      particles<double> tp = t, tm = t;
      std::vector<double>& cp = b == 0 ? tp.x : (b == 1 ? tp.y : tp.z);
      std::vector<double>& cm = b == 0 ? tm.x : (b == 1 ? tm.y : tm.z);
      for (std::size_t i = 0; i < t.size(); ++i) {
        cp[i] += h;
        cm[i] -= h;
      }
      result<double> up(t.size(), false), um(t.size(), false);
      induce_reference<TestType>(p.src(), tp.tgt(), up.view(), opt);
      induce_reference<TestType>(p.src(), tm.tgt(), um.view(), opt);
      for (std::size_t a = 0; a < 3; ++a)
        for (std::size_t i = 0; i < t.size(); ++i) {
          const double fd = (up.at(a, i) - um.at(a, i)) / (2 * h);
          err = std::max(err, std::abs(fd - g.at(3 + 3 * a + std::size_t(b), i)));
          mag = std::max(mag, std::abs(fd));
        }
    }
    INFO(TestType::name << " sym=" << sym << " err=" << err << " mag=" << mag);
    CHECK(err <= 1e-6 * mag);
  }
}

TEMPLATE_TEST_CASE("SIMD results do not depend on the thread count", "[vpm][kernels]", float,
                   double) {
  // 2000^2 pairs: above the serial cut-off (simd_tuning::serial_pairs), so 2 threads do split it
  static_assert(2000.0 * 2000.0 >= default_simd_tuning.serial_pairs);
  const particles<TestType> p(2000, 5, 1.5);
  for (bool grad : {false, true}) {
    induction_options o1, o2;
    o1.self = o2.self = true;
    o1.threads = 1;
    o2.threads = 2;
    result<TestType> r1(p.size(), grad), r2(p.size(), grad);
    induce_simd<winckelmans_leonard>(p.src(), p.tgt(), r1.view(), o1);
    induce_simd<winckelmans_leonard>(p.src(), p.tgt(), r2.view(), o2);
    CHECK(r1.data == r2.data);  // bitwise
  }
}

// Treecode against the direct sum for every kernel of the particle field, both core choices,
// self and external targets, velocity and velocity + gradient.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstddef>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "azimuth/detail/sanitizer.hpp"
#include "azimuth/wake/vortex_particles/induction_simd.hpp"
#include "azimuth/wake/vortex_particles/treecode.hpp"

using namespace azimuth::vpm;

namespace {

/// Problem sizes: the sanitizer build (-O1, hot loops not force-inlined) runs ~30x slower, and
/// its checks do not need large fields, so it takes about a third of the particles (every
/// assertion still has the far field in use: checked through tree_stats).
#if AZIMUTH_ASAN
constexpr bool sanitized = true;
#else
constexpr bool sanitized = false;
#endif
constexpr std::size_t sized(std::size_t n) {
  return sanitized ? n / 3 : n;
}

/// A particle set in double (the reference's input) with a float copy of the same values.
struct field {
  std::vector<double> x, y, z, ax, ay, az, s;
  std::size_t size() const { return x.size(); }
  void add(double a, double b, double c, double u, double v, double w, double sig) {
    x.push_back(a);
    y.push_back(b);
    z.push_back(c);
    ax.push_back(u);
    ay.push_back(v);
    az.push_back(w);
    s.push_back(sig);
  }
  /// The same set rounded to S (and back, for the reference: both sums see the same input).
  template <class S>
  field rounded() const {
    field r = *this;
    for (auto* a : {&r.x, &r.y, &r.z, &r.ax, &r.ay, &r.az, &r.s})
      for (auto& v : *a) v = double(S(v));
    return r;
  }
};

/// Uniform random positions in the unit cube, strengths in [-1, 1]^3, cores of sigma_over_h
/// times the mean spacing h (0.8 .. 1.2 of it).
field random_field(std::size_t n, double sigma_over_h, unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(0, 1), a(-1, 1);
  const double h = 1.0 / std::cbrt(double(n));
  field f;
  for (std::size_t i = 0; i < n; ++i)
    f.add(u(g), u(g), u(g), a(g), a(g), a(g), sigma_over_h * h * (0.8 + 0.4 * u(g)));
  return f;
}

template <class S>
struct buffers {
  std::vector<S> x, y, z, ax, ay, az, s;
  explicit buffers(const field& f)
      : x(f.x.begin(), f.x.end()),
        y(f.y.begin(), f.y.end()),
        z(f.z.begin(), f.z.end()),
        ax(f.ax.begin(), f.ax.end()),
        ay(f.ay.begin(), f.ay.end()),
        az(f.az.begin(), f.az.end()),
        s(f.s.begin(), f.s.end()) {}
  source_view<S> src() const {
    return {x.data(), y.data(), z.data(), ax.data(), ay.data(), az.data(), s.data(), x.size()};
  }
  target_view<S> tgt() const { return {x.data(), y.data(), z.data(), s.data(), x.size()}; }
};

/// Output arrays (velocity and optionally gradient) of m targets.
template <class A>
struct output {
  std::vector<A> data;
  std::size_t m;
  bool grad;
  output(std::size_t m_, bool g) : data(12 * m_, A(-7)), m(m_), grad(g) {}
  induced_view<A> view() {
    induced_view<A> v{data.data(), data.data() + m, data.data() + 2 * m, {}};
    if (grad)
      for (std::size_t k = 0; k < 9; ++k) v.grad[k] = data.data() + (3 + k) * m;
    return v;
  }
};

/// Relative RMS difference of components [c0, c1): sqrt(sum |a - b|^2 / sum |b|^2).
template <class A>
double rel_rms(const output<A>& a, const output<double>& b, std::size_t c0, std::size_t c1) {
  double e = 0, r = 0;
  for (std::size_t i = c0 * b.m; i < c1 * b.m; ++i) {
    const double d = double(a.data[i]) - b.data[i];
    e += d * d;
    r += b.data[i] * b.data[i];
  }
  return std::sqrt(e / r);
}

template <class A>
bool all_finite(const output<A>& o) {
  for (std::size_t i = 0; i < (o.grad ? 12 : 3) * o.m; ++i)
    if (!std::isfinite(double(o.data[i]))) return false;
  return true;
}

}  // namespace

// Every kernel in the Release build; under the sanitizers (where the memory accesses do not
// depend on the kernel's formula) the singular one and the library's default, which halves
// that build's compile time of this file.
#if AZIMUTH_ASAN
#define AZIMUTH_TREE_TEST_KERNELS singular, winckelmans_leonard
#else
#define AZIMUTH_TREE_TEST_KERNELS singular, rosenhead_moore, winckelmans_leonard, gaussian
#endif

TEMPLATE_TEST_CASE("tree matches the direct sum for every kernel, core choice and path", "[tree]",
                   AZIMUTH_TREE_TEST_KERNELS) {
  // cores of 0.4 h: with symmetric cores Winckelmans-Leonard's rho_c s is 8.1 sqrt(2) sigma, and
  // the far field must still have cells that far apart in a field of a few thousand particles
  const field f = random_field(sized(3000), 0.4, 8);
  // external targets (e.g. blade stations), not scaled down under the sanitizers: with a few
  // hundred targets the target cells are too large for any cell pair to pass the MAC
  const field ext = random_field(900, 0.4, 9);
  const buffers<float> bf(f.rounded<float>()), ef(ext.rounded<float>());
  const buffers<double> bd(f.rounded<float>()), ed(ext.rounded<float>());
  for (bool self : {true, false})
    for (bool sym : {false, true})
      for (bool grad : {true, false}) {
        const std::size_t m = self ? f.size() : ext.size();
        induction_options opt;
        opt.self = self;
        opt.symmetric_core = sym;
        opt.threads = 2;
        output<float> t(m, grad);
        output<double> d(m, grad);
        tree_workspace<float> ws;
        induce_tree<TestType, float, float>(bf.src(), self ? bf.tgt() : ef.tgt(), t.view(), opt,
                                            tree_params{}, ws);
        induce_simd<TestType, double, double>(bd.src(), self ? bd.tgt() : ed.tgt(), d.view(), opt);
        INFO(TestType::name << " self " << self << " sym " << sym << " grad " << grad);
        REQUIRE(all_finite(t));
        // the far field is in use, except for Rosenhead-Moore: its regularization matters out to
        // rho_c = 50 cores, beyond this field (the tree is then the direct sum)
        if (!std::is_same_v<TestType, rosenhead_moore>) CHECK(ws.stats.m2l > 0);
        CHECK(rel_rms(t, d, 0, 3) < 1e-4);
        if (grad) CHECK(rel_rms(t, d, 3, 12) < 3e-4);
      }
}

// Particle fields and output buffers shared by the treecode and dispatch tests: a double field
// with its rounding to float, SoA buffers and views, outputs, relative RMS differences.
#pragma once

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include "azimuth/detail/config.hpp"
#include "azimuth/wake/vortex_particles/views.hpp"

namespace vpm_test {

using azimuth::vpm::induced_view;
using azimuth::vpm::source_view;
using azimuth::vpm::target_view;

/// Problem sizes: the sanitizer build (-O1, hot loops not force-inlined) runs ~30x slower, and
/// its checks do not need large fields, so it takes about a third of the particles (every
/// assertion still has the far field in use: checked through tree_stats).
inline constexpr bool sanitized = AZIMUTH_ASAN != 0;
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
inline field random_field(std::size_t n, double sigma_over_h, unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(0, 1), a(-1, 1);
  const double h = 1.0 / std::cbrt(double(n));
  field f;
  for (std::size_t i = 0; i < n; ++i)
    f.add(u(g), u(g), u(g), a(g), a(g), a(g), sigma_over_h * h * (0.8 + 0.4 * u(g)));
  return f;
}

/// A field's values in scalar S, and views of them as sources and targets.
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

/// Output arrays (velocity and optionally gradient) of m targets, filled with -7 (so that a
/// kernel that leaves an entry unwritten is seen).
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

/// Whether every written entry (velocity, and gradient if asked) is finite.
template <class A>
bool all_finite(const output<A>& o) {
  for (std::size_t i = 0; i < (o.grad ? 12 : 3) * o.m; ++i)
    if (!std::isfinite(double(o.data[i]))) return false;
  return true;
}

}  // namespace vpm_test

// Regularization kernels of the vortex particle method as value-type policies (scalar and SIMD).
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <numbers>
#include <string_view>

#include "azimuth/detail/simd.hpp"

namespace azimuth::vpm {

/// Velocity factor of a kernel and its derivative, for one pair (or one batch of pairs).
/// With r = x - x_p, the induced velocity is u = -1/(4 pi) f r x alpha_p and its gradient
/// d u_i / d x_m = -1/(4 pi) [2 df r_m (r x alpha_p)_i + f eps_imk alpha_p,k].
template <class T>
struct kernel_factors {
  T f;   ///< f = g(rho) / |r|^3 [1/m^3]
  T df;  ///< df = d f / d(r^2) [1/m^5]
};

/// A regularization kernel: g(rho), rho = |r| / s, given through f(r^2, s^2) = g(rho) / |r|^3.
/// The expressions are templated on T so one policy serves the double reference, float, and
/// xsimd batches of either; each must be finite for r^2 = 0 with s^2 > 0 (the singular kernel
/// also for s^2 = 0 and r^2 = 0, where it returns 0).
template <class K>
concept regularization = requires(double d, float f, xsimd::batch<double> bd,
                                  xsimd::batch<float> bf) {
  { K::name } -> std::convertible_to<std::string_view>;
  { K::velocity_factor(d, d) } -> std::same_as<double>;
  { K::velocity_factor(f, f) } -> std::same_as<float>;
  { K::velocity_factor(bd, bd) } -> std::same_as<xsimd::batch<double>>;
  { K::velocity_factor(bf, bf) } -> std::same_as<xsimd::batch<float>>;
  { K::factors(d, d) } -> std::same_as<kernel_factors<double>>;
  { K::factors(f, f) } -> std::same_as<kernel_factors<float>>;
  { K::factors(bd, bd) } -> std::same_as<kernel_factors<xsimd::batch<double>>>;
  { K::factors(bf, bf) } -> std::same_as<kernel_factors<xsimd::batch<float>>>;
};

/// Optional fast form of a kernel that depends on r^2 only through q = r^2 + s^2: the SIMD
/// driver then folds s^2 into the r^2 sum. velocity_factor_from_q(q, s2) == velocity_factor(q -
/// s2, s2) and factors_from_q(q, s2) == factors(q - s2, s2).
template <class K, class T>
concept has_q_form = requires(T q) {
  { K::velocity_factor_from_q(q, q) } -> std::same_as<T>;
  { K::factors_from_q(q, q) } -> std::same_as<kernel_factors<T>>;
};

/// Optional per-source precomputation of the velocity factor (concept `has_q_pre_form`): with
/// c = velocity_pre(s2) (computed once per source), velocity_factor_from_q_pre(q, c) ==
/// velocity_factor_from_q(q, s2) up to round-off. Lets the SIMD driver hoist the s^2 terms out of
/// the pair loop.
template <class K, class T>
concept has_q_pre_form = has_q_form<K, T> && requires(T q) {
  { K::velocity_pre(q) } -> std::same_as<T>;
  { K::velocity_factor_from_q_pre(q, q) } -> std::same_as<T>;
};

/// Singular (Biot-Savart point vortex) kernel: g = 1, f = 1 / |r|^3. Coincident points (r = 0)
/// give f = df = 0 (no self-induction), not NaN. s^2 is ignored.
struct singular {
  static constexpr std::string_view name = "singular";

  /// f = 1 / r^3 [1/m^3] (0 at r = 0); r2 = |r|^2 [m^2], s2 ignored.
  template <azimuth::detail::real_or_batch T>
  static T velocity_factor(const T& r2, const T& /*s2*/) noexcept {
    const auto nz = r2 > T(0);
    const T y = azimuth::detail::inv_sqrt(azimuth::detail::select_(nz, r2, T(1)));
    return azimuth::detail::select_(nz, y * y * y, T(0));
  }
  /// f = 1 / r^3 and df/d(r^2) = -3/2 / r^5 (both 0 at r = 0).
  template <azimuth::detail::real_or_batch T>
  static kernel_factors<T> factors(const T& r2, const T& /*s2*/) noexcept {
    const auto nz = r2 > T(0);
    const T y = azimuth::detail::inv_sqrt(azimuth::detail::select_(nz, r2, T(1)));
    const T y3 = y * y * y;
    const T y5 = y3 * y * y;
    return {azimuth::detail::select_(nz, y3, T(0)),
            azimuth::detail::select_(nz, T(-1.5) * y5, T(0))};
  }
};

/// Rosenhead-Moore (Plummer, low-order algebraic) kernel: g = rho^3 / (rho^2 + 1)^(3/2),
/// f = (r^2 + s^2)^(-3/2).
struct rosenhead_moore {
  static constexpr std::string_view name = "rosenhead_moore";

  /// f = (r^2 + s^2)^(-3/2) [1/m^3]; r2, s2 [m^2].
  template <azimuth::detail::real_or_batch T>
  static T velocity_factor(const T& r2, const T& s2) noexcept {
    return velocity_factor_from_q(r2 + s2, s2);
  }
  /// f and df/d(r^2) = -3/2 (r^2 + s^2)^(-5/2).
  template <azimuth::detail::real_or_batch T>
  static kernel_factors<T> factors(const T& r2, const T& s2) noexcept {
    return factors_from_q(r2 + s2, s2);
  }
  /// f from q = r^2 + s^2.
  template <azimuth::detail::real_or_batch T>
  static T velocity_factor_from_q(const T& q, const T& /*s2*/) noexcept {
    constexpr double c = 1.0 / azimuth::detail::inv_sqrt_scale<T>;
    using E = azimuth::detail::scalar_of_t<T>;
    const T y = azimuth::detail::inv_sqrt_scaled(q);  // y = q^(-1/2) / c
    if constexpr (c == 1.0)
      return y * y * y;
    else
      return (y * y) * (y * T(E(c * c * c)));
  }
  /// f and df from q = r^2 + s^2.
  template <azimuth::detail::real_or_batch T>
  static kernel_factors<T> factors_from_q(const T& q, const T& /*s2*/) noexcept {
    constexpr double c = 1.0 / azimuth::detail::inv_sqrt_scale<T>;
    using E = azimuth::detail::scalar_of_t<T>;
    const T y = azimuth::detail::inv_sqrt_scaled(q);
    const T y2 = y * y;
    const T y3 = y2 * y;
    return {y3 * T(E(c * c * c)), (y3 * y2) * T(E(-1.5 * c * c * c * c * c))};
  }
};

/// Winckelmans-Leonard high-order algebraic kernel: g = rho^3 (rho^2 + 5/2) / (rho^2 + 1)^(5/2),
/// f = (r^2 + 5/2 s^2) / (r^2 + s^2)^(5/2). The library default.
struct winckelmans_leonard {
  static constexpr std::string_view name = "winckelmans_leonard";

  /// f = (r^2 + 5/2 s^2) q^(-5/2) = q^(-3/2) (1 + 3/2 s^2 / q), q = r^2 + s^2 [1/m^3].
  template <azimuth::detail::real_or_batch T>
  static T velocity_factor(const T& r2, const T& s2) noexcept {
    return velocity_factor_from_q(r2 + s2, s2);
  }
  /// f and df/d(r^2) = -3/2 (r^2 + 7/2 s^2) q^(-7/2).
  template <azimuth::detail::real_or_batch T>
  static kernel_factors<T> factors(const T& r2, const T& s2) noexcept {
    return factors_from_q(r2 + s2, s2);
  }
  /// f from q = r^2 + s^2: y^3 (1 + 3/2 s^2 y^2), y = q^(-1/2).
  template <azimuth::detail::real_or_batch T>
  static T velocity_factor_from_q(const T& q, const T& s2) noexcept {
    constexpr double c = 1.0 / azimuth::detail::inv_sqrt_scale<T>;
    using E = azimuth::detail::scalar_of_t<T>;
    const T y = azimuth::detail::inv_sqrt_scaled(q);  // y = q^(-1/2) / c
    const T y2 = y * y;
    return (y2 * y) *
           azimuth::detail::fma_(T(E(1.5 * c * c * c * c * c)) * s2, y2, T(E(c * c * c)));
  }
  /// Per-source constant of velocity_factor_from_q_pre: c = 3/2 s^2.
  template <azimuth::detail::real_or_batch T>
  static T velocity_pre(const T& s2) noexcept {
    using E = azimuth::detail::scalar_of_t<T>;
    return T(E(1.5)) * s2;
  }
  /// f = (q + c) q^(-5/2) from q and c = 3/2 s^2. With a hardware estimate y0 of q^(-1/2)
  /// (azimuth::detail::inv_sqrt_estimate) the refinement is folded into the factor:
  /// g = q y0^2 = 1 - e, q^(-5/2) = y0^5 g^(-5/2), g^(-5/2) = 1 + 5/2 e + 35/8 e^2 + ... truncated
  /// where it is below ~10 ulp (AVX-512: 1 term in float, 3 in double), so
  /// f = y0^3 h P(g), h = y0^2 (q + c) = fma(c, y0^2, g): 7 (float) / 9 (double) operations after
  /// the estimate, instead of a Newton step plus the powers. Exact 1/sqrt otherwise.
  template <azimuth::detail::real_or_batch T>
  static T velocity_factor_from_q_pre(const T& q, const T& c) noexcept {
    if constexpr (azimuth::detail::inv_sqrt_estimate_error<T> == 0.0) {
      using E = azimuth::detail::scalar_of_t<T>;
      const T y = azimuth::detail::inv_sqrt(q);
      const T y2 = y * y;
      return (y2 * y) * azimuth::detail::fma_(c, y2, T(E(1)));
    } else {
      const T y0 = azimuth::detail::inv_sqrt_estimate(q);
      const T y02 = y0 * y0;
      const T g = q * y02;
      const T h = azimuth::detail::fma_(c, y02, g);
      const T p = azimuth::detail::pow_near_one<5>(g);
      // (y0^3 h) P: y0^3 h forms while P's Horner chain runs, 4 cycles less latency per pair
      // than y0^3 (h P) (measured 2-4 % faster in the pair loop, double)
      return ((y02 * y0) * h) * p;
    }
  }
  /// f and df from q = r^2 + s^2: df = -3/2 y^7 (q + 5/2 s^2).
  template <azimuth::detail::real_or_batch T>
  static kernel_factors<T> factors_from_q(const T& q, const T& s2) noexcept {
    constexpr double c = 1.0 / azimuth::detail::inv_sqrt_scale<T>;
    constexpr double c3 = c * c * c, c7 = c3 * c3 * c;
    using E = azimuth::detail::scalar_of_t<T>;
    const T y = azimuth::detail::inv_sqrt_scaled(q);
    const T y2 = y * y;
    const T y3 = y2 * y;
    const T y7 = (y3 * y2) * y2;
    return {y3 * azimuth::detail::fma_(T(E(1.5 * c3 * c * c)) * s2, y2, T(E(c3))),
            (y7 * T(E(-1.5 * c7))) * azimuth::detail::fma_(T(E(2.5)), s2, q)};
  }
};

/// Gaussian kernel (vorticity ~ exp(-rho^2 / 2)): g = erf(rho / sqrt 2) - sqrt(2/pi) rho
/// exp(-rho^2 / 2). For rho^2 < 1 a Taylor series in rho^2 replaces the closed form, which
/// cancels catastrophically as rho -> 0 (g ~ rho^3).
struct gaussian {
  static constexpr std::string_view name = "gaussian";
  /// rho^2 below which the series is used.
  static constexpr double series_rho2 = 1.0;

  /// f = g(rho) / r^3 [1/m^3]; r2, s2 [m^2] (s2 > 0).
  template <azimuth::detail::real_or_batch T>
  static T velocity_factor(const T& r2, const T& s2) noexcept {
    return eval<T, false>(r2, s2).f;
  }
  /// f and df/d(r^2) = (sqrt(2/pi) exp(-rho^2/2) / s^3 - 3 f) / (2 r^2).
  template <azimuth::detail::real_or_batch T>
  static kernel_factors<T> factors(const T& r2, const T& s2) noexcept {
    return eval<T, true>(r2, s2);
  }

 private:
  /// Taylor coefficients: f s^3 / sqrt(2/pi) = sum_n c_n rho^(2n), c_n = (-1/2)^n / (n! (2n+3)).
  template <std::size_t N>
  static constexpr std::array<double, N> series() {
    std::array<double, N> c{};
    double t = 1.0;  // (-1/2)^n / n!
    for (std::size_t n = 0; n < N; ++n) {
      c[n] = t / double(2 * n + 3);
      t *= -0.5 / double(n + 1);
    }
    return c;
  }

  template <class T, bool Grad>
  static kernel_factors<T> eval(const T& r2, const T& s2) noexcept {
    using E = azimuth::detail::scalar_of_t<T>;
    constexpr std::size_t terms = std::is_same_v<E, float> ? 9 : 16;
    static constexpr auto c = series<terms + 1>();
    const T c0(E(std::numbers::sqrt2 * std::numbers::inv_sqrtpi));  // sqrt(2/pi)
    const T inv_s2 = T(1) / s2;
    const T inv_s = azimuth::detail::sqrt_(inv_s2);
    const T inv_s3 = inv_s2 * inv_s;
    const T rho2 = r2 * inv_s2;
    const auto small = rho2 < T(E(series_rho2));
    // closed form (r2 replaced by 1 where the series is used, to keep it finite)
    const T r2c = azimuth::detail::select_(small, T(1), r2);
    const T rc = azimuth::detail::sqrt_(r2c);
    const T rho = rc * inv_s;
    const T ex = azimuth::detail::exp_(T(E(-0.5)) * rho2);
    const T g = azimuth::detail::erf_(rho * T(E(std::numbers::sqrt2 / 2))) - c0 * rho * ex;
    T f = g / (r2c * rc);
    T df(E(0));
    if constexpr (Grad) df = (c0 * ex * inv_s3 - T(3) * f) / (T(2) * r2c);
    if (azimuth::detail::any_(small)) {
      T fs = T(E(c[terms - 1]));
      for (std::size_t n = terms - 1; n-- > 0;) fs = azimuth::detail::fma_(fs, rho2, T(E(c[n])));
      f = azimuth::detail::select_(small, c0 * inv_s3 * fs, f);
      if constexpr (Grad) {
        // d/d(r^2) = (1/s^2) d/d(rho^2): sum_{n>=1} n c_n rho^(2(n-1))
        T ds = T(E(double(terms) * c[terms]));
        for (std::size_t n = terms; n-- > 1;)
          ds = azimuth::detail::fma_(ds, rho2, T(E(double(n) * c[n])));
        df = azimuth::detail::select_(small, c0 * inv_s3 * inv_s2 * ds, df);
      }
    }
    return {f, df};
  }
};

static_assert(regularization<singular>);
static_assert(regularization<rosenhead_moore>);
static_assert(regularization<winckelmans_leonard>);
static_assert(regularization<gaussian>);

}  // namespace azimuth::vpm

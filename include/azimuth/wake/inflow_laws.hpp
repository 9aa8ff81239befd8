// Linear inflow laws lambda_i = lambda_0 (1 + kx x cos psi + ky x sin psi): the inflow_law concept.
#pragma once

#include <array>
#include <cmath>
#include <concepts>
#include <numbers>
#include <optional>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>

#include "azimuth/core/error.hpp"

namespace azimuth::wake {

/// Operating state a linear inflow law sees: advance ratio, total inflow ratio and wake skew angle.
///
/// All dimensionless, referred to the tip speed Omega R. Build it with `skew_state::from` so that
/// `chi` is consistent with `mu` and `lambda` (the laws may use either form).
struct skew_state {
  double mu = 0;  ///< in-plane advance ratio |V_inplane| / (Omega R) [-], >= 0
  double lambda =
      0;  ///< total inflow ratio, positive down through the disc (freestream + induced) [-]
  double chi = 0;  ///< wake skew angle from the shaft axis, atan2(mu, |lambda|), in [0, pi/2] [rad]

  /// Builds a consistent state: chi = atan2(mu, |lambda|), so chi = 0 in hover (mu = 0, any
  /// lambda, including the degenerate mu = lambda = 0) and chi = pi/2 edgewise (lambda = 0,
  /// mu > 0). For lambda < 0 (windmill brake state) the wake leaves upward and chi is measured
  /// from the upward shaft axis, which is Padfield's tan(chi/2) -> 1/tan(chi/2) continuation.
  /// Throws parameter_error when mu < 0 or a value is not finite.
  static skew_state from(double mu, double lambda) {
    require_non_negative(mu, "skew_state.mu");
    require_finite(lambda, "skew_state.lambda");
    return {mu, lambda, std::atan2(mu, std::abs(lambda))};
  }
};

/// First-harmonic gradients of a linear inflow law, dimensionless:
/// lambda_i(x, psi) = lambda_0 (1 + kx x cos psi + ky x sin psi), x = r / R, psi = 0 aft
/// (downstream), psi = pi/2 on the advancing side. kx > 0: more inflow at the rear of the disc.
struct linear_inflow {
  double kx = 0;  ///< longitudinal (fore-aft) gradient [-]
  double ky = 0;  ///< lateral gradient, positive toward the advancing side [-]
};

/// An inflow law: a small value type mapping the operating state to {kx, ky}.
///
/// | expression            | type / meaning                                                 |
/// |-----------------------|----------------------------------------------------------------|
/// | `L::name` or `l.name()` | convertible to std::string_view: the law's name for output   |
/// | `l.coefficients(s)`   | `linear_inflow` for `const L& l`, `const skew_state& s`        |
/// | copy construction     | laws are copied into the wake policy                           |
///
/// A law fixed at compile time names itself with a static `name`; a law chosen at run time
/// (any_inflow_law) with a member function `name()`. `inflow_law_name(l)` reads either.
template <class L>
concept inflow_law = std::copy_constructible<L> &&(
                         requires {
                           { L::name } -> std::convertible_to<std::string_view>;
                         } ||
                         requires(const L& l) {
                           { l.name() } -> std::convertible_to<std::string_view>;
                         }) &&
                     requires(const L& l, const skew_state& s) {
  { l.coefficients(s) } -> std::same_as<linear_inflow>;
};

/// The name of a law (its static `name`, or its `name()`).
template <inflow_law L>
std::string_view inflow_law_name(const L& l) {
  if constexpr (requires {
                  { l.name() } -> std::convertible_to<std::string_view>;
                })
    return l.name();
  else
    return L::name;
}

/// Uniform inflow (Glauert momentum only): kx = ky = 0.
struct uniform {
  static constexpr std::string_view name = "uniform";
  /// Always {0, 0}.
  constexpr linear_inflow coefficients(const skew_state&) const noexcept { return {0, 0}; }
};

/// Drees (1949): kx = 4/3 (1 - cos chi - 1.8 mu^2) / sin chi, ky = -2 mu.
///
/// Evaluated in the algebraically identical, hover-regular form
/// kx = 4/3 [tan(chi/2) - 1.8 mu sqrt(mu^2 + lambda^2)]
/// (uses (1 - cos chi)/sin chi = tan(chi/2) and mu^2 / sin chi = mu sqrt(mu^2 + lambda^2)), so
/// mu -> 0 gives kx -> 0 without a 0/0.
struct drees {
  static constexpr std::string_view name = "drees";
  /// {kx, ky} for a consistent state (see skew_state::from).
  linear_inflow coefficients(const skew_state& s) const noexcept {
    const double mu2_over_sin_chi = s.mu > 0 ? s.mu * std::hypot(s.mu, s.lambda) : 0.0;
    return {4.0 / 3.0 * (std::tan(0.5 * s.chi) - 1.8 * mu2_over_sin_chi), -2.0 * s.mu};
  }
};

/// Coleman, Feingold & Stempin (1945): kx = tan(chi/2), ky = 0.
struct coleman {
  static constexpr std::string_view name = "coleman";
  /// {tan(chi/2), 0}.
  linear_inflow coefficients(const skew_state& s) const noexcept {
    return {std::tan(0.5 * s.chi), 0};
  }
};

/// Pitt & Peters (1981), steady first harmonic of their dynamic inflow: kx = 15 pi/32 tan(chi/2).
///
/// `factor` defaults to 15 pi/32 (about 1.473): the steady ratio lambda_1c / lambda_0 =
/// L31 / L11 = (15 pi/64 tan(chi/2)) / (1/2) of the Pitt-Peters L matrix, as tabulated by Chen
/// (1990). Leishman's table of linear inflow coefficients prints 15 pi/23 (about 2.049), a value
/// that many codes copied; set `factor` to reproduce them.
struct pitt_peters {
  static constexpr std::string_view name = "pitt_peters";
  double factor = 15.0 * std::numbers::pi / 32.0;  ///< multiplier of tan(chi/2) [-]
  /// {factor tan(chi/2), 0}.
  linear_inflow coefficients(const skew_state& s) const noexcept {
    return {factor * std::tan(0.5 * s.chi), 0};
  }
};

/// Payne (1959): kx = 4/3 (mu/lambda) / (1.2 + mu/lambda) = 4/3 mu / (1.2 lambda + mu), ky = 0.
///
/// Evaluated as 4/3 sin chi / (1.2 cos chi + sin chi) (mu/|lambda| = tan chi), which has no pole
/// for chi in [0, pi/2] and gives 0 in hover and 4/3 edgewise.
struct payne {
  static constexpr std::string_view name = "payne";
  /// {4/3 sin chi / (1.2 cos chi + sin chi), 0}.
  linear_inflow coefficients(const skew_state& s) const noexcept {
    const double sc = std::sin(s.chi), cc = std::cos(s.chi);
    return {4.0 / 3.0 * sc / (1.2 * cc + sc), 0};
  }
};

/// White & Blake (1979): kx = sqrt(2) sin chi, ky = 0.
struct white_blake {
  static constexpr std::string_view name = "white_blake";
  /// {sqrt(2) sin chi, 0}.
  linear_inflow coefficients(const skew_state& s) const noexcept {
    return {std::numbers::sqrt2 * std::sin(s.chi), 0};
  }
};

/// Howlett (1981): kx = sin^2 chi, ky = 0.
struct howlett {
  static constexpr std::string_view name = "howlett";
  /// {sin^2 chi, 0}.
  linear_inflow coefficients(const skew_state& s) const noexcept {
    const double sc = std::sin(s.chi);
    return {sc * sc, 0};
  }
};

static_assert(inflow_law<uniform> && inflow_law<drees> && inflow_law<coleman> &&
              inflow_law<pitt_peters> && inflow_law<payne> && inflow_law<white_blake> &&
              inflow_law<howlett>);

/// One of the laws above, chosen at run time (a case file's `wake.model`): a value, so that a
/// frozen wake is one type (`frozen<any_inflow_law>`, one solver stack) whatever the law. A
/// user's own law type still composes `frozen<UserLaw>` directly.
class any_inflow_law {
 public:
  /// The alternatives, in the order of `names`.
  using variant = std::variant<uniform, drees, pitt_peters, coleman, payne, white_blake, howlett>;

  /// Drees by default.
  any_inflow_law() : law_(drees{}) {}
  /// Holds the law l (implicit: any of the built-in laws converts).
  template <class L>
  requires std::is_constructible_v<variant, L> any_inflow_law(L l)
      : law_(std::move(l)) {}  // NOLINT(google-explicit-constructor)

  /// The name of the law held.
  std::string_view name() const {
    return std::visit([](const auto& l) { return std::string_view(l.name); }, law_);
  }
  /// {kx, ky} of the law held.
  linear_inflow coefficients(const skew_state& s) const {
    return std::visit([&](const auto& l) { return l.coefficients(s); }, law_);
  }
  /// The law held.
  const variant& get() const noexcept { return law_; }

  /// The built-in law of that name (default parameters), or empty.
  static std::optional<any_inflow_law> from_name(std::string_view name) {
    std::optional<any_inflow_law> out;
    [&]<std::size_t... I>(std::index_sequence<I...>) {
      ((std::variant_alternative_t<I, variant>::name == name
            ? (void)(out = any_inflow_law(std::variant_alternative_t<I, variant>{}))
            : (void)0),
       ...);
    }
    (std::make_index_sequence<std::variant_size_v<variant>>{});
    return out;
  }
  /// Names of the built-in laws.
  static constexpr std::array<std::string_view, 7> names{
      uniform::name, drees::name,       pitt_peters::name, coleman::name,
      payne::name,   white_blake::name, howlett::name};

 private:
  variant law_;
};

static_assert(inflow_law<any_inflow_law>);

}  // namespace azimuth::wake

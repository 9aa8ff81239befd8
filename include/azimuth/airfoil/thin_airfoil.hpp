// Analytic airfoils: thin-airfoil lift with optional stall and compressibility, and the
// Viterna-Corrigan post-stall / reverse-flow model that the tables share.
#pragma once

#include <cmath>
#include <limits>
#include <optional>

#include "azimuth/airfoil/concepts.hpp"
#include "azimuth/core/error.hpp"
#include "azimuth/core/types.hpp"

namespace azimuth::airfoil {

namespace detail {
using azimuth::detail::fmt;
}  // namespace detail

/// Viterna-Corrigan maximum drag coefficient for a blade of aspect ratio `aspect_ratio` (span /
/// chord): CDmax = 1.11 + 0.018 AR for AR <= 50, 2.01 beyond (the 2D flat-plate value).
inline double viterna_cd_max(double aspect_ratio) {
  require_positive(aspect_ratio, "viterna_cd_max.aspect_ratio");
  return aspect_ratio <= 50 ? 1.11 + 0.018 * aspect_ratio : 2.01;
}

/// The post-stall and reverse-flow model shared by `thin_airfoil` and `table`.
///
/// Forward half (|alpha| <= pi/2): beyond a break point alpha_s (the stall angle, or the last
/// table breakpoint), 0 < |alpha_s| < pi/2, the Viterna-Corrigan curves
///
///     CL = A1 sin 2a + A2 cos^2 a / sin a,   A1 = CDmax / 2,
///                                            A2 = (CLs - CDmax sin as cos as) sin as / cos^2 as
///     CD = B1 sin^2 a + B2 cos a,            B1 = CDmax,  B2 = (CDs - CDmax sin^2 as) / cos as
///
/// match CL and CD at alpha_s and reach CL = 0, CD = CDmax at +-90 deg. The same formulas serve
/// the negative side (they are odd/even in (a, as, CLs)). The pitching moment blends linearly in
/// alpha from CMs at alpha_s to the flat-plate value CM = -CN |a| / (2 pi) at +-90 deg (centre of
/// pressure moving from the quarter chord to mid chord), CN = CL cos a + CD sin a.
///
/// Reverse half (|alpha| > pi/2): the airfoil seen backwards. With the mirror angle
/// am = +-pi - alpha (reflection about +-90 deg, so am is in [-pi/2, pi/2]):
///
///     CL(alpha) = -k CL_forward(am),   CD(alpha) = CD_forward(am),
///     CM(alpha) = -CN (0.5 - d / (2 pi)),   d = pi - |alpha|,
///
/// k = reverse_lift_factor (1: flat-plate symmetry; AirfoilPrep uses 0.7); the centre of pressure
/// moves from mid chord at 90 deg to the geometric three-quarter chord (the quarter chord of the
/// reversed airfoil) at 180 deg. Every piece is continuous at the break points, at +-90 deg and
/// across +-180 deg (both sides map to am = 0).
namespace post_stall {

/// Normal-force coefficient CN = CL cos a + CD sin a (perpendicular to the chord, toward the
/// upper surface) at angle of attack `alpha` [rad].
inline double normal_force(double alpha, double cl, double cd) noexcept {
  return cl * std::cos(alpha) + cd * std::sin(alpha);
}

/// Viterna-Corrigan CL at `alpha` [rad], matched to `cl_s` at the break point `alpha_s` [rad]
/// (same side of zero as alpha, 0 < |alpha_s| < pi/2).
inline double viterna_cl(double alpha, double alpha_s, double cl_s, double cd_max) noexcept {
  const double ss = std::sin(alpha_s), cs = std::cos(alpha_s);
  const double a1 = 0.5 * cd_max;
  const double a2 = (cl_s - cd_max * ss * cs) * ss / (cs * cs);
  const double s = std::sin(alpha), c = std::cos(alpha);
  return a1 * 2.0 * s * c + a2 * c * c / s;
}

/// Viterna-Corrigan CD at `alpha` [rad], matched to `cd_s` at the break point `alpha_s` [rad].
inline double viterna_cd(double alpha, double alpha_s, double cd_s, double cd_max) noexcept {
  const double ss = std::sin(alpha_s), cs = std::cos(alpha_s);
  const double b2 = (cd_s - cd_max * ss * ss) / cs;
  const double s = std::sin(alpha);
  return cd_max * s * s + b2 * std::cos(alpha);
}

/// Flat-plate quarter-chord moment in forward flow: CN at x_cp = 1/4 + |a| / (2 pi) chords.
inline double flat_plate_cm(double alpha, double cn) noexcept {
  return -cn * std::abs(alpha) / (2.0 * pi);
}

/// Post-stall CM at `alpha` [rad] (|alpha| <= pi/2, beyond the break point `alpha_s`): linear
/// blend from `cm_s` at alpha_s to the flat-plate value at +-pi/2; `cn` is CN at alpha.
inline double blend_cm(double alpha, double alpha_s, double cm_s, double cn) noexcept {
  const double t = (std::abs(alpha) - std::abs(alpha_s)) / (0.5 * pi - std::abs(alpha_s));
  return (1.0 - t) * cm_s + t * flat_plate_cm(alpha, cn);
}

/// Reverse-flow CM at `alpha` [rad] (|alpha| > pi/2); `cn` is CN at alpha.
inline double reverse_cm(double alpha, double cn) noexcept {
  const double d = pi - std::abs(alpha);
  return -cn * (0.5 - d / (2.0 * pi));
}

/// Mirror angle of a reverse-flow `alpha` [rad] about +-90 deg: +-pi - alpha, in [-pi/2, pi/2].
inline double mirror(double alpha) noexcept {
  return (alpha > 0 ? pi : -pi) - alpha;
}

}  // namespace post_stall

/// Thin-airfoil section: linear lift, polar drag, constant moment, with optional stall and
/// Prandtl-Glauert compressibility, defined for every angle of attack.
///
/// Attached flow (no stall, or alpha0 - alpha_stall <= alpha <= alpha0 + alpha_stall):
///
///     CL = a (alpha - alpha0) / beta,  CD = cd0 + cd1 alpha + cd2 alpha^2,  CM = cm0 / beta,
///
/// beta = sqrt(1 - M^2) with M clamped to `pg_mach_limit` when `prandtl_glauert` is on, else 1.
///
/// With `alpha_stall` set, the post_stall model (Viterna-Corrigan up to +-90 deg, the airfoil seen
/// backwards beyond) continues the attached values from alpha0 +- alpha_stall: continuous over
/// the whole circle. Without stall the attached law holds over the whole forward half
/// |alpha| <= 90 deg and its mirror image (post_stall reverse model) over the reverse half; since
/// the linear lift does not vanish at 90 deg, the two halves are joined by a linear blend over
/// |alpha| in 90 deg -+ `reverse_transition`, which keeps the coefficients continuous.
///
/// Parameters are public; call validate() after setting them (solvers do so at setup).
struct thin_airfoil {
  double lift_slope = 2.0 * pi;         ///< a, lift-curve slope [1/rad] (Harris's rotor: 5.73)
  double alpha0 = 0.0;                  ///< zero-lift angle of attack [rad]
  double cd0 = 0.0;                     ///< drag polar, constant term [-]
  double cd1 = 0.0;                     ///< drag polar, linear term [1/rad]
  double cd2 = 0.0;                     ///< drag polar, quadratic term [1/rad^2]
  double cm0 = 0.0;                     ///< quarter-chord moment, nose up positive [-]
  std::optional<double> alpha_stall{};  ///< stall angle measured from alpha0 [rad]; empty: none
  double cd_max = 2.0;                  ///< post-stall drag at 90 deg (Viterna B1) [-]
  double reverse_lift_factor = 1.0;     ///< k, lift of the airfoil seen backwards (see post_stall)
  bool prandtl_glauert = false;         ///< apply 1/sqrt(1-M^2) to CL and CM when attached
  double pg_mach_limit = 0.9;  ///< Mach number at which the Prandtl-Glauert factor saturates
  double reverse_transition =
      deg_to_rad(5.0);  ///< half-width of the 90 deg blend without stall [rad]

  /// Throws parameter_error naming the first invalid member.
  void validate() const {
    require_positive(lift_slope, "thin_airfoil.lift_slope");
    require_finite(alpha0, "thin_airfoil.alpha0");
    require(std::abs(alpha0) < 0.25 * pi, "thin_airfoil.alpha0",
            "must be within (-45, 45) deg, got ", rad_to_deg(alpha0), " deg");
    require_non_negative(cd0, "thin_airfoil.cd0");
    require_finite(cd1, "thin_airfoil.cd1");
    require_finite(cd2, "thin_airfoil.cd2");
    require_finite(cm0, "thin_airfoil.cm0");
    if (alpha_stall) {
      require_positive(*alpha_stall, "thin_airfoil.alpha_stall");
      require(*alpha_stall > std::abs(alpha0) && *alpha_stall + std::abs(alpha0) < 0.5 * pi,
              "thin_airfoil.alpha_stall",
              "alpha0 -+ alpha_stall must lie within (-90, 0) and (0, 90) deg, got alpha_stall = ",
              rad_to_deg(*alpha_stall), " deg with alpha0 = ", rad_to_deg(alpha0), " deg");
    }
    require_positive(cd_max, "thin_airfoil.cd_max");
    require_non_negative(reverse_lift_factor, "thin_airfoil.reverse_lift_factor");
    require(pg_mach_limit >= 0 && pg_mach_limit < 1, "thin_airfoil.pg_mach_limit",
            "must be in [0, 1), got ", pg_mach_limit);
    require(reverse_transition > 0 && reverse_transition <= 0.25 * pi,
            "thin_airfoil.reverse_transition", "must be in (0, 45] deg, got ",
            rad_to_deg(reverse_transition), " deg");
  }

  /// Returns *this after validate().
  [[nodiscard]] thin_airfoil validated() const {
    validate();
    return *this;
  }

  /// The Mach range of thin-airfoil theory: [0, 1] (subsonic flow; with `prandtl_glauert` the
  /// factor saturates at pg_mach_limit, but the theory holds up to Mach 1 at most).
  [[nodiscard]] static constexpr mach_interval mach_range() noexcept { return {0.0, 1.0}; }

  /// 1 / beta, the Prandtl-Glauert factor at Mach `mach` (1 when compressibility is off).
  [[nodiscard]] double compressibility_factor(double mach) const noexcept {
    if (!prandtl_glauert) return 1.0;
    const double m = std::min(std::abs(mach), pg_mach_limit);
    return 1.0 / std::sqrt(1.0 - m * m);
  }

  /// Section coefficients at angle of attack `alpha` [rad] (any value; wrapped into [-pi, pi))
  /// and Mach number `mach` [-].
  [[nodiscard]] airfoil::coefficients coefficients(double alpha, double mach) const noexcept {
    if (std::isnan(alpha) || std::isnan(mach)) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      return {nan, nan, nan};
    }
    if (alpha < -pi || alpha >= pi) alpha = wrap_pi(alpha);
    const double f = compressibility_factor(mach);
    if (!alpha_stall) {
      const double edge = 0.5 * pi - reverse_transition;
      const double dist = std::abs(alpha) - edge;
      if (dist > 0 && dist < 2.0 * reverse_transition) {
        const double s = alpha > 0 ? 1.0 : -1.0;
        const airfoil::coefficients a = forward(s * edge, f);
        const airfoil::coefficients b = reverse(s * (0.5 * pi + reverse_transition), f);
        const double t = dist / (2.0 * reverse_transition);
        return {(1 - t) * a.cl + t * b.cl, (1 - t) * a.cd + t * b.cd, (1 - t) * a.cm + t * b.cm};
      }
    }
    return std::abs(alpha) <= 0.5 * pi ? forward(alpha, f) : reverse(alpha, f);
  }

 private:
  airfoil::coefficients attached(double alpha, double f) const noexcept {
    return {lift_slope * (alpha - alpha0) * f, cd0 + alpha * (cd1 + alpha * cd2), cm0 * f};
  }

  // Forward half, |alpha| <= pi/2.
  airfoil::coefficients forward(double alpha, double f) const noexcept {
    if (!alpha_stall) return attached(alpha, f);
    const double hi = alpha0 + *alpha_stall, lo = alpha0 - *alpha_stall;
    if (alpha >= lo && alpha <= hi) return attached(alpha, f);
    const double as = alpha > hi ? hi : lo;
    const airfoil::coefficients s = attached(as, f);
    const double cl = post_stall::viterna_cl(alpha, as, s.cl, cd_max);
    const double cd = post_stall::viterna_cd(alpha, as, s.cd, cd_max);
    const double cn = post_stall::normal_force(alpha, cl, cd);
    return {cl, cd, post_stall::blend_cm(alpha, as, s.cm, cn)};
  }

  // Reverse half, |alpha| > pi/2: the airfoil seen backwards.
  airfoil::coefficients reverse(double alpha, double f) const noexcept {
    const airfoil::coefficients m = forward(post_stall::mirror(alpha), f);
    const double cl = -reverse_lift_factor * m.cl;
    const double cn = post_stall::normal_force(alpha, cl, m.cd);
    return {cl, m.cd, post_stall::reverse_cm(alpha, cn)};
  }
};

static_assert(airfoil_model<thin_airfoil> && mach_ranged_airfoil<thin_airfoil>);

}  // namespace azimuth::airfoil

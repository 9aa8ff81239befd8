// The airfoil policy concept: section coefficients as functions of angle of attack and Mach number
// (and, for a radial distribution of airfoils, of the section's radius).
#pragma once

#include <concepts>
#include <limits>

namespace azimuth::airfoil {

/// Section coefficients (2D, per unit span), non-dimensional.
struct coefficients {
  double cl = 0;  ///< lift coefficient
  double cd = 0;  ///< drag coefficient
  double cm = 0;  ///< pitching-moment coefficient about the quarter chord, nose up positive
};

/// An airfoil policy: `a.coefficients(alpha [rad], mach [-])` for any alpha in [-pi, pi).
template <class A>
concept airfoil_model = requires(const A& a, double alpha, double mach) {
  { a.coefficients(alpha, mach) } -> std::convertible_to<coefficients>;
};

/// An airfoil policy that varies along the blade: `a.coefficients(alpha [rad], mach [-], r [m])`
/// at the undeformed radius r of the section (e.g. airfoil::radial_distribution).
template <class A>
concept radial_airfoil_model = requires(const A& a, double alpha, double mach, double r) {
  { a.coefficients(alpha, mach, r) } -> std::convertible_to<coefficients>;
};

/// What a rotor's sections accept: one airfoil for the whole blade or a radial distribution.
template <class A>
concept section_airfoil_model = airfoil_model<A> || radial_airfoil_model<A>;

/// Coefficients of the section at radius r [m]: the radial form when the policy has one.
template <section_airfoil_model A>
coefficients section_coefficients(const A& a, double alpha, double mach, double r) {
  if constexpr (radial_airfoil_model<A>)
    return a.coefficients(alpha, mach, r);
  else
    return a.coefficients(alpha, mach);
}

/// The Mach numbers an airfoil model is valid for, [min, max] [-]. Beyond them a table clamps to
/// its first or last Mach number and the thin airfoil's linear theory does not hold: a rotor
/// solver checks its stations against it.
struct mach_interval {
  double min = 0;                                        ///< lowest Mach number [-]
  double max = std::numeric_limits<double>::infinity();  ///< highest Mach number [-]
  /// True when `mach` lies in [min, max] (false for NaN).
  [[nodiscard]] constexpr bool contains(double mach) const noexcept {
    return mach >= min && mach <= max;
  }
};

/// An airfoil model that states its Mach range: `a.mach_range()` (table, thin_airfoil,
/// any_airfoil).
template <class A>
concept mach_ranged_airfoil = requires(const A& a) {
  { a.mach_range() } -> std::convertible_to<mach_interval>;
};

/// A radial airfoil model that states the Mach range of the section at radius r [m]:
/// `a.mach_range(r)` (radial_distribution).
template <class A>
concept mach_ranged_radial_airfoil = requires(const A& a, double r) {
  { a.mach_range(r) } -> std::convertible_to<mach_interval>;
};

/// The Mach range an airfoil model is valid for: `a.mach_range()` when it states one, else
/// [0, inf) (a model that does not say is taken as valid at every Mach number).
template <airfoil_model A>
mach_interval mach_range(const A& a) {
  if constexpr (mach_ranged_airfoil<A>)
    return a.mach_range();
  else
    return {};
}

/// The Mach range of the section at radius r [m] of a radial model (`a.mach_range(r)`, else
/// [0, inf)).
template <radial_airfoil_model A>
mach_interval mach_range(const A& a, double r) {
  if constexpr (mach_ranged_radial_airfoil<A>)
    return a.mach_range(r);
  else
    return {};
}

/// The Mach range of the section at radius r [m] of what a rotor's sections accept: the radial
/// form when the policy has one (like section_coefficients).
template <section_airfoil_model A>
mach_interval section_mach_range(const A& a, double r) {
  if constexpr (radial_airfoil_model<A>)
    return mach_range(a, r);
  else
    return mach_range(a);
}

}  // namespace azimuth::airfoil

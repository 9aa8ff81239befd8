// Airfoils chosen at run time (analytic or tabulated) and radial distributions of airfoils.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "azimuth/airfoil/concepts.hpp"
#include "azimuth/airfoil/table.hpp"
#include "azimuth/airfoil/thin_airfoil.hpp"
#include "azimuth/core/error.hpp"

namespace azimuth::airfoil {

/// An airfoil picked at run time (e.g. from a case file): an analytic thin airfoil or a table.
/// Evaluates exactly like the policy it holds.
class any_airfoil {
 public:
  /// A thin airfoil (validated).
  any_airfoil(thin_airfoil a) : v_(a.validated()) {}  // NOLINT: implicit by design
  /// A table (already validated by its constructor).
  any_airfoil(table t) : v_(std::move(t)) {}  // NOLINT: implicit by design

  /// Section coefficients at angle of attack alpha [rad] and Mach number [-].
  [[nodiscard]] airfoil::coefficients coefficients(double alpha, double mach) const {
    return std::visit([&](const auto& a) { return a.coefficients(alpha, mach); }, v_);
  }
  /// The Mach range of the policy it holds (thin_airfoil::mach_range, table::mach_range).
  [[nodiscard]] mach_interval mach_range() const {
    return std::visit([](const auto& a) { return mach_interval(a.mach_range()); }, v_);
  }
  /// The thin airfoil, or nullptr when this is a table.
  [[nodiscard]] const thin_airfoil* thin() const noexcept { return std::get_if<thin_airfoil>(&v_); }
  /// The table, or nullptr when this is a thin airfoil.
  [[nodiscard]] const table* tabulated() const noexcept { return std::get_if<table>(&v_); }

 private:
  std::variant<thin_airfoil, table> v_;
};

static_assert(airfoil_model<any_airfoil> && mach_ranged_airfoil<any_airfoil>);

/// Airfoils along the blade: section i applies from `start(i)` [m] (inclusive) to the next start;
/// the first also applies inboard of its start, the last out to the tip. No blending between
/// sections (a section's coefficients jump at a start radius, as in a blade built of segments).
/// Satisfies radial_airfoil_model (evaluated at each station's undeformed radius).
template <airfoil_model A = any_airfoil>
class radial_distribution {
 public:
  /// One airfoil for the whole blade.
  explicit radial_distribution(A a) { add(0.0, std::move(a)); }
  /// Empty: add sections with `add` (in increasing radius) before use.
  radial_distribution() = default;

  /// Appends the section starting at r_from [m]; throws parameter_error unless r_from is finite
  /// and greater than the previous start.
  void add(double r_from, A a) {
    require_finite(r_from, "airfoil.r_from");
    if (!start_.empty())
      require(r_from > start_.back(), "airfoil.r_from",
              "section starts must be strictly increasing, got " + azimuth::detail::fmt(r_from) +
                  " m after " + azimuth::detail::fmt(start_.back()) + " m");
    start_.push_back(r_from);
    sections_.push_back(std::move(a));
  }

  /// Coefficients of the section at radius r [m], angle of attack alpha [rad], Mach [-].
  [[nodiscard]] airfoil::coefficients coefficients(double alpha, double mach, double r) const {
    return sections_[index(r)].coefficients(alpha, mach);
  }
  /// The Mach range of the section that applies at radius r [m] (airfoil::mach_range of it).
  [[nodiscard]] mach_interval mach_range(double r) const {
    return airfoil::mach_range(sections_[index(r)]);
  }
  /// Index of the section that applies at radius r [m].
  [[nodiscard]] std::size_t index(double r) const noexcept {
    std::size_t i = 0;
    while (i + 1 < start_.size() && r >= start_[i + 1]) ++i;
    return i;
  }
  [[nodiscard]] std::size_t size() const noexcept { return sections_.size(); }
  [[nodiscard]] double start(std::size_t i) const { return start_.at(i); }
  [[nodiscard]] const A& section(std::size_t i) const { return sections_.at(i); }

 private:
  std::vector<double> start_;
  std::vector<A> sections_;
};

static_assert(radial_airfoil_model<radial_distribution<>> &&
              section_airfoil_model<radial_distribution<>> &&
              mach_ranged_radial_airfoil<radial_distribution<>>);

}  // namespace azimuth::airfoil

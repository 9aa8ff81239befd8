// Blade planform and hub geometry: radius, root cut-out, chord and twist distributions, stations.
#pragma once

#include <algorithm>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "azimuth/core/error.hpp"
#include "azimuth/core/types.hpp"

namespace azimuth::geometry {

/// A function of the radial coordinate r [m], piecewise linear through (r_i, v_i) breakpoints
/// and constant beyond the end points. One breakpoint gives a constant.
struct radial_function {
  std::vector<double> r;       ///< strictly increasing breakpoints [m]
  std::vector<double> values;  ///< values at the breakpoints (unit of the quantity)

  radial_function() = default;
  /// A constant v (implicit, so that a number stands for a constant distribution).
  radial_function(double v) : r{0.0}, values{v} {}  // NOLINT(google-explicit-constructor)
  /// Breakpoints and values.
  radial_function(std::vector<double> radii, std::vector<double> vals)
      : r(std::move(radii)), values(std::move(vals)) {}

  /// A constant function.
  static radial_function constant(double v) { return {{0.0}, {v}}; }
  /// A linear function through (r0, v0) and (r1, v1).
  static radial_function linear(double r0, double v0, double r1, double v1) {
    return {{r0, r1}, {v0, v1}};
  }

  /// Checks the breakpoints; `name` is used in the error message.
  void validate(std::string_view name) const {
    require(!r.empty() && r.size() == values.size(), name,
            "needs as many values as breakpoints and at least one (got ", r.size(),
            " breakpoints, ", values.size(), " values)");
    for (std::size_t i = 0; i < r.size(); ++i) {
      require_finite(r[i], name);
      require_finite(values[i], name);
      if (i > 0)
        require(r[i] > r[i - 1], name, "breakpoints must be strictly increasing (r[", i,
                "] = ", r[i], " after ", r[i - 1], ")");
    }
  }

  /// Value at radius x [m].
  double operator()(double x) const {
    if (r.size() == 1 || x <= r.front()) return values.front();
    if (x >= r.back()) return values.back();
    const auto it = std::upper_bound(r.begin(), r.end(), x);
    const std::size_t i = static_cast<std::size_t>(it - r.begin()) - 1;
    const double t = (x - r[i]) / (r[i + 1] - r[i]);
    return values[i] + t * (values[i + 1] - values[i]);
  }
};

/// How the aerodynamic stations are spread between the root cut-out and the tip.
enum class station_spacing {
  uniform,  ///< equal widths, station at each strip's mid-point
  cosine    ///< strips refined toward root and tip (half-cosine), station at the strip mid-point
};

/// One aerodynamic station: a strip of the blade represented by its mid-point.
struct station {
  double r = 0;      ///< radial coordinate of the station [m]
  double width = 0;  ///< strip width dr [m]
  double chord = 0;  ///< chord [m]
  double twist = 0;  ///< built-in twist [rad] (added to the control pitch)
};

/// Blade planform: the immutable aerodynamic geometry of one blade.
struct planform {
  double radius = 1.0;       ///< rotor radius R (tip) [m]
  double root_cutout = 0.0;  ///< start of the aerodynamic blade r_0 [m], 0 <= r_0 < R
  radial_function chord = radial_function::constant(0.1);  ///< chord c(r) [m]
  radial_function twist = radial_function::constant(0.0);  ///< twist theta_tw(r) [rad]
  int stations = 20;                                       ///< number of aerodynamic strips
  station_spacing spacing = station_spacing::uniform;      ///< strip distribution

  /// Throws parameter_error for impossible geometry.
  void validate() const {
    require_positive(radius, "planform.radius");
    require_non_negative(root_cutout, "planform.root_cutout");
    require(root_cutout < radius, "planform.root_cutout", "root cut-out ", root_cutout,
            " m must be smaller than the radius ", radius, " m");
    chord.validate("planform.chord");
    twist.validate("planform.twist");
    require(stations >= 1, "planform.stations", "needs at least one station, got ", stations);
    for (const auto& s : make_stations())
      require(s.chord > 0, "planform.chord", "chord must be > 0 along the blade, got ", s.chord,
              " m at r = ", s.r, " m");
  }

  /// The strips, root to tip. Their widths add up to R - r_0.
  std::vector<station> make_stations() const {
    std::vector<station> out;
    out.reserve(static_cast<std::size_t>(std::max(stations, 0)));
    const double span = radius - root_cutout;
    auto edge = [&](int i) {
      const double u = static_cast<double>(i) / stations;
      if (spacing == station_spacing::uniform) return root_cutout + span * u;
      return root_cutout + span * 0.5 * (1.0 - std::cos(pi * u));
    };
    for (int i = 0; i < stations; ++i) {
      const double a = edge(i), b = edge(i + 1);
      const double rm = 0.5 * (a + b);
      out.push_back({rm, b - a, chord(rm), twist(rm)});
    }
    return out;
  }

  /// Blade area c dr integrated over the strips [m^2].
  double area() const {
    double a = 0;
    for (const auto& s : make_stations()) a += s.chord * s.width;
    return a;
  }
};

/// Hub: hinge offsets from the rotation axis. (The number of blades is the rotor's, given to
/// rotor_solver: one source of truth.)
struct hub {
  double flap_hinge_offset = 0;  ///< e_beta [m]
  double lag_hinge_offset =
      0;  ///< e_zeta [m], >= e_beta (lag hinge outboard of or at the flap hinge)

  /// Throws parameter_error for impossible values, checked against the planform radius R [m].
  void validate(double radius) const {
    require_non_negative(flap_hinge_offset, "hub.flap_hinge_offset");
    require_non_negative(lag_hinge_offset, "hub.lag_hinge_offset");
    require(lag_hinge_offset >= flap_hinge_offset, "hub.lag_hinge_offset",
            "the lag hinge must be at or outboard of the flap hinge (e_zeta = ", lag_hinge_offset,
            " m < e_beta = ", flap_hinge_offset, " m)");
    require(lag_hinge_offset < radius, "hub.lag_hinge_offset", "hinge offset ", lag_hinge_offset,
            " m must be inside the radius ", radius, " m");
  }
};

/// Solidity sigma = N_b c(0.75 R) / (pi R), the rotorcraft convention (thrust-weighted chord is
/// the 0.75 R chord for the usual planforms; the root cut-out is not subtracted).
inline double solidity(const planform& p, int number_of_blades) {
  return number_of_blades * p.chord(0.75 * p.radius) / (pi * p.radius);
}

}  // namespace azimuth::geometry

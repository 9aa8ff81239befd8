// Controls and operating condition: collective, cyclic, rotor speed with start-up ramp, flight
// state.
#pragma once

#include <cmath>
#include <limits>
#include <string>

#include "azimuth/core/error.hpp"
#include "azimuth/core/types.hpp"
#include "azimuth/geometry/planform.hpp"

namespace azimuth {

/// Where the collective pitch is measured.
enum class collective_reference {
  r75,        ///< at r = 0.75 R (theta_75)
  root,       ///< at the root cut-out r_0 (the thesis's "root pitch")
  zero_twist  ///< where the planform twist is zero (the control pitch itself)
};

/// Pilot controls and rotor speed. Pitch law (design §5), angles in rad:
/// theta(psi, r) = theta_0 + theta_tw(r) - A1 cos(psi) - B1 sin(psi), B1 < 0 is aft cyclic.
struct controls {
  double collective = 0;  ///< collective pitch [rad] at `reference`
  collective_reference reference = collective_reference::r75;
  double a1_cyclic = 0;  ///< lateral cyclic A1 [rad] (multiplies -cos psi)
  double b1_cyclic = 0;  ///< longitudinal cyclic B1 [rad] (multiplies -sin psi)
  /// Final rotor speed Omega [rad/s]. No default: NaN until set, and validate() says so.
  double omega = std::numeric_limits<double>::quiet_NaN();
  double spinup_time = 0;  ///< linear ramp of Omega from 0 over this time [s]; 0 = none

  /// Throws parameter_error for invalid values: a rotor speed not set, a pitch angle beyond
  /// +-90 deg (the message says radians are expected: 8 meant as degrees is 458 deg).
  void validate() const {
    check_angle(collective, "controls.collective");
    check_angle(a1_cyclic, "controls.a1_cyclic");
    check_angle(b1_cyclic, "controls.b1_cyclic");
    require(!std::isnan(omega), "controls.omega",
            "must be set: the rotor speed Omega [rad/s] has no default");
    require_positive(omega, "controls.omega");
    require_non_negative(spinup_time, "controls.spinup_time");
  }

  /// Throws parameter_error unless the angle [rad] is finite and within +-90 deg.
  static void check_angle(double v, const char* name) {
    require_finite(v, name);
    require(std::abs(v) <= 0.5 * pi, name, "must be within +-90 deg, got ", v,
            " rad = ", rad_to_deg(v), " deg: radians expected; did you pass degrees?");
  }

  /// Control pitch where the twist is zero, theta_0 [rad], for the given planform.
  double theta0(const geometry::planform& p) const {
    switch (reference) {
      case collective_reference::r75:
        return collective - p.twist(0.75 * p.radius);
      case collective_reference::root:
        return collective - p.twist(p.root_cutout);
      case collective_reference::zero_twist:
        break;
    }
    return collective;
  }

  /// Control pitch [rad] at blade azimuth psi [rad] (add the twist theta_tw(r) for a section).
  double pitch(const geometry::planform& p, double psi) const {
    return theta0(p) - a1_cyclic * std::cos(psi) - b1_cyclic * std::sin(psi);
  }

  /// Rotor speed [rad/s] at time t [s].
  double rotor_speed(double t) const {
    if (spinup_time > 0 && t < spinup_time) return omega * std::max(t, 0.0) / spinup_time;
    return omega;
  }
  /// Rotor angular acceleration [rad/s^2] at time t [s].
  double rotor_acceleration(double t) const {
    return (spinup_time > 0 && t >= 0 && t < spinup_time) ? omega / spinup_time : 0.0;
  }
  /// Reference azimuth [rad] at time t [s] (exact integral of rotor_speed from 0, not wrapped).
  double azimuth(double t) const {
    if (spinup_time > 0) {
      if (t < spinup_time) return 0.5 * omega * sq(std::max(t, 0.0)) / spinup_time;
      return 0.5 * omega * spinup_time + omega * (t - spinup_time);
    }
    return omega * t;
  }
};

/// Saves or restores controls (core/archive.hpp).
template <class Ar>
void serialize(Ar& ar, controls& c) {
  ar("collective", c.collective);
  ar("reference", c.reference);
  ar("a1_cyclic", c.a1_cyclic);
  ar("b1_cyclic", c.b1_cyclic);
  ar("omega", c.omega);
  ar("spinup_time", c.spinup_time);
}

/// Operating condition of the rotor (wind tunnel or flight), in the hub frame H conventions.
struct flight_condition {
  double speed = 0;                   ///< free-stream speed V [m/s], the air coming from the front
  double shaft_tilt = 0;              ///< alpha_s [rad], positive nose up (aft tilt)
  double density = 1.225;             ///< air density rho [kg/m^3]
  double speed_of_sound = 340.3;      ///< [m/s]
  double gravity = standard_gravity;  ///< [m/s^2], acting along -z of the shaft; 0 = no weight
  double density_ramp_time =
      0;  ///< density ramps linearly from 0 over this time [s] (seed's start-up)

  /// Throws parameter_error for invalid values.
  void validate() const {
    require_non_negative(speed, "flight_condition.speed");
    require_finite(shaft_tilt, "flight_condition.shaft_tilt");
    require(std::abs(shaft_tilt) < 0.5 * pi, "flight_condition.shaft_tilt",
            "must be within +-90 deg, got ", rad_to_deg(shaft_tilt),
            " deg: radians expected; did you pass degrees?");
    require_positive(density, "flight_condition.density");
    require_positive(speed_of_sound, "flight_condition.speed_of_sound");
    require_non_negative(gravity, "flight_condition.gravity");
    require_non_negative(density_ramp_time, "flight_condition.density_ramp_time");
  }

  /// Air velocity relative to the hub in H [m/s]: flows aft (+x) and, with aft tilt, up the shaft.
  vec3 freestream() const {
    return {speed * std::cos(shaft_tilt), 0.0, speed * std::sin(shaft_tilt)};
  }
  /// Density factor (0..1) at time t [s].
  double density_factor(double t) const {
    if (density_ramp_time > 0 && t < density_ramp_time) return std::max(t, 0.0) / density_ramp_time;
    return 1.0;
  }
  /// Advance ratio mu = V cos(alpha_s) / (Omega R) in the shaft plane.
  double advance_ratio(double omega, double radius) const {
    return speed * std::cos(shaft_tilt) / (omega * radius);
  }
};

}  // namespace azimuth

// A blade hinge at the hub (flap or lag): spring, damper, preset angle, or locked.
#pragma once

#include <string>

#include "azimuth/core/error.hpp"

namespace azimuth::blade {

/// One hinge: optional spring and viscous damper, or locked at its preset angle.
struct hinge {
  double spring = 0;    ///< rotational stiffness k [N m/rad] about the preset angle
  double damper = 0;    ///< viscous damping c [N m s/rad]
  double preset = 0;    ///< spring-neutral angle, and the angle held when locked [rad]
  bool locked = false;  ///< true: the degree of freedom is frozen at `preset`

  /// Throws parameter_error naming "<name>.<member>" for a negative or non-finite spring or
  /// damper, or a preset beyond +-90 deg.
  void validate(const std::string& name) const {
    require_non_negative(spring, name + ".spring");
    require_non_negative(damper, name + ".damper");
    require_finite(preset, name + ".preset");
    require(preset > -1.5707963267948966 && preset < 1.5707963267948966, name + ".preset",
            "must be within +-90 deg, got ", preset, " rad: radians expected");
  }
};

}  // namespace azimuth::blade

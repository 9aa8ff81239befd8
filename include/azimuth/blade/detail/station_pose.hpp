// The one fill of a section pose from a station's position, velocity and axes (both blades).
#pragma once

#include "azimuth/core/stage_types.hpp"
#include "azimuth/core/types.hpp"
#include "azimuth/geometry/planform.hpp"

namespace azimuth::blade::detail {

/// Fills the pose of station `st` driven by `d`: position [m] and velocity [m/s] in the hub frame
/// H, the unpitched section axes in H (columns: span, chord toward the leading edge, normal),
/// the pitch (control pitch of the drive plus the station's twist) and the strip's chord, width
/// and undeformed radius.
inline void fill_pose(section_pose& o, const geometry::station& st, const blade_drive& d,
                      const vec3& position, const vec3& velocity, const mat3& axes) {
  o.position = position;
  o.velocity = velocity;
  o.span = axes.col(0);
  o.chord = axes.col(1);
  o.normal = axes.col(2);
  o.pitch = d.pitch + st.twist;
  o.chord_length = st.chord;
  o.width = st.width;
  o.radius = st.r;
}

}  // namespace azimuth::blade::detail

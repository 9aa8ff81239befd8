// The undeformed reference line: segments (lines, circular arcs, linear pretwist) cut into
// elements.
#pragma once

#include "azimuth/detail/intrinsics.hpp"  // before Eigen: GCC 12's AVX-512 warnings off

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "azimuth/blade/hodges_beam/model.hpp"
#include "azimuth/core/error.hpp"

namespace azimuth::detail::beam {

/// One segment of the reference line with what is needed to evaluate it at any arc length.
struct segment_geometry {
  blade::beam_segment::shape kind = blade::beam_segment::shape::line;
  vec3 p0 = vec3::Zero();          ///< start point
  mat3 frame0 = mat3::Identity();  ///< untwisted section axes at the start (columns 1, 2, 3)
  double s0 = 0, length = 0;       ///< arc length at the start, length
  vec3 center = vec3::Zero(), axis = vec3::UnitZ();  ///< arc only
  double radius = 0;                                 ///< arc only
  double twist0 = 0, twist1 = 0;                     ///< pretwist at start and end [rad]
  int elements = 1, section = 0;

  /// Untwisted axes rotation from the start to local arc length `sigma` (identity for a line).
  mat3 transport(double sigma) const {
    if (kind == blade::beam_segment::shape::line) return mat3::Identity();
    return Eigen::AngleAxisd(sigma / radius, axis).toRotationMatrix();
  }
  /// Point at local arc length sigma in [0, length].
  vec3 position(double sigma) const {
    if (kind == blade::beam_segment::shape::line) return p0 + sigma * frame0.col(0);
    return center + transport(sigma) * (p0 - center);
  }
  /// Section axes (columns: 1 tangent, 2, 3) at sigma, pretwist included.
  mat3 frame(double sigma) const {
    const mat3 f = transport(sigma) * frame0;
    const double tw = twist0 + (twist1 - twist0) * (length > 0 ? sigma / length : 0.0);
    const double c = std::cos(tw), s = std::sin(tw);
    mat3 out;
    out.col(0) = f.col(0);
    out.col(1) = c * f.col(1) + s * f.col(2);
    out.col(2) = -s * f.col(1) + c * f.col(2);
    return out;
  }
};

/// One element: nodes n and n + 1, geometry at its midpoint.
struct element_geometry {
  int segment = 0;
  double s0 = 0, s1 = 0, length = 0;  ///< arc length of its ends, its length
  vec3 chord = vec3::Zero();          ///< undeformed x(node 2) - x(node 1)
  mat3 cab = mat3::Identity();        ///< section axes at the midpoint (columns, rotating frame)
  vec3 midpoint = vec3::Zero();       ///< undeformed point at the mid arc length
};

/// The discretized reference line.
struct reference_line {
  std::vector<segment_geometry> segments;
  std::vector<vec3> node_position;  ///< undeformed nodes, root first
  std::vector<double> node_s;       ///< arc length of each node
  std::vector<element_geometry> elements;
  double length = 0;

  /// Element containing arc length s (clamped into [0, length]) and the local coordinate
  /// xi in [0, 1] within it.
  std::pair<int, double> locate(double s) const {
    s = std::clamp(s, 0.0, length);
    auto it = std::upper_bound(node_s.begin(), node_s.end(), s);
    int e = static_cast<int>(it - node_s.begin()) - 1;
    e = std::clamp(e, 0, static_cast<int>(elements.size()) - 1);
    const auto& el = elements[e];
    return {e, std::clamp((s - el.s0) / el.length, 0.0, 1.0)};
  }
  /// Undeformed point and section axes at arc length s (exact geometry, not the chords).
  std::pair<vec3, mat3> at(double s) const {
    const auto& sg = segments[elements[locate(s).first].segment];
    const double sigma = std::clamp(s - sg.s0, 0.0, sg.length);
    return {sg.position(sigma), sg.frame(sigma)};
  }
};

/// Section axis 3 from an "up" vector made normal to the tangent t; throws naming `name` when up
/// is (nearly) along t.
inline vec3 normal_up(const vec3& up, const vec3& t, const std::string& name) {
  if (!up.allFinite() || up.norm() == 0) throw parameter_error(name, "must be a non-zero vector");
  const vec3 u = up.normalized();
  const vec3 n = u - u.dot(t) * t;
  if (n.norm() < 1e-6)
    throw parameter_error(name,
                          "is along the tangent; give a direction normal "
                          "to the reference line");
  return n.normalized();
}

/// Builds and validates the reference line of `p` (parameter_error naming `segment[k].key`).
inline reference_line build_reference_line(const blade::hodges_beam_params& p) {
  using shape = blade::beam_segment::shape;
  if (p.segments.empty()) throw parameter_error("segment", "the beam needs at least one segment");
  if (!p.origin.allFinite()) throw parameter_error("segment[0].start", "must be finite");
  reference_line line;
  vec3 start = p.origin;
  vec3 prev_up = vec3::Zero();
  double s = 0;
  line.node_position.push_back(start);
  line.node_s.push_back(0.0);
  for (std::size_t k = 0; k < p.segments.size(); ++k) {
    const auto& sg = p.segments[k];
    const std::string pre = "segment[" + std::to_string(k) + "].";
    if (sg.elements < 1)
      throw parameter_error(pre + "elements", "must be >= 1, got " + std::to_string(sg.elements));
    if (sg.section < 0 || sg.section >= static_cast<int>(p.sections.size()))
      throw parameter_error(pre + "section", "no section " + std::to_string(sg.section) + " (" +
                                                 std::to_string(p.sections.size()) + " defined)");
    require_finite(sg.twist_start, (pre + "twist_deg").c_str());
    require_finite(sg.twist_end, (pre + "twist_deg").c_str());
    segment_geometry g;
    g.kind = sg.kind;
    g.p0 = start;
    g.s0 = s;
    g.twist0 = sg.twist_start;
    g.twist1 = sg.twist_end;
    g.elements = sg.elements;
    g.section = sg.section;
    vec3 t;
    if (sg.kind == shape::line) {
      if (!sg.end.allFinite()) throw parameter_error(pre + "end", "must be finite");
      const vec3 d = sg.end - start;
      g.length = d.norm();
      if (!(g.length > 1e-12 * std::max(1.0, start.norm())))
        throw parameter_error(pre + "end",
                              "the segment has zero length (its end is its start), "
                              "so its elements would have zero length");
      t = d / g.length;
    } else {
      if (!sg.tangent.allFinite() || sg.tangent.norm() == 0)
        throw parameter_error(pre + "tangent", "must be a non-zero vector");
      if (!sg.center.allFinite()) throw parameter_error(pre + "center", "must be finite");
      if (!(sg.angle > 0) || !std::isfinite(sg.angle))
        throw parameter_error(pre + "angle_deg", "must be > 0");
      if (!(sg.angle <= 2 * pi * (1 + 1e-12)))
        throw parameter_error(pre + "angle_deg",
                              "must be in (0, 360] deg, got " +
                                  azimuth::detail::fmt(sg.angle * 180 / pi) +
                                  " deg: an arc of more than a full turn lies on itself "
                                  "(a circle is planar); use several segments for a helix");
      t = sg.tangent.normalized();
      const vec3 r = start - sg.center;
      g.radius = r.norm();
      if (!(g.radius > 0))
        throw parameter_error(pre + "center", "is the start point (zero radius)");
      if (std::abs(r.dot(t)) > 1e-6 * g.radius)
        throw parameter_error(pre + "tangent",
                              "must be perpendicular to the radius (start - center)");
      g.center = sg.center;
      g.axis = (r / g.radius).cross(t).normalized();
      g.length = g.radius * sg.angle;
    }
    vec3 up;
    if (sg.up) {
      up = normal_up(*sg.up, t, pre + "up");
    } else if (k == 0) {
      up = normal_up(std::abs(t.z()) < 0.99 ? vec3::UnitZ() : vec3::UnitX(), t, pre + "up");
    } else {
      up = normal_up(prev_up, t, pre + "up");
    }
    g.frame0.col(0) = t;
    g.frame0.col(2) = up;
    g.frame0.col(1) = up.cross(t);
    const int ne = sg.elements;
    const double h = g.length / ne;
    for (int e = 0; e < ne; ++e) {
      element_geometry el;
      el.segment = static_cast<int>(k);
      el.s0 = s + e * h;
      el.s1 = s + (e + 1) * h;
      el.length = h;
      const vec3 a = g.position(e * h), b = g.position((e + 1) * h);
      el.chord = b - a;
      el.cab = g.frame((e + 0.5) * h);
      el.midpoint = g.position((e + 0.5) * h);
      line.elements.push_back(el);
      line.node_position.push_back(b);
      line.node_s.push_back(el.s1);
    }
    prev_up = g.transport(g.length) * g.frame0.col(2);
    start = g.position(g.length);
    s += g.length;
    line.node_s.back() = s;
    line.segments.push_back(g);
  }
  line.length = s;
  return line;
}

}  // namespace azimuth::detail::beam

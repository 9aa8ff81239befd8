// Immutable description of a Hodges beam: sections, reference line, end conditions, loads, frame.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "azimuth/core/error.hpp"
#include "azimuth/core/types.hpp"
#include "azimuth/detail/config.hpp"

namespace azimuth::blade {

/// 6x6 matrix (section stiffness, compliance, mass per unit length).
using mat6 = Eigen::Matrix<double, 6, 6>;
/// 6-vector (force and moment, strain and curvature, velocity and angular velocity).
using vec6 = Eigen::Matrix<double, 6, 1>;

/// Cross-section properties per unit length, in the section axes (1 along the reference line,
/// 2 and 3 in the section; docs/theory_beam.md §1). Units: any consistent set (SI in the library).
struct beam_section {
  /// Compliance S: [gamma; kappa] = S [F; M] (strain, curvature from force, moment). Zero rows
  /// and columns are allowed (rigid components, e.g. an inextensible beam).
  mat6 compliance = mat6::Zero();
  /// Mass matrix mu per unit length: [P; H] = mu [V; Omega] (momenta from the velocities of the
  /// reference point, section axes). Symmetric positive semi-definite.
  mat6 mass = mat6::Zero();

  /// From a symmetric positive-definite stiffness K = S^-1 (throws parameter_error naming
  /// `name` if K is not).
  static beam_section from_stiffness(const mat6& stiffness, const mat6& mass,
                                     const std::string& name = "stiffness");
  /// Diagonal stiffness EA, GA2, GA3, GJ, EI2, EI3 (each > 0) [N, N, N, N m^2, N m^2, N m^2], mass
  /// per unit length m [kg/m] and mass moments of inertia per unit length i1, i2, i3 [kg m] about
  /// the section axes through the reference point (no offset of the centre of mass).
  static beam_section diagonal(double ea, double ga2, double ga3, double gj, double ei2, double ei3,
                               double mass_per_length, const vec3& inertia);
  /// Mass matrix of a section with mass m per unit length, centre of mass at (0, x2, x3) in the
  /// section axes and inertia tensor i (3x3, about the reference point) per unit length.
  static mat6 mass_matrix(double mass_per_length, const vec3& center_of_mass, const mat3& inertia);
};

/// One piece of the undeformed reference line. Each segment starts where the previous ended.
struct beam_segment {
  enum class shape { line, arc };
  shape kind = shape::line;
  vec3 end = vec3::UnitX();      ///< line: end point [m]
  vec3 tangent = vec3::UnitX();  ///< arc: unit tangent at its start
  vec3 center = vec3::Zero();    ///< arc: centre of curvature [m]
  double angle = 0;              ///< arc: swept angle [rad], > 0
  int elements = 1;              ///< number of equal elements (>= 1)
  double twist_start = 0;        ///< pretwist at the start [rad], right-handed about axis 1
  double twist_end = 0;          ///< pretwist at the end [rad] (linear in between)
  /// Section axis 3 before twist (made normal to the tangent). Default: the previous segment's
  /// (transported along the line), for the first segment +z (or +x if the tangent is along z).
  std::optional<vec3> up;
  int section = 0;  ///< index into hodges_beam_params::sections
};

/// Which of the six components at a beam end are prescribed kinematically (the others are loads).
/// Components 0-2: displacement along the columns of `translation_axes`; 3-5: rotation parameter
/// components along the columns of `rotation_axes` (global axes of the rotating frame).
struct end_condition {
  std::array<bool, 6> prescribed{};          ///< true: kinematic (a reaction is solved for)
  mat3 translation_axes = mat3::Identity();  ///< orthonormal basis, columns
  mat3 rotation_axes = mat3::Identity();     ///< orthonormal basis, columns
  /// Prescribed values of the kinematic components: displacement [m] along the translation axes,
  /// Wiener-Milenkovic parameters along the rotation axes (4 tan(phi/4) for a rotation phi about
  /// one axis). Ignored for load components.
  std::array<double, 6> value{};

  /// All six components prescribed at zero (cantilever root).
  static end_condition clamped();
  /// Nothing prescribed.
  static end_condition free();
  /// Displacements prescribed, rotations free.
  static end_condition pinned();
  /// Displacements and rotations prescribed except rotation about each of `axes` (one or two
  /// unit vectors, global; two must be perpendicular). With two axes the third rotation parameter
  /// component (along axes[0] x axes[1]) is held at zero.
  static end_condition hinged(std::span<const vec3> axes);
  /// Number of prescribed components.
  int count() const {
    int n = 0;
    for (bool p : prescribed) n += p;
    return n;
  }
};

/// A concentrated load at a node, global axes of the rotating frame.
struct point_load {
  int node = 0;                ///< node index, 0 = root
  vec3 force = vec3::Zero();   ///< [N]
  vec3 moment = vec3::Zero();  ///< [N m]
  bool follower = false;       ///< true: rotates with the node's section (given undeformed)
};

/// A load per unit length over [s_begin, s_end] of the reference line (arc length from the root).
struct distributed_load {
  double s_begin = 0;          ///< [m]
  double s_end = 0;            ///< [m]; s_end <= s_begin means "to the tip"
  vec3 force = vec3::Zero();   ///< [N/m], global axes (follower: in the undeformed orientation)
  vec3 moment = vec3::Zero();  ///< [N m/m]
  bool follower = false;       ///< true: rotates with the section
};

/// Everything that defines a beam (immutable once the beam is built).
struct hodges_beam_params {
  vec3 origin = vec3::Zero();          ///< start of the reference line [m]
  std::vector<beam_segment> segments;  ///< root first
  std::vector<beam_section> sections;  ///< referenced by beam_segment::section
  end_condition root = end_condition::clamped();
  end_condition tip = end_condition::free();
  std::vector<point_load> point_loads;
  std::vector<distributed_load> distributed_loads;
  /// Angular velocity of the frame the beam is described in (the rotating hub frame), constant
  /// unless a drive overrides it [rad/s], about the origin of that frame.
  vec3 omega = vec3::Zero();
  vec3 gravity = vec3::Zero();  ///< gravitational acceleration in the rotating frame [m/s^2]
};

}  // namespace azimuth::blade

#if !defined(AZIMUTH_BEAM_SEPARATE_COMPILATION)
#include "azimuth/blade/hodges_beam/detail/model.hxx"
#endif

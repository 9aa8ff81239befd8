// Plain value types that cross the stages of a time step: section poses, section loads, snapshots.
#pragma once

#include <vector>

#include "azimuth/core/types.hpp"

namespace azimuth {

/// Kinematics of one aerodynamic station of one blade, all in the hub frame H
/// (non-rotating, shaft-fixed: x aft toward psi = 0, y toward psi = 90 deg, z up the shaft).
struct section_pose {
  vec3 position = vec3::Zero();  ///< aerodynamic reference point (quarter chord) [m]
  vec3 velocity =
      vec3::Zero();            ///< velocity of that point seen in H (rotation + blade motion) [m/s]
  vec3 span = vec3::UnitX();   ///< unit spanwise axis, outboard
  vec3 chord = vec3::UnitY();  ///< unit chordwise axis toward the leading edge, before pitch
  vec3 normal = vec3::UnitZ();  ///< unit normal, span x chord (up for an unflapped blade)
  double pitch = 0;             ///< geometric pitch about the span axis, nose up [rad]
  double chord_length = 0;      ///< chord c [m]
  double width = 0;             ///< spanwise width dr that this station represents [m]
  double radius = 0;            ///< undeformed radial coordinate r from the rotor axis [m]
};

/// Aerodynamic load on one station, per unit span, in the hub frame H.
struct section_load {
  vec3 force = vec3::Zero();      ///< force per unit span [N/m]
  vec3 moment = vec3::Zero();     ///< pitching moment per unit span about the reference point [N]
  double gamma = 0;               ///< bound circulation, Kutta-Joukowski 1/2 U c CL [m^2/s]
  double alpha = 0;               ///< angle of attack [rad], wrapped into [-pi, pi)
  double mach = 0;                ///< section Mach number [-]
  double cl = 0, cd = 0, cm = 0;  ///< airfoil coefficients [-]
  double ut = 0;                  ///< tangential velocity, positive toward the trailing edge [m/s]
  double up = 0;                  ///< perpendicular velocity, positive down through the blade [m/s]
  vec3 induced = vec3::Zero();    ///< wake-induced velocity used at this station (H frame) [m/s]
};

/// Saves or restores a section pose (core/archive.hpp).
template <class Ar>
void serialize(Ar& ar, section_pose& p) {
  ar("position", p.position);
  ar("velocity", p.velocity);
  ar("span", p.span);
  ar("chord", p.chord);
  ar("normal", p.normal);
  ar("pitch", p.pitch);
  ar("chord_length", p.chord_length);
  ar("width", p.width);
  ar("radius", p.radius);
}

/// Saves or restores a section load (core/archive.hpp).
template <class Ar>
void serialize(Ar& ar, section_load& l) {
  ar("force", l.force);
  ar("moment", l.moment);
  ar("gamma", l.gamma);
  ar("alpha", l.alpha);
  ar("mach", l.mach);
  ar("cl", l.cl);
  ar("cd", l.cd);
  ar("cm", l.cm);
  ar("ut", l.ut);
  ar("up", l.up);
  ar("induced", l.induced);
}

/// Drive of one blade at one instant: where the hub puts it and how the swashplate pitches it.
struct blade_drive {
  double psi = 0;             ///< blade azimuth [rad], 0 aft, increasing with rotation
  double omega = 0;           ///< rotor speed [rad/s]
  double omega_dot = 0;       ///< rotor angular acceleration [rad/s^2]
  double pitch = 0;           ///< control pitch where the twist is zero (collective + cyclic) [rad]
  double density_factor = 1;  ///< factor on air density (start-up ramp), 0..1
  double gravity = 0;         ///< acceleration of gravity along -z of the hub frame [m/s^2]
};

/// What a blade observable means to the rotor as a whole, for the analyses that need one
/// particular motion whatever the blade model (the trim to flapping targets, the tip-path plane,
/// the reports): the blade's flap angle at the root (positive up, whose first harmonics tilt the
/// tip-path plane), its lead-lag angle at the root (positive against the rotation), or anything
/// else the model reports.
enum class observable_role { other, flapping, lead_lag };

/// One scalar a blade model reports to the analysis (harmonics, periodicity, divergence guard).
/// Values are dimensionless: angles in rad, deflections as fractions of the rotor radius R, so
/// that one periodicity tolerance applies to all of them.
struct observable_info {
  const char* name;  ///< identifier used in reports and CSV columns, e.g. "flap"
  bool angle;        ///< true: an angle [rad] (reported in degrees); false: a fraction of R
  double limit;      ///< |value| beyond this is a runaway: the run stops with divergence_error
  observable_role role = observable_role::other;  ///< what it means to the rotor
};

/// Geometry and loads of one blade at one instant.
struct blade_snapshot {
  std::vector<section_pose> poses;
  std::vector<section_load> loads;
};

/// What the wake sees of the rotor at one instant (hub frame H).
struct rotor_snapshot {
  double time = 0;                 ///< [s]
  double omega = 0;                ///< rotor speed [rad/s]
  double radius = 0;               ///< rotor radius R [m]
  int number_of_blades = 0;        ///< N_b
  double density = 0;              ///< air density actually in effect (after ramps) [kg/m^3]
  vec3 freestream = vec3::Zero();  ///< air velocity relative to the hub, in H [m/s]
  double thrust = 0;               ///< rotor thrust along +z_H [N]
  std::vector<blade_snapshot> blades;
};

/// Saves or restores a blade's snapshot (core/archive.hpp).
template <class Ar>
void serialize(Ar& ar, blade_snapshot& b) {
  ar("poses", b.poses);
  ar("loads", b.loads);
}

/// Saves or restores a rotor snapshot (core/archive.hpp).
template <class Ar>
void serialize(Ar& ar, rotor_snapshot& s) {
  ar("time", s.time);
  ar("omega", s.omega);
  ar("radius", s.radius);
  ar("number_of_blades", s.number_of_blades);
  ar("density", s.density);
  ar("freestream", s.freestream);
  ar("thrust", s.thrust);
  ar("blades", s.blades);
}

}  // namespace azimuth

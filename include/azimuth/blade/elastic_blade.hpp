// Elastic rotor blade: the Hodges beam as a blade model of the rotor (hinged or hingeless root).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "azimuth/blade/concepts.hpp"
#include "azimuth/blade/detail/station_pose.hpp"
#include "azimuth/blade/hinge.hpp"
#include "azimuth/blade/hodges_beam/hodges_beam.hpp"
#include "azimuth/core/error.hpp"
#include "azimuth/core/stage_types.hpp"
#include "azimuth/core/transforms.hpp"
#include "azimuth/geometry/planform.hpp"
#include "azimuth/integrate/concepts.hpp"
#include "azimuth/integrate/generalized_alpha.hpp"

namespace azimuth::blade {

/// How an elastic blade is held at the hub.
enum class blade_root {
  hinged,  ///< articulated: coincident flap and lag hinges at the root offset, pitch held
  clamped  ///< hingeless: clamped at the root offset
};

/// Cross-section of an elastic blade along the span: stiffness and inertia per unit length as
/// functions of the radius r [m] (a number is a constant), in the blade's section axes (1 span,
/// 2 chord toward the leading edge, 3 normal, before pitch and twist: the structural axes do
/// not follow the pitch, docs/elastic_blade.md). Evaluated at each element's midpoint. The names
/// are those of the beam's case files (docs/beam_cases.md): bending about axis 2 is flap, about
/// axis 3 lag.
struct elastic_blade_section {
  geometry::radial_function ea = 1e7;   ///< axial stiffness EA [N]
  geometry::radial_function ga2 = 1e7;  ///< shear stiffness along axis 2 (chordwise) GA2 [N]
  geometry::radial_function ga3 = 1e7;  ///< shear stiffness along axis 3 (normal) GA3 [N]
  geometry::radial_function gj = 20;    ///< torsional stiffness GJ [N m^2]
  geometry::radial_function ei2 = 30;   ///< flapwise bending stiffness EI2 [N m^2]
  geometry::radial_function ei3 = 300;  ///< lagwise bending stiffness EI3 [N m^2]
  /// Mass per unit length m [kg/m] (must be > 0 at every element: every node carries mass).
  geometry::radial_function mass_per_length = 0.2;
  /// Mass moments of inertia per unit length about the section axes 1, 2, 3 [kg m], each > 0.
  std::array<geometry::radial_function, 3> inertia{6e-5, 6e-7, 6e-5};
};

/// Parameters of an elastic blade (immutable model).
struct elastic_blade_params {
  geometry::planform planform;  ///< aerodynamic geometry: R, cut-out, chord, twist, stations
  blade_root root = blade_root::hinged;
  double root_offset = 0;  ///< radius of the hinges or of the clamp, e [m], 0 <= e < r_0
  int elements = 16;       ///< beam elements from the root to the tip (equal lengths)
  elastic_blade_section section;
  double stiffness_scale = 1;  ///< factor on every stiffness of `section` (1: as given)
  /// Hinged root: the flap hinge (about the rotating frame's y axis at the root) and the lag
  /// hinge (about the blade's normal there), each with an optional spring [N m/rad] about its
  /// preset angle, a viscous damper [N m s/rad], or locked. `flap.preset` is the precone
  /// [rad]: the undeformed blade is coned by it (the flap spring's neutral angle, the angle a
  /// locked flap holds), as is a clamped blade. Springs and dampers need a hinged root; the lag
  /// preset must be 0 (a blade swept in the plane of rotation is not modelled).
  hinge flap, lag;
  double omega = 1;     ///< nominal rotor speed [rad/s]: the beam's scales, the rest state
  bool gravity = true;  ///< include the blade weight (g from the drive)
};

/// An elastic rotor blade on Hodges' geometrically exact beam (blade/hodges_beam), in the frame
/// rotating with the blade at psi: x outboard along the undeformed blade, y toward the leading
/// edge (the direction of rotation), z up the shaft. The reference line is the quarter-chord
/// line from the root offset e to the tip; the aerodynamic stations act on it as strips of the
/// planform's widths. The control pitch and the built-in twist enter the aerodynamics only (the
/// sections' structural axes are those of the unpitched blade); the elastic twist turns the
/// deformed section axes, so it adds to the pitch the loads see.
///
/// Observables (rotor_solver's periodicity test and divergence guard):
///  - `flap`, `lag` [rad]: hinged root, the angles of the root section (the hinge angles, beta
///    up, zeta against the rotation, as blade::rigid_hinged); clamped root, those of the line from
///    the root to the tip (the angles of the equivalent rigid blade);
///  - `tip_flap`, `tip_lag` [fraction of R]: the elastic tip deflection away from the straight
///    line of the root section, along its normal and against the rotation;
///  - `tip_twist` [rad]: the elastic twist of the tip section relative to the root section.
class elastic_blade {
 public:
  /// The beam's state and whether its rates have been made consistent (start_transient).
  struct state {
    hodges_beam::state beam;
    bool started = false;
  };

  /// Needs an implicit second-order scheme (integrate::implicit_second_order_integrator).
  using integrator_kind = integrate::implicit_second_order_kind;

  static constexpr std::array<observable_info, 5> observables{
      {{"flap", true, 0.5 * pi, observable_role::flapping},
       {"lag", true, 0.5 * pi, observable_role::lead_lag},
       {"tip_flap", false, 1.0},
       {"tip_lag", false, 1.0},
       {"tip_twist", true, 0.5 * pi}}};
  /// What else can make the beam run away (the solver's divergence message).
  static constexpr std::string_view divergence_hint =
      "a stiffness too low for the loads, a hinged root without a lag damper, too long a time "
      "step for the beam's Newton solve";

  /// Scratch of a rotor of these blades: each blade's beam workspace, every blade's poses and
  /// loads (what the loads callable takes), the drives.
  struct workspace {
    std::vector<hodges_beam::workspace> beam;
    std::vector<std::vector<section_pose>> poses;
    std::vector<std::vector<section_load>> loads;
  };

  /// Builds and validates the blade (parameter_error naming the parameter).
  explicit elastic_blade(elastic_blade_params p)
      : p_(validated(std::move(p))), stations_(p_.planform.make_stations()), beam_(make_beam(p_)) {}

  const elastic_blade_params& params() const noexcept { return p_; }
  const hodges_beam& beam() const noexcept { return beam_; }
  std::size_t section_count() const noexcept { return stations_.size(); }
  const geometry::planform& planform() const noexcept { return p_.planform; }
  const std::vector<geometry::station>& stations() const noexcept { return stations_; }

  /// Undeformed, at rest in the frame rotating at the nominal speed (rates made consistent by
  /// the first advance).
  state initial_state() const { return {beam_.rest_state(), false}; }

  /// Scratch for nb blades.
  workspace make_workspace(int nb) const {
    const auto n = static_cast<std::size_t>(std::max(nb, 0));
    workspace ws;
    std::vector<load_station> ls;
    for (const auto& st : stations_) ls.push_back({st.r - p_.root_offset, st.width});
    if (hinged()) ls.push_back(root_station());
    for (std::size_t k = 0; k < n; ++k) ws.beam.push_back(beam_.make_workspace(ls));
    ws.poses.assign(n, std::vector<section_pose>(stations_.size()));
    ws.loads.assign(n, std::vector<section_load>(stations_.size()));
    return ws;
  }

  /// Observables of a state (see the class comment).
  std::array<double, 5> observe(const state& s) const {
    const line_point root = beam_.at(s.beam, 0.0), tip = beam_.at(s.beam, beam_.length());
    const mat3& ra = root.axes;
    const vec3 dir = hinged() ? vec3(ra.col(0)) : vec3((tip.position - root.position).normalized());
    const auto [beta, zeta] = hinge_angles(dir);
    const vec3 dev = tip.position - (root.position + beam_.length() * ra.col(0));
    const mat3 rel = ra.transpose() * tip.axes;
    const double rr = p_.planform.radius;
    return {beta, zeta, dev.dot(ra.col(2)) / rr, -dev.dot(ra.col(1)) / rr,
            std::atan2(rel(2, 1), rel(1, 1))};
  }

  /// Section poses in the hub frame H for a state and drive.
  void poses(const state& s, const blade_drive& d, std::vector<section_pose>& out) const {
    out.resize(stations_.size());
    const mat3 rz = rotation_z(d.psi);
    const mat3 corr = root_correction(beam_.at(s.beam, 0.0).axes);
    for (std::size_t k = 0; k < stations_.size(); ++k) {
      const line_point lp = beam_.at(s.beam, stations_[k].r - p_.root_offset);
      set_pose(rz, corr, lp.position, lp.axes, lp.velocity, d, k, out[k]);
    }
  }

  /// Advances every blade from t to t + dt by one step of the implicit scheme (generalized-alpha
  /// of the beam, hodges_beam::step), blade after blade. The loads callable is evaluated at every
  /// Newton iterate of a blade, at that iterate's poses (t + alpha_f dt), so the aerodynamic
  /// damping is implicit; the other blades' poses in that evaluation are those of their last
  /// evaluation (blades before k at their last iterate of this step, blades after k at t), which
  /// a frozen inflow does not depend on. The first advance makes each blade's rates consistent
  /// with its loads (hodges_beam::start_transient). Throws divergence_error naming the blade.
  template <class DriveFn, class LoadFn, integrate::implicit_second_order_integrator Integrator>
  void advance(std::span<state> s, workspace& ws, double t, double dt, DriveFn&& drive,
               LoadFn&& loads, Integrator& integ) const {
    const std::size_t nb = s.size();
    if (ws.beam.size() != nb) ws = make_workspace(static_cast<int>(nb));
    transient_settings ts;
    ts.rho_inf = integ.rho_inf;
    ts.reuse_jacobian = integ.reuse_jacobian;
    ts.newton.tolerance = integ.tolerance;
    ts.newton.max_iterations = integ.max_iterations;
    for (std::size_t k = 0; k < nb; ++k) poses(s[k], drive(static_cast<int>(k), t), ws.poses[k]);
    for (std::size_t k = 0; k < nb; ++k) {
      const int kb = static_cast<int>(k);
      auto beam_drive_at = [&](double tt) { return to_beam_drive(drive(kb, tt)); };
      auto station_loads = [&](double tt, std::span<const station_pose> sp,
                               std::span<station_load> out) {
        const blade_drive d = drive(kb, tt);
        const mat3 rz = rotation_z(d.psi);
        const std::size_t ns = stations_.size();
        const mat3 corr = root_correction(hinged() ? sp[ns].axes : mat3(mat3::Identity()));
        for (std::size_t j = 0; j < ns; ++j)
          set_pose(rz, corr, sp[j].position, sp[j].axes, sp[j].velocity, d, j, ws.poses[k][j]);
        loads(tt, std::span<const std::vector<section_pose>>(ws.poses),
              std::span<std::vector<section_load>>(ws.loads));
        const mat3 rzt = rz.transpose();
        for (std::size_t j = 0; j < stations_.size(); ++j) {
          out[j].force = rzt * ws.loads[k][j].force;
          out[j].moment = rzt * ws.loads[k][j].moment;
        }
        if (hinged()) hinge_loads(sp[ns], d, out[ns]);
      };
      try {
        s[k].beam.time = t;
        if (!s[k].started) {
          beam_.start_transient(s[k].beam, ws.beam[k], beam_drive_at, station_loads);
          s[k].started = true;
        }
        beam_.step(s[k].beam, ws.beam[k], dt, beam_drive_at, station_loads, ts);
      } catch (const divergence_error& e) {
        throw divergence_error("elastic_blade: blade " + std::to_string(k + 1) + ": " + e.what());
      }
      if (!s[k].beam.x.allFinite())
        throw divergence_error("elastic_blade: non-finite state of blade " + std::to_string(k + 1) +
                               " at t = " + azimuth::detail::fmt(t + dt) +
                               " s; reduce the time step or check the loads");
    }
  }

 private:
  static elastic_blade_params validated(elastic_blade_params p) {
    p.planform.validate();
    require_non_negative(p.root_offset, "elastic_blade_params.root_offset");
    require(p.root_offset < p.planform.root_cutout || p.root_offset == 0,
            "elastic_blade_params.root_offset", "the root offset ", p.root_offset,
            " m must be inside the root cut-out ", p.planform.root_cutout, " m");
    require(p.elements >= 2 && p.elements <= 10000, "elastic_blade_params.elements",
            "must be in [2, 10000], got ", p.elements);
    require_positive(p.stiffness_scale, "elastic_blade_params.stiffness_scale");
    require_positive(p.omega, "elastic_blade_params.omega");
    p.flap.validate("elastic_blade_params.flap");
    p.lag.validate("elastic_blade_params.lag");
    require(p.lag.preset == 0, "elastic_blade_params.lag.preset",
            "must be 0 (an elastic blade swept in the plane of rotation is not modelled), got ",
            p.lag.preset);
    if (p.root == blade_root::clamped)
      for (const auto* h : {&p.flap, &p.lag})
        require(h->spring == 0 && h->damper == 0,
                h == &p.flap ? "elastic_blade_params.flap" : "elastic_blade_params.lag",
                "a spring or damper acts at a hinge: the blade's root is clamped");
    const auto& c = p.section;
    using named = std::pair<const geometry::radial_function*, const char*>;
    for (const auto& [f, name] :
         std::initializer_list<named>{{&c.ea, "ea"},
                                      {&c.ga2, "ga2"},
                                      {&c.ga3, "ga3"},
                                      {&c.gj, "gj"},
                                      {&c.ei2, "ei2"},
                                      {&c.ei3, "ei3"},
                                      {&c.mass_per_length, "mass_per_length"},
                                      {&c.inertia[0], "inertia[0]"},
                                      {&c.inertia[1], "inertia[1]"},
                                      {&c.inertia[2], "inertia[2]"}})
      f->validate(std::string("elastic_blade_params.section.") + name);
    return p;
  }

  bool hinged() const noexcept {
    return p_.root == blade_root::hinged && !(p_.flap.locked && p_.lag.locked);
  }

  // The undeformed blade's unit axis (coned by the precone) and normal, rotating frame.
  static vec3 blade_axis(const elastic_blade_params& p) {
    return vec3(std::cos(p.flap.preset), 0, std::sin(p.flap.preset));
  }
  static vec3 blade_normal(const elastic_blade_params& p) {
    return vec3(-std::sin(p.flap.preset), 0, std::cos(p.flap.preset));
  }

  static hodges_beam make_beam(const elastic_blade_params& p) {
    const double e = p.root_offset, len = p.planform.radius - e, s = p.stiffness_scale;
    const auto& c = p.section;
    const vec3 axis = blade_axis(p), normal = blade_normal(p);
    hodges_beam_params bp;
    bp.origin = vec3(e, 0, 0);
    const std::string name = "elastic_blade_params.section.";
    auto positive = [&](const geometry::radial_function& f, double rm, const char* key) {
      const double v = f(rm);
      require(v > 0 && std::isfinite(v), name + key, "must be > 0 along the beam, got ", v,
              " at r = ", rm, " m");
      return v;
    };
    for (int i = 0; i < p.elements; ++i) {
      const double rm = e + (i + 0.5) * len / p.elements;
      beam_segment sg;
      sg.end = bp.origin + (i + 1) * len / p.elements * axis;
      sg.elements = 1;
      sg.up = normal;
      sg.section = i;
      bp.segments.push_back(sg);
      const vec3 inertia(positive(c.inertia[0], rm, "inertia[0]"),
                         positive(c.inertia[1], rm, "inertia[1]"),
                         positive(c.inertia[2], rm, "inertia[2]"));
      bp.sections.push_back(
          beam_section::diagonal(s * positive(c.ea, rm, "ea"), s * positive(c.ga2, rm, "ga2"),
                                 s * positive(c.ga3, rm, "ga3"), s * positive(c.gj, rm, "gj"),
                                 s * positive(c.ei2, rm, "ei2"), s * positive(c.ei3, rm, "ei3"),
                                 positive(c.mass_per_length, rm, "mass_per_length"), inertia));
    }
    const bool flap_free = !p.flap.locked, lag_free = !p.lag.locked;
    if (p.root == blade_root::hinged && (flap_free || lag_free)) {
      std::vector<vec3> axes;
      if (flap_free) axes.push_back(vec3::UnitY());
      if (lag_free) axes.push_back(normal);
      bp.root = end_condition::hinged(axes);
    } else {
      bp.root = end_condition::clamped();
    }
    bp.omega = vec3(0, 0, p.omega);
    return hodges_beam(std::move(bp));
  }

  // Hinged root: the hinge springs and dampers as a moment on the root strip [0, w] (rotating
  // frame): flap about y, lag about the undeformed blade's normal n, each k (angle - preset) +
  // c rate against the motion (rates relative to the frame's rotation). Evaluated at every
  // Newton iterate with the loads (not in the beam's Jacobian).
  void hinge_loads(const station_pose& root, const blade_drive& d, station_load& out) const {
    const auto [beta, zeta] = hinge_angles(root.axes.col(0));
    const vec3 rate = root.angular_velocity - vec3(0, 0, d.omega);
    const vec3 y = vec3::UnitY(), n = blade_normal(p_);
    // beta up is a rotation about -y, zeta (against the rotation) about -n: the restoring moments
    // are along +y and +n
    vec3 m = vec3::Zero();
    if (!p_.flap.locked)
      m += (p_.flap.spring * (beta - p_.flap.preset) - p_.flap.damper * rate.dot(y)) * y;
    if (!p_.lag.locked)
      m += (p_.lag.spring * (zeta - p_.lag.preset) - p_.lag.damper * rate.dot(n)) * n;
    out.force = vec3::Zero();
    out.moment = m / root_strip();
  }

  // Hinged root: a load station at the hinge (its pose is the root section's; the lag damper's
  // moment acts on its strip [0, w], w a tenth of the first element).
  double root_strip() const { return 0.1 * beam_.length() / p_.elements; }
  load_station root_station() const { return {0.0, 2 * root_strip()}; }

  // Flap beta (up) and lag zeta (against the rotation) of a flap hinge followed by a lag hinge
  // that turn the x axis into `dir` (rotating frame): dir = (cos b cos z, -sin z, sin b cos z).
  static std::pair<double, double> hinge_angles(const vec3& dir) {
    return {std::atan2(dir.z(), dir.x()), -std::asin(std::clamp(dir.y(), -1.0, 1.0))};
  }

  // The aerodynamic axes of a hinged blade are those of the hinge chain of blade::rigid_hinged
  // (flap hinge, then lag hinge, then the pitch bearing): the beam's two-axis hinge holds its
  // third Wiener-Milenkovic component instead, which turns the root section about the span by
  // about beta zeta / 2 more. `corr` = R_chain(beta, zeta) R_root^T turns the beam's section axes
  // into the chain's (a rotation about the root span axis; identity for a clamped root).
  mat3 root_correction(const mat3& root_axes) const {
    if (!hinged()) return mat3::Identity();
    const auto [beta, zeta] = hinge_angles(root_axes.col(0));
    return mat3(rotation_y(-beta) * rotation_z(-zeta)) * root_axes.transpose();
  }

  beam_drive to_beam_drive(const blade_drive& d) const {
    beam_drive b;
    b.omega = vec3(0, 0, d.omega);
    b.omega_dot = vec3(0, 0, d.omega_dot);
    b.gravity = p_.gravity ? vec3(0, 0, -d.gravity) : vec3::Zero();
    return b;
  }

  // A station's pose in H from the beam's rotating-frame position, deformed axes (columns: span,
  // chord, normal before pitch) turned by the root correction, and inertial velocity.
  void set_pose(const mat3& rz, const mat3& corr, const vec3& position, const mat3& axes,
                const vec3& velocity, const blade_drive& d, std::size_t k, section_pose& o) const {
    detail::fill_pose(o, stations_[k], d, rz * position, rz * velocity, rz * corr * axes);
  }

  elastic_blade_params p_;
  std::vector<geometry::station> stations_;
  hodges_beam beam_;
};

static_assert(blade_model<elastic_blade>);

/// Saves or restores a beam state (core/archive.hpp): the unknowns, their rates, time, load
/// factor and work.
template <class Ar>
void serialize(Ar& ar, hodges_beam::state& s) {
  ar("x", s.x);
  ar("x_dot", s.x_dot);
  ar("time", s.time);
  ar("load_factor", s.load_factor);
  ar("work", s.work);
}

/// Saves or restores an elastic blade's state (core/archive.hpp). The beam's workspace (the
/// modified Newton's factorization kept across steps) is scratch: a resumed run refactorizes,
/// so it continues within the Newton tolerance rather than to round-off.
template <class Ar>
void serialize(Ar& ar, elastic_blade::state& s) {
  ar("beam", s.beam);
  ar("started", s.started);
}

}  // namespace azimuth::blade

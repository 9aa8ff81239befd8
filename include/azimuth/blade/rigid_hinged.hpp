// Rigid articulated blade: nonlinear flap and lead-lag hinge dynamics derived by Lagrange.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "azimuth/blade/concepts.hpp"
#include "azimuth/blade/detail/station_pose.hpp"
#include "azimuth/blade/hinge.hpp"
#include "azimuth/core/error.hpp"
#include "azimuth/core/stage_types.hpp"
#include "azimuth/core/transforms.hpp"
#include "azimuth/geometry/planform.hpp"
#include "azimuth/integrate/concepts.hpp"

namespace azimuth::blade {

/// Mass moments of the part of the blade outboard of a hinge (about that hinge).
struct mass_moments {
  double mass = 0;           ///< M = integral m dr [kg]
  double first_moment = 0;   ///< S = integral m (r - e) dr [kg m]
  double second_moment = 0;  ///< I = integral m (r - e)^2 dr [kg m^2]
};

/// Parameters of the rigid hinged blade (immutable model).
struct rigid_hinged_params {
  geometry::planform planform;  ///< aerodynamic geometry
  geometry::hub hub;            ///< hinge offsets (flap at e_beta, lag at e_zeta >= e_beta)
  /// Mass per unit length m(r) [kg/m] between `mass_start` and the tip.
  geometry::radial_function mass_per_length = geometry::radial_function::constant(0.0);
  double mass_start = 0;  ///< where the blade mass starts [m]; clipped to the lag hinge
  /// Optional measured first moment S_beta about the flap hinge [kg m] (e.g. Harris's "weight
  /// moment"); replaces the value integrated from mass_per_length.
  std::optional<double> flap_first_moment;
  /// Optional measured flap inertia I_beta about the flap hinge [kg m^2].
  std::optional<double> flap_inertia;
  hinge flap;           ///< flap hinge (beta positive up)
  hinge lag;            ///< lag hinge (zeta positive lag, against the rotation)
  bool gravity = true;  ///< include the blade weight (g from the drive)
};

/// Rigid blade on a flap hinge at e_beta followed by a lag hinge at e_zeta (>= e_beta).
///
/// Kinematic chain, rotating hub frame -> section (design §5, docs/theory_rigid_blade.md):
///   rot_z(psi) trans_x(e_beta) rot_y(-beta) trans_x(e_zeta - e_beta) rot_z(-zeta) rot_x(theta)
///   trans_x(r - e_zeta).
/// Equations of motion by Lagrange for the distributed mass outboard of the lag hinge, with
/// M, S, I its mass moments about the lag hinge and a = e_zeta - e_beta:
///   m_bb beta'' - 2 K sin(z) beta' zeta' - 2 Omega K sin(b) cos(z) zeta'
///     + Omega^2 [sin(b) cos(b) m_bb + e_beta sin(b) P] - Omega' K sin(b) sin(z)
///     + g cos(b) P + k_b (beta - beta_p) + c_b beta' = Q_beta
///   I zeta'' + K sin(z) beta'^2 + 2 Omega K sin(b) cos(z) beta'
///     + Omega^2 sin(z) [S a cos^2(b) + S e_beta cos(b) - I cos(z) sin^2(b)]
///     - Omega' [I cos(b) + S a cos(b) cos(z) + S e_beta cos(z)]
///     - g S sin(b) sin(z) + k_z (zeta - zeta_p) + c_z zeta' = Q_zeta
/// with m_bb = I cos^2 z + M a^2 + 2 S a cos z, K = I cos z + S a, P = M a + S cos z, and the
/// generalized forces Q from the virtual work of the section loads. For small angles and no
/// spring: I_b (beta'' + nu_b^2 Omega^2 beta - 2 Omega beta zeta') = M_beta - g S_b and
/// I (zeta'' + nu_z^2 Omega^2 zeta + 2 Omega beta beta') = M_zeta (physics.md §2).
class rigid_hinged {
 public:
  /// (beta [rad], beta_dot [rad/s], zeta [rad], zeta_dot [rad/s]).
  using state = std::array<double, 4>;

  /// Needs an explicit one-step ODE integrator (integrate::ode_integrator).
  using integrator_kind = integrate::explicit_ode_kind;

  /// What the analysis reports: the flap and lag hinge angles [rad]. A hinge past +-90 deg is a
  /// runaway (the rotor would fold).
  static constexpr std::array<observable_info, 2> observables{
      {{"flap", true, 0.5 * pi, observable_role::flapping},
       {"lag", true, 0.5 * pi, observable_role::lead_lag}}};
  /// What else can make a hinge run away (the solver's divergence message).
  static constexpr std::string_view divergence_hint =
      "a free hinge without spring or damper (a lag hinge needs a damper), a locked degree of "
      "freedom with too light a blade, an inertia inconsistent with the blade's mass";

  /// Scratch reused across steps: per blade poses and loads, and the stacked rotor state.
  struct workspace {
    std::vector<std::vector<section_pose>> poses;
    std::vector<std::vector<section_load>> loads;
    std::vector<blade_drive> drives;  ///< drive of each blade at the current stage
    std::vector<double> x;            ///< the states of all blades, stacked (4 per blade)
  };

  explicit rigid_hinged(rigid_hinged_params p) : p_(std::move(p)) {
    p_.planform.validate();
    p_.hub.validate(p_.planform.radius);
    require(p_.planform.root_cutout >= p_.hub.lag_hinge_offset, "planform.root_cutout",
            "the root cut-out (", p_.planform.root_cutout,
            " m) must be at or outboard of the lag hinge (", p_.hub.lag_hinge_offset,
            " m): a strip inboard of the hinge would sit on the hub side of it");
    validate_hinge(p_.flap, "rigid_hinged_params.flap");
    validate_hinge(p_.lag, "rigid_hinged_params.lag");
    stations_ = p_.planform.make_stations();
    compute_mass();
  }

  /// The parameters the model was built from.
  const rigid_hinged_params& params() const noexcept { return p_; }
  /// Aerodynamic stations (root to tip).
  const std::vector<geometry::station>& stations() const noexcept { return stations_; }
  std::size_t section_count() const noexcept { return stations_.size(); }
  /// Aerodynamic geometry.
  const geometry::planform& planform() const noexcept { return p_.planform; }
  /// Mass moments about the lag hinge (the ones the equations use).
  const mass_moments& moments_about_lag_hinge() const noexcept { return m_; }
  /// Mass moments about the flap hinge.
  mass_moments moments_about_flap_hinge() const noexcept {
    const double a = offset_a();
    return {m_.mass, m_.first_moment + m_.mass * a,
            m_.second_moment + 2 * a * m_.first_moment + m_.mass * a * a};
  }
  /// Non-rotating flap frequency ratio squared nu_beta^2 = 1 + e_beta S_b/I_b + k_b/(I_b Omega^2).
  double flap_frequency_squared(double omega) const {
    const auto f = moments_about_flap_hinge();
    return 1.0 + p_.hub.flap_hinge_offset * f.first_moment / f.second_moment +
           p_.flap.spring / (f.second_moment * omega * omega);
  }
  /// Lag frequency ratio squared nu_zeta^2 = e_zeta S / I + k_z/(I Omega^2) (per rev squared).
  double lag_frequency_squared(double omega) const {
    return p_.hub.lag_hinge_offset * m_.first_moment / m_.second_moment +
           p_.lag.spring / (m_.second_moment * omega * omega);
  }

  /// State at rest at the presets.
  state initial_state() const { return {p_.flap.preset, 0.0, p_.lag.preset, 0.0}; }
  /// Scratch for a rotor of nb blades.
  workspace make_workspace(int nb) const {
    const auto n = static_cast<std::size_t>(std::max(nb, 0));
    return {std::vector<std::vector<section_pose>>(n, std::vector<section_pose>(stations_.size())),
            std::vector<std::vector<section_load>>(n, std::vector<section_load>(stations_.size())),
            std::vector<blade_drive>(n), std::vector<double>(4 * n)};
  }
  /// Observables (flap beta, lag zeta) [rad] of a state.
  std::array<double, 2> observe(const state& s) const noexcept { return {s[0], s[2]}; }

  /// Rigid transform from the section frame (x span, y chord toward the leading edge after
  /// pitch, z normal) at radius r [m] to the hub frame H, for flap beta, lag zeta, pitch theta
  /// [rad] and azimuth psi [rad].
  rigid_transform section_transform(double psi, double beta, double zeta, double theta,
                                    double r) const {
    const double eb = p_.hub.flap_hinge_offset, ez = p_.hub.lag_hinge_offset;
    return rot_z(psi) * trans_x(eb) * rot_y(-beta) * trans_x(ez - eb) * rot_z(-zeta) *
           rot_x(theta) * trans_x(r - ez);
  }

  /// Section poses in the hub frame H for a state and drive.
  void poses(const state& s, const blade_drive& d, std::vector<section_pose>& out) const {
    out.resize(stations_.size());
    const auto g = hinge_geometry(s[0], s[2]);
    const double bd = s[1], zd = s[3];
    const mat3 rz = rotation_z(d.psi);
    const mat3 axes = rz * rotation_y(-s[0]) * rotation_z(-s[2]);  // unpitched blade axes in H
    for (std::size_t k = 0; k < stations_.size(); ++k) {
      const auto& st = stations_[k];
      const double sk = st.r - p_.hub.lag_hinge_offset;
      const vec3 pr = g.lag_hinge + sk * g.axis;  // rotating frame
      const vec3 vr = d.omega * vec3(-pr.y(), pr.x(), 0) + (g.dhinge_db + sk * g.daxis_db) * bd +
                      sk * g.daxis_dz * zd;
      detail::fill_pose(out[k], st, d, rz * pr, rz * vr, axes);
    }
  }

  /// Generalized hinge forces (Q_beta, Q_zeta) [N m] from section loads per unit span in H:
  /// virtual work of the forces on the station displacements and of the moments on the hinge
  /// rotations.
  std::array<double, 2> generalized_forces(const state& s, const blade_drive& d,
                                           const std::vector<section_load>& loads) const {
    const auto g = hinge_geometry(s[0], s[2]);
    const mat3 rzt = rotation_z(d.psi).transpose();
    double qb = 0, qz = 0;
    for (std::size_t k = 0; k < stations_.size(); ++k) {
      const double sk = stations_[k].r - p_.hub.lag_hinge_offset, w = stations_[k].width;
      const vec3 fr = rzt * loads[k].force, mr = rzt * loads[k].moment;
      qb += w * (fr.dot(g.dhinge_db + sk * g.daxis_db) + mr.dot(g.flap_axis));
      qz += w * (fr.dot(sk * g.daxis_dz) + mr.dot(g.lag_axis));
    }
    return {qb, qz};
  }

  /// State derivative for generalized forces q = (Q_beta, Q_zeta) [N m].
  state derivative(const state& s, const blade_drive& d, const std::array<double, 2>& q) const {
    const double b = s[0], bd = s[1], z = s[2], zd = s[3];
    const double cb = std::cos(b), sb = std::sin(b), cz = std::cos(z), sz = std::sin(z);
    const double eb = p_.hub.flap_hinge_offset, a = offset_a();
    const double M = m_.mass, S = m_.first_moment, I = m_.second_moment;
    const double W = d.omega, Wd = d.omega_dot, g = p_.gravity ? d.gravity : 0.0;
    const double mbb = I * cz * cz + M * a * a + 2 * S * a * cz;
    const double K = I * cz + S * a, P = M * a + S * cz;
    state out{0, 0, 0, 0};
    if (!p_.flap.locked) {
      const double lhs = -2 * K * sz * bd * zd - 2 * W * K * sb * cz * zd +
                         W * W * (sb * cb * mbb + eb * sb * P) - Wd * K * sb * sz + g * cb * P +
                         p_.flap.spring * (b - p_.flap.preset) + p_.flap.damper * bd;
      out[0] = bd;
      out[1] = (q[0] - lhs) / mbb;
    }
    if (!p_.lag.locked) {
      const double lhs = K * sz * bd * bd + 2 * W * K * sb * cz * bd +
                         W * W * sz * (S * a * cb * cb + S * eb * cb - I * cz * sb * sb) -
                         Wd * (I * cb + S * a * cb * cz + S * eb * cz) - g * S * sb * sz +
                         p_.lag.spring * (z - p_.lag.preset) + p_.lag.damper * zd;
      out[2] = zd;
      out[3] = (q[1] - lhs) / I;
    }
    return out;
  }

  /// Small-angle static equilibrium for constant generalized forces q = (Q_beta, Q_zeta) [N m]
  /// at rotor speed omega [rad/s] and gravity g [m/s^2]: the quasi-static start of a run
  /// (coning and lag at rest in the rotating frame). Locked degrees keep their presets.
  state static_equilibrium(const std::array<double, 2>& q, double omega, double g) const {
    const auto f = moments_about_flap_hinge();
    const double grav = p_.gravity ? g : 0.0;
    state s = initial_state();
    if (!p_.flap.locked)
      s[0] = (q[0] - grav * f.first_moment + p_.flap.spring * p_.flap.preset) /
             (f.second_moment * flap_frequency_squared(omega) * omega * omega);
    const double kz = m_.second_moment * lag_frequency_squared(omega) * omega * omega;
    if (!p_.lag.locked && kz > 0) s[2] = (q[1] + p_.lag.spring * p_.lag.preset) / kz;
    return s;
  }

  /// Jacobi integral h = T2 - T0 + V [J] in the frame rotating at constant Omega [rad/s]
  /// (conserved in vacuum without dampers). g [m/s^2] is the gravity used.
  double jacobi_integral(const state& s, double omega, double g) const {
    const double b = s[0], bd = s[1], z = s[2], zd = s[3];
    const double cb = std::cos(b), sb = std::sin(b), cz = std::cos(z), sz = std::sin(z);
    const double eb = p_.hub.flap_hinge_offset, a = offset_a();
    const double M = m_.mass, S = m_.first_moment, I = m_.second_moment;
    const double mbb = I * cz * cz + M * a * a + 2 * S * a * cz;
    const double t2 = 0.5 * (mbb * bd * bd + I * zd * zd);
    // T0 = 1/2 Omega^2 integral m (p_x^2 + p_y^2) for p = e_b x + a f + s d.
    const double px0 = eb + a * cb;  // p_x = px0 + s cb cz, p_y = -s sz
    const double rho2 = M * px0 * px0 + 2 * S * px0 * cb * cz + I * (cb * cb * cz * cz + sz * sz);
    const double t0 = 0.5 * omega * omega * rho2;
    const double v = (p_.gravity ? g : 0.0) * (M * a * sb + S * sb * cz) +
                     0.5 * p_.flap.spring * sq(b - p_.flap.preset) +
                     0.5 * p_.lag.spring * sq(z - p_.lag.preset);
    return t2 - t0 + v;
  }

  /// Advances the states of all blades (one per entry of `s`) from t to t + dt with the
  /// integrator, as one ODE of the stacked states: `drive(k, t)` gives blade k's drive and
  /// `loads(t, poses, out)` the section loads of every blade for every blade's poses, both
  /// evaluated at every stage (one wake evaluation per stage for the whole rotor).
  /// Throws divergence_error naming the blade on a non-finite state.
  template <class DriveFn, class LoadFn, integrate::ode_integrator Integrator>
  void advance(std::span<state> s, workspace& ws, double t, double dt, DriveFn&& drive,
               LoadFn&& loads, Integrator& integ) const {
    const std::size_t nb = s.size();
    if (ws.poses.size() != nb) ws = make_workspace(static_cast<int>(nb));
    ws.x.resize(4 * nb);
    for (std::size_t k = 0; k < nb; ++k)
      for (int j = 0; j < 4; ++j) ws.x[4 * k + j] = s[k][j];
    auto system = [&](const std::vector<double>& x, std::vector<double>& dxdt, double tt) {
      for (std::size_t k = 0; k < nb; ++k) {
        ws.drives[k] = drive(static_cast<int>(k), tt);
        poses(unstack(x, k), ws.drives[k], ws.poses[k]);
      }
      loads(tt, std::span<const std::vector<section_pose>>(ws.poses),
            std::span<std::vector<section_load>>(ws.loads));
      dxdt.resize(x.size());
      for (std::size_t k = 0; k < nb; ++k) {
        const state xk = unstack(x, k);
        const blade_drive& d = ws.drives[k];
        const state r = derivative(xk, d, generalized_forces(xk, d, ws.loads[k]));
        for (int j = 0; j < 4; ++j) dxdt[4 * k + j] = r[j];
      }
    };
    integ.do_step(system, ws.x, t, dt);
    for (std::size_t k = 0; k < nb; ++k) {
      s[k] = unstack(ws.x, k);
      for (double v : s[k])
        if (!std::isfinite(v))
          throw divergence_error("rigid_hinged: non-finite state of blade " +
                                 std::to_string(k + 1) + " at t = " + azimuth::detail::fmt(t + dt) +
                                 " s (beta = " + azimuth::detail::fmt(s[k][0]) +
                                 ", zeta = " + azimuth::detail::fmt(s[k][2]) +
                                 "); reduce the time step or check the loads");
    }
  }

 private:
  static state unstack(const std::vector<double>& x, std::size_t k) {
    return {x[4 * k], x[4 * k + 1], x[4 * k + 2], x[4 * k + 3]};
  }

  // Rotating-frame geometry of the hinge chain for flap b and lag z: a blade point at distance
  // s outboard of the lag hinge is lag_hinge + s axis; its partial derivatives; hinge axes
  // (rotation vectors of beta and zeta).
  struct hinge_frame {
    vec3 lag_hinge, axis, dhinge_db, daxis_db, daxis_dz, flap_axis, lag_axis;
  };
  hinge_frame hinge_geometry(double b, double z) const {
    const double cb = std::cos(b), sb = std::sin(b), cz = std::cos(z), sz = std::sin(z);
    const double eb = p_.hub.flap_hinge_offset, a = offset_a();
    return {vec3(eb + a * cb, 0, a * sb),
            vec3(cb * cz, -sz, sb * cz),
            a * vec3(-sb, 0, cb),
            vec3(-sb * cz, 0, cb * cz),
            vec3(-cb * sz, -cz, -sb * sz),
            vec3(0, -1, 0),
            vec3(sb, 0, -cb)};
  }

  static void validate_hinge(const hinge& h, const std::string& name) { h.validate(name); }
  double offset_a() const noexcept { return p_.hub.lag_hinge_offset - p_.hub.flap_hinge_offset; }

  void compute_mass() {
    const double ez = p_.hub.lag_hinge_offset, eb = p_.hub.flap_hinge_offset;
    const double r0 = std::max(p_.mass_start, ez), r1 = p_.planform.radius;
    p_.mass_per_length.validate("rigid_hinged_params.mass_per_length");
    // Composite Simpson on a fine grid (exact for piecewise-linear m(r) up to breakpoints).
    const int n = 2000;
    const double h = (r1 - r0) / n;
    mass_moments m{};
    for (int i = 0; i <= n; ++i) {
      const double r = r0 + i * h, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
      const double mr = p_.mass_per_length(r);
      require(mr >= 0, "rigid_hinged_params.mass_per_length", "must be >= 0, got ", mr,
              " kg/m at r = ", r, " m");
      m.mass += w * mr;
      m.first_moment += w * mr * (r - ez);
      m.second_moment += w * mr * sq(r - ez);
    }
    m.mass *= h / 3;
    m.first_moment *= h / 3;
    m.second_moment *= h / 3;
    // Measured values about the flap hinge replace the integrated ones (converted to the lag
    // hinge with the integrated mass).
    const double a = ez - eb;
    if (p_.flap_first_moment) {
      require_positive(*p_.flap_first_moment, "rigid_hinged_params.flap_first_moment");
      m.first_moment = *p_.flap_first_moment - m.mass * a;
    }
    if (p_.flap_inertia) {
      require_positive(*p_.flap_inertia, "rigid_hinged_params.flap_inertia");
      m.second_moment = *p_.flap_inertia - 2 * a * m.first_moment - m.mass * a * a;
    }
    m_ = m;
    // a blade locked at both hinges does not move: its mass does not enter (the loads are
    // aerodynamic; docs/rotor_cases.md, [mass])
    if (p_.flap.locked && p_.lag.locked) return;
    // measured moments consistent with the blade's mass: S and I of a real distribution imply a
    // mass of at least S^2 / I (all of it at the radius of gyration); more than 10 times the
    // mass from mass_per_length is a typing error (an inertia in the wrong unit)
    if ((p_.flap_first_moment || p_.flap_inertia) && m.mass > 0) {
      const double sf = m.first_moment + m.mass * a;
      const double inertia = m.second_moment + 2 * a * m.first_moment + m.mass * a * a;
      const char* name = p_.flap_inertia ? "rigid_hinged_params.flap_inertia"
                                         : "rigid_hinged_params.flap_first_moment";
      require(inertia > 0 && sf * sf <= 10 * m.mass * inertia, name,
              "the flap moments S_beta = ", sf, " kg m and I_beta = ", inertia,
              " kg m^2 imply a blade of at least S^2/I = ", inertia > 0 ? sf * sf / inertia : 1e300,
              " kg, more than 10 times the blade's mass from mass_per_length (", m.mass,
              " kg): check their units");
    }
    require(m.second_moment > 0, "rigid_hinged_params.mass_per_length",
            "the blade needs a positive inertia about its hinges (got ", m.second_moment,
            " kg m^2)");
    require(m.first_moment > 0, "rigid_hinged_params.mass_per_length",
            "the blade needs mass outboard of the hinges (first moment ", m.first_moment, " kg m)");
  }

  rigid_hinged_params p_;
  std::vector<geometry::station> stations_;
  mass_moments m_{};
};

static_assert(blade_model<rigid_hinged>);

}  // namespace azimuth::blade

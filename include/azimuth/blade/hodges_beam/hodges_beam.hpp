// Hodges' geometrically exact intrinsic beam, mixed form: the model, its state and its analyses.
#pragma once

#include "azimuth/detail/intrinsics.hpp"  // before Eigen: GCC 12's AVX-512 warnings off

#include <Eigen/SparseLU>
#include <array>
#include <complex>
#include <concepts>
#include <memory>
#include <span>
#include <type_traits>
#include <vector>

#include "azimuth/blade/hodges_beam/detail/system.hpp"
#include "azimuth/blade/hodges_beam/model.hpp"
#include "azimuth/detail/config.hpp"

namespace azimuth::detail::beam {
struct beam_access;  // the modal analysis (hodges_beam/modal.hpp) reaches the solver's internals
}

namespace azimuth::blade {

/// Time-dependent inputs of the beam (all in the rotating frame a).
struct beam_drive {
  vec3 omega = vec3::Zero();      ///< angular velocity of the frame [rad/s]
  vec3 omega_dot = vec3::Zero();  ///< its rate [rad/s^2] (enters the consistent initial rates)
  vec3 gravity = vec3::Zero();    ///< gravitational acceleration [m/s^2]
  double load_factor = 1;         ///< factor on the model's own point and distributed loads
  /// Prescribed kinematic components at the root and the tip (end_condition::value layout) and
  /// their rates (per second).
  std::array<double, 6> root_value{}, root_rate{}, tip_value{}, tip_rate{};
};

/// A spanwise strip on which an external (e.g. aerodynamic) load acts: constant per unit length
/// over [s - width/2, s + width/2] (clipped to the beam).
struct load_station {
  double s = 0;      ///< arc length of the strip centre from the root [m]
  double width = 0;  ///< strip width [m], > 0
};

/// The deformed reference line at a station, rotating frame a.
struct station_pose {
  double s = 0;                          ///< arc length [m]
  vec3 position = vec3::Zero();          ///< deformed position [m]
  mat3 axes = mat3::Identity();          ///< deformed section axes (columns 1, 2, 3)
  vec3 velocity = vec3::Zero();          ///< inertial velocity, a components [m/s]
  vec3 angular_velocity = vec3::Zero();  ///< inertial angular velocity, a components [rad/s]
};

/// External load per unit length at a station, a components (dead for this evaluation).
struct station_load {
  vec3 force = vec3::Zero();   ///< [N/m]
  vec3 moment = vec3::Zero();  ///< [N m/m]
};

/// External loads on the stations of a workspace: `l(t, poses, out)` fills out[j] (force and
/// moment per unit length, rotating-frame axes) for the deformed line's poses[j] at time t [s].
/// Requirements table: docs/concepts.md.
template <class L>
concept beam_station_loads = requires(L& l, double t, std::span<const station_pose> p,
                                      std::span<station_load> o) {
  l(t, p, o);
};

/// What drives the beam in time: a beam_drive (constant), or a callable t -> beam_drive.
template <class D>
concept beam_drive_source = std::same_as<std::remove_cvref_t<D>, beam_drive> ||
    requires(const D& d, double t) {
  { d(t) } -> std::convertible_to<beam_drive>;
};

/// No external station loads.
struct no_station_loads {
  void operator()(double, std::span<const station_pose>, std::span<station_load>) const {}
};
static_assert(beam_station_loads<no_station_loads>);
static_assert(beam_station_loads<const no_station_loads>);
static_assert(beam_drive_source<beam_drive>);

namespace detail_beam_probe {
struct not_loads {
  void operator()(double) const {}
};
struct drive_fn {
  beam_drive operator()(double) const { return {}; }
};
}  // namespace detail_beam_probe
static_assert(!beam_station_loads<detail_beam_probe::not_loads>);
static_assert(beam_drive_source<detail_beam_probe::drive_fn>);
static_assert(!beam_drive_source<detail_beam_probe::not_loads>);

/// Newton iteration settings.
struct newton_settings {
  double tolerance = 1e-9;  ///< on the largest scaled increment (unknown / its reference scale)
  /// On the largest scaled residual (row / its reference scale: force, moment, length, velocity
  /// of the model) at the iterate after the last increment: a solve has converged when the
  /// increment is below `tolerance` and the residual below max(residual_tolerance,
  /// 100 tolerance) (the residual test follows a loosened step tolerance).
  double residual_tolerance = 1e-6;
  int max_iterations = 50;
  double max_rotation_step = 1.0;  ///< largest rotation-parameter change of a node per iterate
  int max_bisections = 12;         ///< static: halvings of a failing load increment
};

/// Transient settings: generalized-alpha for first-order systems (Jansen, Whiting & Hulbert
/// 2000). rho_inf = 1: the implicit midpoint rule (no numerical damping); rho_inf = 0:
/// asymptotic annihilation of the highest frequencies.
struct transient_settings {
  double rho_inf = 0.9;
  /// Modified Newton: keep the factorized Jacobian across iterates and steps while the iterates
  /// contract fast (ratio of successive increments below `reuse_contraction`), refactorize
  /// otherwise. The external loads are re-evaluated at every iterate either way.
  bool reuse_jacobian = true;
  double reuse_contraction = 0.25;
  newton_settings newton{.tolerance = 1e-9, .max_iterations = 25};
};

/// Whether a mode deforms the beam: a rigid-body mode is a zero eigenvalue (a free rigid
/// motion, e.g. the lag of a blade hinged at the rotation axis), frequency exactly 0.
enum class mode_kind { rigid, elastic };

/// The motion that dominates a mode: its share of the mode's kinetic energy (docs/beam_cases.md).
/// flap = displacement along section axis 3 and rotation about axis 2 (bending about axis 2),
/// lag = along axis 2 and about axis 3, torsion = rotation about axis 1, axial = along axis 1.
enum class mode_direction { flap, lag, torsion, axial };

/// "rigid" | "elastic"; "flap" | "lag" | "torsion" | "axial" (the CSV's words).
inline const char* to_string(mode_kind k) noexcept {
  return k == mode_kind::rigid ? "rigid" : "elastic";
}
inline const char* to_string(mode_direction d) noexcept {
  switch (d) {
    case mode_direction::flap:
      return "flap";
    case mode_direction::lag:
      return "lag";
    case mode_direction::torsion:
      return "torsion";
    case mode_direction::axial:
      return "axial";
  }
  return "?";
}

/// One mode of the linearized motion about a steady state.
struct beam_mode {
  std::complex<double> eigenvalue;  ///< lambda [1/s]; motion ~ exp(lambda t); 0 for a rigid mode
  double frequency = 0;             ///< damped frequency |Im lambda| [rad/s]
  double damping_ratio = 0;         ///< -Re lambda / |lambda| (0 for a rigid mode)
  mode_kind kind = mode_kind::elastic;
  mode_direction dominant = mode_direction::flap;  ///< largest share of the kinetic energy
  /// Kinetic-energy shares of flap, lag, torsion and axial motion (sum 1; mode_direction order).
  std::array<double, 4> energy_share{};
  std::vector<Eigen::Vector3cd> displacement;  ///< per node, normalized (largest component 1)
  std::vector<Eigen::Vector3cd> rotation;      ///< per node, rotation parameters, same scale
};

/// The deformed reference line at an arc length (rotating frame a).
struct line_point {
  double s = 0;
  vec3 position = vec3::Zero(), displacement = vec3::Zero();
  mat3 axes = mat3::Identity();
  vec3 rotation_vector = vec3::Zero();  ///< axis times angle of the section's rotation
  vec3 velocity = vec3::Zero(), angular_velocity = vec3::Zero();
};

/// Hodges' geometrically exact beam in the mixed form of GEBT / GXBeam, as the blade model of a
/// hingeless or hinged elastic blade (docs/theory_beam.md). Immutable: geometry, sections, end
/// conditions and the model's own loads. The mutable `state` and the scratch `workspace` are
/// separate; one workspace serves any number of steps without allocating.
class hodges_beam {
 public:
  /// Unknowns x (per node: 6 slots, V, Omega; per element F, M; layout in docs/theory_beam.md §5)
  /// and their rates. `load_factor` is the factor of the last static solution; `work` the work
  /// of the external forces since the transient start [J].
  struct state {
    vecx x, x_dot;
    double time = 0;
    double load_factor = 0;
    double work = 0;
  };

  /// Scratch reused across solves and steps (sparse Jacobian, its LU, vectors, station buffers).
  class workspace {
    friend class hodges_beam;
    friend struct azimuth::detail::beam::beam_access;
    azimuth::detail::beam::sparse jac_;
    using lu_type = Eigen::SparseLU<azimuth::detail::beam::sparse, Eigen::COLAMDOrdering<int>>;
    std::unique_ptr<lu_type> lu_ = std::make_unique<lu_type>();
    bool analyzed_ = false;
    // The factorization held by lu_ is that of a transient Jacobian with these coefficients
    // (a_x, a_v); any other factorization clears lu_reusable_.
    bool lu_reusable_ = false;
    double lu_ax_ = 0, lu_av_ = 0;
    int factorizations_ = 0;
    vecx r_, dx_, x1_, xd1_, xa_, xda_, xsave_, xdsave_;
    azimuth::detail::beam::assembly_scratch scratch_;
    std::vector<azimuth::detail::beam::element_loads> extra_;
    struct transfer {
      int element;
      double w1, w2;
    };
    std::vector<load_station> stations_;
    std::vector<std::vector<transfer>> transfer_;
    std::vector<station_pose> poses_;
    std::vector<station_load> loads_;
    int iterations_ = 0;

   public:
    /// Station poses and loads of the last load evaluation.
    std::span<const station_pose> poses() const { return poses_; }
    std::span<const station_load> loads() const { return loads_; }
    /// Newton iterations of the last solve or step.
    int iterations() const { return iterations_; }
    /// LU factorizations since the workspace was made.
    int factorizations() const { return factorizations_; }
  };

  /// Builds and validates the model (parameter_error naming the offending parameter).
  explicit hodges_beam(hodges_beam_params p);

  const hodges_beam_params& params() const noexcept { return p_; }
  int element_count() const noexcept { return sys_.element_count(); }
  int node_count() const noexcept { return sys_.node_count(); }
  int unknown_count() const noexcept { return sys_.size(); }
  double length() const noexcept { return sys_.line.length; }
  /// Undeformed position [m] and arc length [m] of node i.
  const vec3& node_position(int i) const { return sys_.line.node_position.at(i); }
  double node_s(int i) const { return sys_.line.node_s.at(i); }

  /// The drive of the model's own rotation, gravity and prescribed values, with a load factor.
  beam_drive drive(double load_factor = 1) const;

  /// Undeformed, at rest in the rotating frame (V = omega x r, Omega = omega), zero loads. Not an
  /// equilibrium when the frame rotates or loads act: solve_static finds one.
  state rest_state() const;

  /// A workspace; `stations` are the strips external loads act on (transient `loads`).
  workspace make_workspace(std::vector<load_station> stations = {}) const;

  /// Static / steady (rotating-frame) equilibrium at `load_factor` times the model's loads,
  /// continued from the state's current factor; a failing increment is halved (up to
  /// max_bisections times) before divergence_error is thrown. Rotation and gravity are on.
  /// `loads(t, poses, out)` adds external loads at the workspace's stations, also scaled by the
  /// load factor (so that load stepping applies to them), evaluated at every Newton iterate at
  /// t = s.time. Its dependence on the iterate is not in the Jacobian (a fixed point on it).
  template <class Loads = no_station_loads>
  requires beam_station_loads<std::remove_reference_t<Loads>>
  void solve_static(state& s, workspace& ws, double load_factor,
                    const newton_settings& settings = {}, Loads&& loads = Loads{}) const;

  /// Makes the rates of `s` consistent at time s.time: u_dot, c_dot from the velocities, the
  /// accelerations and the algebraic unknowns (internal forces, reactions) from the equations.
  template <class Loads = no_station_loads, class Drive = beam_drive>
  requires beam_station_loads<std::remove_reference_t<Loads>> && beam_drive_source<Drive>
  void start_transient(state& s, workspace& ws, const Drive& drive = Drive{},
                       Loads&& loads = Loads{}) const;

  /// One generalized-alpha step of dt [s]: `drive` is a beam_drive or a callable t -> beam_drive;
  /// `loads(t, poses, out)` fills the external loads per unit length at the workspace's stations
  /// and is called at every Newton iterate (poses of the iterate, at t + alpha_f dt).
  template <class Loads = no_station_loads, class Drive = beam_drive>
  requires beam_station_loads<std::remove_reference_t<Loads>> && beam_drive_source<Drive>
  void step(state& s, workspace& ws, double dt, const Drive& drive, Loads&& loads = Loads{},
            const transient_settings& settings = {}) const;

  /// The beam's time scale [s]: 1 / omega_ref, omega_ref = max(sqrt(EI / (m L^4)), |omega|)
  /// with the largest bending stiffness EI, mass per length m and length L (1 / |omega| for a
  /// massless beam, 1 s if it neither rotates nor has mass).
  double time_scale() const noexcept { return sys_.length_ref / sys_.velocity_ref; }

  /// The largest time step, in time scales, a transient accepts: beyond, the inertia terms of the
  /// step's equations drop below round-off next to the stiffness.
  static constexpr double max_step_in_time_scales = 1e6;

  /// Throws parameter_error("dt") unless dt [s] is a usable time step from time t [s]: finite,
  /// > 0, at most max_step_in_time_scales time scales, and large enough to advance t.
  void validate_time_step(double dt, double t = 0) const;

  /// Kinetic energy (inertial velocities) [J] and strain energy [J] of a state.
  double kinetic_energy(const state& s) const;
  double strain_energy(const state& s) const;

  /// Displacement [m] and rotation parameters of node i; unwrapped rotation vectors (axis times
  /// angle, continuous from the root so that angles past pi are kept) of all nodes.
  vec3 displacement(const state& s, int i) const;
  vec3 rotation_parameters(const state& s, int i) const;
  std::vector<vec3> rotation_vectors(const state& s) const;
  /// Internal force and moment of element e in the deformed section axes [N, N m].
  vec6 element_resultants(const state& s, int e) const;
  /// Reaction (force, moment) the support applies at the root / tip, rotating-frame axes.
  vec6 root_reaction(const state& s) const;
  vec6 tip_reaction(const state& s) const;
  /// The deformed line at arc length s (linear interpolation within the element).
  line_point at(const state& st, double s) const;

  /// The discrete system (layout, scales; for tests and tools).
  const azimuth::detail::beam::beam_system& system() const noexcept { return sys_; }

 private:
  friend struct azimuth::detail::beam::beam_access;

  // Non-owning, type-erased views of the callables: the analyses are compiled once (one
  // instantiation, not one per load or drive type), the templates above only wrap them.
  struct loads_ref {
    void* object;
    void (*call)(void*, double, std::span<const station_pose>, std::span<station_load>);
    void operator()(double t, std::span<const station_pose> p, std::span<station_load> o) const {
      call(object, t, p, o);
    }
  };
  struct drive_ref {
    const void* object;
    beam_drive (*call)(const void*, double);
    beam_drive operator()(double t) const { return call(object, t); }
  };
  template <class L>
  static loads_ref make_loads_ref(L& l);
  template <class D>
  static drive_ref make_drive_ref(const D& d);

  void solve_static_impl(state& s, workspace& ws, double load_factor,
                         const newton_settings& settings, loads_ref loads) const;
  void start_transient_impl(state& s, workspace& ws, drive_ref drive, loads_ref loads) const;
  void step_impl(state& s, workspace& ws, double dt, drive_ref drive, loads_ref loads,
                 const transient_settings& settings) const;
  void assemble(const azimuth::detail::beam::eval_input& in, const vecx& x, const vecx& xd, vecx& r,
                double* values, const azimuth::detail::beam::jacobian_coefficients& cf,
                workspace& ws, bool initial_rates = false) const;
  double external_power(const azimuth::detail::beam::eval_input& in, const vecx& x,
                        workspace& ws) const;

  hodges_beam_params p_;
  azimuth::detail::beam::beam_system sys_;
  std::vector<double> value_scale_;

  azimuth::detail::beam::eval_input input(const beam_drive& d) const;
  void require_constrained() const;
  void rescale(vecx& x, vecx* x_dot) const;
  void compute_station_poses(const azimuth::detail::beam::eval_input& in, const vecx& x,
                             workspace& ws) const;
  void evaluate_loads(const azimuth::detail::beam::eval_input& in, double t, const vecx& x,
                      workspace& ws, loads_ref loads, double factor = 1) const;
  void transfer_station_loads(workspace& ws, double factor = 1) const;
  template <class Eval>
  bool newton(vecx& x, workspace& ws, Eval&& eval, const newton_settings& st, bool rescale_nodes,
              double& res, double& stp, const transient_settings* reuse = nullptr, double ax = 0,
              double av = 0) const;
  bool factorize(workspace& ws) const;
  void lu_solve(workspace& ws, vecx& b) const;  ///< b <- J^-1 b with the last factorization
};

}  // namespace azimuth::blade

#include "azimuth/blade/hodges_beam/detail/hodges_beam.hxx"
#if !defined(AZIMUTH_BEAM_SEPARATE_COMPILATION)
#include "azimuth/blade/hodges_beam/detail/hodges_beam_assembly.hxx"
#include "azimuth/blade/hodges_beam/detail/hodges_beam_line.hxx"
#include "azimuth/blade/hodges_beam/detail/hodges_beam_lu.hxx"
#include "azimuth/blade/hodges_beam/detail/hodges_beam_model.hxx"
#include "azimuth/blade/hodges_beam/detail/hodges_beam_solve.hxx"
#endif

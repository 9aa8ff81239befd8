// wake::vortex_particles: the free vortex particle wake shed from the blades' lifting lines.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "azimuth/core/error.hpp"
#include "azimuth/core/stage_types.hpp"
#include "azimuth/wake/concepts.hpp"
#include "azimuth/wake/vortex_particles/dynamics.hpp"
#include "azimuth/wake/vortex_particles/kernels.hpp"
#include "azimuth/wake/vortex_particles/lifting_line.hpp"
#include "azimuth/wake/vortex_particles/particle_field.hpp"

namespace azimuth::wake {

/// Smallest removal distance, in rotor radii, of a free wake that removes particles
/// (vortex_particles_params::removal_distance > 0). Removing the wake at a distance d from the
/// hub keeps, of a hovering rotor's tip-vortex cylinder (radius R, below the disc), the part down
/// to sqrt(d^2 - R^2), which induces 1 - sqrt(d^2 - R^2) / d less inflow at the disc centre
/// than the whole cylinder: 25 % less at d = 1.5 R, 13 % at 2 R, 6 % at 3 R, and everything
/// inside d = R (the particles die before they leave the disc: the rotor then sees almost no
/// inflow and reports a figure of merit above 1).
inline constexpr double min_removal_radii = 1.5;

/// Why a removal distance of `radii` rotor radii is too small (the message of the bound).
inline std::string removal_bound_reason(double radii) {
  const double missing = radii > 1 ? 1 - std::sqrt(radii * radii - 1) / radii : 1.0;
  return "particles removed within " + azimuth::detail::fmt(radii) +
         " R of the hub take with them the wake that induces the inflow: of a hovering rotor's "
         "tip-vortex cylinder they leave " +
         (radii > 1 ? "the part that induces " + azimuth::detail::fmt(100 * (1 - missing)) +
                          " % of the inflow at the disc centre"
                    : std::string("nothing below the disc")) +
         "; give at least " + azimuth::detail::fmt(min_removal_radii) + " R (0: never remove)";
}

/// Parameters of the free vortex particle wake (docs/free_wake.md).
struct vortex_particles_params {
  /// Core size over local particle spacing: sigma = overlap max(h_stream, h_span), with
  /// h_stream the trailing edge's travel over one sub-step and h_span the strip width.
  double overlap = 2.0;
  /// Particles shed per edge node and step (sub-rows of the swept trailing-edge sheet). 1 here
  /// (the simplest sheet); case files and the Harris driver shed 2, the converged setting of
  /// docs/free_wake.md (rotor_cases.md, [wake]).
  int particles_per_step = 1;
  /// Core of the bound vortices and of the trailing legs from the quarter chord to the trailing
  /// edge, as a fraction of the local strip width (the lifting-line filaments stations see).
  double filament_core = 0.05;
  /// Particle dynamics: stretching (none by default), integrator (AB2 by default), relaxation,
  /// threads, and a symmetric core s^2 = sigma_i^2 + sigma_j^2 between particles (on by default:
  /// with the varying cores of a shed sheet it keeps the pairwise stretching antisymmetric, so the
  /// total vorticity is conserved 10x better when stretching is on). The defaults are those of
  /// the convergence study (docs/free_wake.md): AB2 moves the field with one evaluation per step
  /// and gives the RK3 rotor results within 0.001 deg; with stretching (transposed) the Harris
  /// wake at two particles per step diverged, without it a1 and b1 are within 0.1 deg of Harris.
  /// The freestream member is set from the rotor snapshot; the strength guard of the field
  /// integrator is replaced by max_strength_growth below.
  vpm::field_dynamics_params dynamics = default_dynamics();
  /// Particles farther than this from the hub centre are removed after each step [m]; 0: never
  /// (case files remove at 3 R by default, to bound a long run's cost); otherwise at least
  /// min_removal_radii R (checked by initialize).
  double removal_distance = 0;
  /// The wake (shedding and induced velocity) starts at this step (the seed's smooth start:
  /// 150); before it, the blades see no induced velocity.
  long start_step = 0;
  /// No particles shed inboard of this radius [m] ...
  double inboard_cutoff_radius = 0;
  /// ... during the first this many steps of the wake ("fountain" suppression at start-up).
  long inboard_cutoff_steps = 0;
  /// Runaway guard: a particle strength beyond this factor times the largest strength ever shed
  /// stops the run with divergence_error (step, particle id).
  double max_strength_growth = 1e3;
  /// Runaway guard on core sizes (core spreading): beyond this factor times the largest core
  /// ever shed.
  double max_core_growth = 50;

  /// The default particle dynamics of the free wake (symmetric core on).
  static vpm::field_dynamics_params default_dynamics() {
    vpm::field_dynamics_params d;
    d.induction.symmetric_core = true;
    d.stretching = vpm::stretching_scheme::none;
    d.integrator = vpm::time_scheme::ab2;
    return d;
  }

  /// Throws parameter_error naming "vortex_particles_params.<member>".
  void validate() const {
    require(std::isfinite(overlap) && overlap >= 1.0, "vortex_particles_params.overlap",
            "must be >= 1 (cores at least the particle spacing; peers diverge near 1, 2 is "
            "usual), got ",
            overlap);
    require(particles_per_step >= 1 && particles_per_step <= 64,
            "vortex_particles_params.particles_per_step", "must be in [1, 64], got ",
            particles_per_step);
    require(std::isfinite(filament_core) && filament_core >= 1e-3 && filament_core <= 1,
            "vortex_particles_params.filament_core",
            "must be in [0.001, 1] (a fraction of the strip width; 0.05 is usual: smaller cores "
            "make the blades' own filaments singular at the stations), got ",
            filament_core);
    require_non_negative(removal_distance, "vortex_particles_params.removal_distance");
    require(start_step >= 0, "vortex_particles_params.start_step", "must be >= 0");
    require_non_negative(inboard_cutoff_radius, "vortex_particles_params.inboard_cutoff_radius");
    require(inboard_cutoff_steps >= 0, "vortex_particles_params.inboard_cutoff_steps",
            "must be >= 0");
    require(max_strength_growth > 1, "vortex_particles_params.max_strength_growth", "must be > 1");
    require(max_core_growth > 1, "vortex_particles_params.max_core_growth", "must be > 1");
    dynamics.validate();
  }
};

/// A tip-vortex particle of one blade: where it is and how old it is.
struct tip_particle {
  vec3 position = vec3::Zero();  ///< [m], H
  double age = 0;                ///< wake age [s] since it was shed
  long shed_step = 0;            ///< wake step at which it was shed (0-based)
};

/// The near wake of one blade in a free vortex particle wake (part of its state).
struct blade_wake {
  std::vector<vec3> back;     ///< back line, N + 1 nodes [m], H
  std::vector<double> gamma;  ///< circulation of the last released row, N strips [m^2/s]
  std::vector<double> core;   ///< core of the last released row at each edge node, N + 1 [m]
  /// (particle id, wake step) of every particle shed at the tip
  std::vector<std::pair<std::uint64_t, long>> tip_ids;
};

/// Saves or restores a blade_wake (core/archive.hpp).
template <class Ar>
void serialize(Ar& ar, blade_wake& b) {
  ar("back", b.back);
  ar("gamma", b.gamma);
  ar("core", b.core);
  std::vector<std::uint64_t> ids(b.tip_ids.size());
  std::vector<long> steps(b.tip_ids.size());
  for (std::size_t i = 0; i < b.tip_ids.size(); ++i) std::tie(ids[i], steps[i]) = b.tip_ids[i];
  ar("tip_ids", ids);
  ar("tip_steps", steps);
  if (ids.size() != steps.size()) throw parameter_error("blade_wake.tip_ids", "length mismatch");
  b.tip_ids.resize(ids.size());
  for (std::size_t i = 0; i < ids.size(); ++i) b.tip_ids[i] = {ids[i], steps[i]};
}

/// What a free vortex particle wake carries from step to step (its `state`, a value): the
/// particles, their dynamics' history, every blade's near wake, the step count and the strength
/// and core references of the runaway guard.
template <class S>
struct vortex_particles_state {
  vpm::particle_field<S> field;    ///< the shed wake, H frame
  vpm::field_history history;      ///< time, counters and AB2 history of the field's dynamics
  std::vector<blade_wake> blades;  ///< near wake of each blade
  long steps = 0;                  ///< steps advanced since initialize
  bool active = false;             ///< the wake has started (start_step reached)
  double max_shed_strength = 0;    ///< largest |alpha| ever shed [m^3/s]
  double max_shed_core = 0;        ///< largest core ever shed [m]
};

/// Saves or restores a vortex_particles_state (core/archive.hpp).
template <class Ar, class S>
void serialize(Ar& ar, vortex_particles_state<S>& s) {
  ar("field", s.field);
  ar("history", s.history);
  ar("blades", s.blades);
  ar("steps", s.steps);
  ar("active", s.active);
  ar("max_shed_strength", s.max_shed_strength);
  ar("max_shed_core", s.max_shed_core);
}

/// The free vortex particle wake (a circulation-coupled wake_model, hub frame H).
///
/// Each blade is a lifting line of N strips (lifting_line: quarter-chord edge nodes and
/// trailing-edge nodes from its poses) carrying the bound circulation Gamma_i of its stations.
/// Between the trailing edge and the "back line" B (the trailing edge one step ago, convected
/// with the flow) lies the attached near wake: per strip a vortex ring of strength Gamma_i
/// (bound segment, trailing legs QC -> TE -> B, closed at B), whose closing edge at B merges with
/// the last shed row into the shed filament Gamma_back,i - Gamma_i. Each step (advance) the sheet
/// swept between B and the trailing edge at the step's start is released as particles at the
/// edge nodes (trailing vorticity (Gamma_{j-1} - Gamma_j) along the sweep, plus half of the shed
/// vorticity (Gamma_back,i - Gamma_i) of each neighbouring strip), particles_per_step sub-rows,
/// cores sigma = overlap x local spacing; then the field moves (vpm::field_dynamics: self
/// induction by the SIMD kernel, stretching, the blades' bound vortices and attached legs and the
/// free stream as external velocity) and the new back line is the old trailing edge convected
/// with it. Stations see (free_velocity) the particles, and (bound_velocity) all blades' bound
/// vortices, trailing legs and shed filaments, except their own bound segment (zero on its own
/// line). The total vorticity of particles plus filaments is zero at all times (total_vorticity).
///
/// The policy object is the immutable model (parameters, kernel, the evaluator's settings); the
/// particles and near wakes are the `state` (vortex_particles_state<S>), scratch and the
/// evaluators' buffers the `workspace`, so evaluations are reentrant with distinct workspaces.
template <vpm::regularization Kernel = vpm::winckelmans_leonard, class S = float,
          vpm::induction_evaluator Evaluator = vpm::tree_evaluator>
requires std::is_same_v<S, float> || std::is_same_v<S, double>
class vortex_particles {
 public:
  static constexpr bool circulation_coupled = true;
  using kernel_type = Kernel;
  using scalar = S;
  using evaluator_type = Evaluator;
  using field_type = vpm::particle_field<S>;
  using dynamics_type = vpm::field_dynamics<Kernel, S, Evaluator>;
  using state = vortex_particles_state<S>;

  /// Scratch of evaluations and steps: the field dynamics' workspace (with its evaluator), the
  /// stations' evaluator and its point buffers, lifting lines and source arrays.
  struct workspace {
    typename dynamics_type::workspace dynamics;
    Evaluator stations{};  ///< the evaluator of the station evaluations (its own buffers)
    vpm::point_workspace<S, typename Evaluator::template output<S>> points;
    std::vector<vpm::lifting_line> line_s, line_e;
    vpm::lifting_line line;
    std::vector<double> gam, prev;
    std::vector<vec3> extra;
    struct source_arrays {
      vpm::aligned_vector<S> x, y, z, ax, ay, az, sigma;
      void clear() {
        for (auto* a : {&x, &y, &z, &ax, &ay, &az, &sigma}) a->clear();
      }
      vpm::source_view<S> view() const {
        return {x.data(),  y.data(),  z.data(),     ax.data(),
                ay.data(), az.data(), sigma.data(), x.size()};
      }
    } src;
    struct output_arrays {
      vpm::aligned_vector<S> u, v, w;
      std::array<vpm::aligned_vector<S>, 9> g;
      void resize(std::size_t n, bool grad) {
        for (auto* a : {&u, &v, &w}) a->resize(n);
        for (auto& a : g) a.resize(grad ? n : 0);
      }
    } out;
  };

  vortex_particles() : vortex_particles(vortex_particles_params{}) {}
  /// Validated parameters (throws parameter_error) and the evaluator of the particle sums (the
  /// treecode above its crossover by default; crossover = tree_evaluator::never_tree, or
  /// vpm::simd_evaluator, for the direct sum).
  explicit vortex_particles(vortex_particles_params p, Evaluator ev = {})
      : p_(validated(std::move(p))), ev_(ev), dyn_(dynamics_params(p_), std::move(ev)) {}
  /// The evaluator of the particle sums (its settings).
  const Evaluator& evaluator() const noexcept { return ev_; }
  const vortex_particles_params& params() const noexcept { return p_; }

  /// Scratch for this wake.
  workspace make_workspace() const {
    workspace ws;
    ws.dynamics = dyn_.make_workspace();
    ws.stations = ev_;
    return ws;
  }

  /// Back line of blade k (the last release line, convected) [m], N + 1 nodes.
  static const std::vector<vec3>& back_line(const state& st, int k) {
    return st.blades.at(static_cast<std::size_t>(k)).back;
  }

  /// Starts an empty wake at the snapshot (impulsive start: the first step sheds the starting
  /// vortex -Gamma at the trailing edge). The wake starts empty, so the rotor's loads are not
  /// needed (`evaluate` is not called).
  template <class Evaluate>
  void initialize(state& st, workspace&, const rotor_snapshot& s, Evaluate&&) const {
    if (p_.removal_distance > 0 && s.radius > 0)
      require(p_.removal_distance >= min_removal_radii * s.radius,
              "vortex_particles_params.removal_distance",
              removal_bound_reason(p_.removal_distance / s.radius));
    st = state{};
    st.blades.assign(s.blades.size(), blade_wake{});
    activate(st, s, p_.start_step == 0);
  }

  /// Velocity [m/s] of the particles at the points [m] (H); zero before the wake started.
  void free_velocity(const state& st, workspace& ws, const rotor_snapshot&,
                     std::span<const vec3> points, std::span<vec3> out) const {
    require(points.size() == out.size(), "vortex_particles.free_velocity.out",
            "needs one velocity per point");
    if (!st.active || st.field.empty()) {
      for (auto& o : out) o.setZero();
      return;
    }
    vpm::induction_options opt;
    opt.threads = p_.dynamics.induction.threads;
    vpm::induced_velocity<Kernel>(st.field, points, out, ws.points, ws.stations, opt);
  }

  /// Velocity [m/s] at the points [m] (H) of every blade's bound vortices, trailing legs and
  /// shed filament for the poses and circulation of the snapshot; zero before the wake started.
  void bound_velocity(const state& st, workspace& ws, const rotor_snapshot& s,
                      std::span<const vec3> points, std::span<vec3> out) const {
    require(points.size() == out.size(), "vortex_particles.bound_velocity.out",
            "needs one velocity per point");
    for (auto& o : out) o.setZero();
    if (!st.active) return;
    check_blades(st, s);
    for (std::size_t k = 0; k < s.blades.size(); ++k) {
      auto& line = ws.line;
      line.build(s.blades[k].poses);
      const auto& bw = st.blades[k];
      const auto& loads = s.blades[k].loads;
      const std::size_t n = line.strips();
      require(loads.size() == n && bw.back.size() == n + 1, "rotor_snapshot.blades", "blade ",
              k + 1, " changed its number of stations");
      for (std::size_t i = 0; i < points.size(); ++i) {
        const vec3& x = points[i];
        vec3 u = vec3::Zero();
        for (std::size_t j = 0; j <= n; ++j) {
          const double gl = j > 0 ? loads[j - 1].gamma : 0.0, gr = j < n ? loads[j].gamma : 0.0;
          const double trailing = gl - gr;
          const double rc = p_.filament_core * line.spacing[j];
          if (j < n)
            u += vpm::segment_velocity(x, line.qc[j], line.qc[j + 1], gr,
                                       p_.filament_core * s.blades[k].poses[j].width);
          u += vpm::segment_velocity(x, line.qc[j], line.te[j], trailing, rc);
          u += vpm::segment_velocity(x, line.te[j], bw.back[j], trailing, bw.core[j]);
          if (j < n)
            u += vpm::segment_velocity(x, bw.back[j], bw.back[j + 1], bw.gamma[j] - gr,
                                       0.5 * (bw.core[j] + bw.core[j + 1]));
        }
        out[i] += u;
      }
    }
  }

  /// The bound part as an affine function of the circulation (linear_bound_wake): A (3 m x n,
  /// n = all stations of the snapshot, blade by blade) the velocity [m/s] at each point per unit
  /// Gamma [m^2/s] of each station, b (3 m) the part of the last shed row's circulation, so that
  /// bound_velocity = b + A Gamma; zero before the wake started.
  void bound_influence(const state& st, workspace& ws, const rotor_snapshot& s,
                       std::span<const vec3> points, matx& a, vecx& b) const {
    std::size_t n_all = 0;
    for (const auto& bl : s.blades) n_all += bl.poses.size();
    const std::size_t m = points.size();
    a.setZero(static_cast<Eigen::Index>(3 * m), static_cast<Eigen::Index>(n_all));
    b.setZero(static_cast<Eigen::Index>(3 * m));
    if (!st.active) return;
    check_blades(st, s);
    Eigen::Index col0 = 0;
    for (std::size_t k = 0; k < s.blades.size(); ++k) {
      auto& line = ws.line;
      line.build(s.blades[k].poses);
      const auto& bw = st.blades[k];
      const std::size_t n = line.strips();
      require(bw.back.size() == n + 1, "rotor_snapshot.blades", "blade ", k + 1,
              " changed its number of stations");
      for (std::size_t i = 0; i < m; ++i) {
        const vec3& x = points[i];
        const auto r = static_cast<Eigen::Index>(3 * i);
        for (std::size_t j = 0; j <= n; ++j) {
          const auto jl = col0 + static_cast<Eigen::Index>(j) - 1, jr = jl + 1;
          const double rc = p_.filament_core * line.spacing[j];
          // trailing legs at edge j carry Gamma_{j-1} - Gamma_j
          const vec3 leg = vpm::segment_velocity(x, line.qc[j], line.te[j], 1.0, rc) +
                           vpm::segment_velocity(x, line.te[j], bw.back[j], 1.0, bw.core[j]);
          if (j > 0) a.block<3, 1>(r, jl) += leg;
          if (j < n) {
            a.block<3, 1>(r, jr) -= leg;
            a.block<3, 1>(r, jr) += vpm::segment_velocity(
                x, line.qc[j], line.qc[j + 1], 1.0, p_.filament_core * s.blades[k].poses[j].width);
            // shed filament at the back line: Gamma_back - Gamma
            const vec3 back = vpm::segment_velocity(x, bw.back[j], bw.back[j + 1], 1.0,
                                                    0.5 * (bw.core[j] + bw.core[j + 1]));
            a.block<3, 1>(r, jr) -= back;
            b.segment<3>(r) += bw.gamma[j] * back;
          }
        }
      }
      col0 += static_cast<Eigen::Index>(n);
    }
  }

  /// induced_velocity = free_velocity + bound_velocity.
  void induced_velocity(const state& st, workspace& ws, const rotor_snapshot& s,
                        std::span<const vec3> points, std::span<vec3> out) const {
    free_velocity(st, ws, s, points, out);
    ws.extra.resize(points.size());
    bound_velocity(st, ws, s, points, std::span<vec3>(ws.extra));
    for (std::size_t i = 0; i < out.size(); ++i) out[i] += ws.extra[i];
  }

  /// Moves the wake from start.time to start.time + dt: releases the sheet swept by the
  /// trailing edges between the back lines and their positions at the start (circulation of
  /// `start`), then convects and stretches the field with the blades' vortices moving from their
  /// start to their end poses; the start's trailing edges, convected, are the new back lines.
  /// Throws divergence_error naming the step and the particle on a runaway.
  void advance(state& st, workspace& ws, double dt, const rotor_snapshot& start,
               const rotor_snapshot& end) const {
    require_positive(dt, "vortex_particles.advance.dt");
    require(start.blades.size() == st.blades.size() && end.blades.size() == st.blades.size(),
            "rotor_snapshot.blades", "the number of blades changed since initialize");
    const long step = st.steps++;
    if (!st.active) {
      // the wake starts at start_step (integer count: never a floating-point time test)
      if (step + 1 >= p_.start_step) activate(st, end, true);
      return;
    }
    const std::size_t nb = st.blades.size();
    ws.line_s.resize(nb);
    ws.line_e.resize(nb);
    for (std::size_t k = 0; k < nb; ++k) {
      ws.line_s[k].build(start.blades[k].poses);
      ws.line_e[k].build(end.blades[k].poses);
    }
    const long wake_step = step - p_.start_step;
    release(st, ws, start, wake_step);
    // the start's trailing edges ride along as tracers: the next back lines
    const std::size_t tracers = st.field.size();
    for (std::size_t k = 0; k < nb; ++k)
      for (std::size_t j = 0; j < ws.line_s[k].te.size(); ++j)
        st.field.add(ws.line_s[k].te[j], vec3::Zero(), std::max(st.blades[k].core[j], 1e-9));
    convect(st, ws, dt, start, tracers);
    for (std::size_t k = 0, i = tracers; k < nb; ++k) {
      auto& bw = st.blades[k];
      for (std::size_t j = 0; j < bw.back.size(); ++j, ++i) {
        bw.back[j] = st.field.position(i);
        st.field.remove(i);
      }
      for (std::size_t i2 = 0; i2 < bw.gamma.size(); ++i2)
        bw.gamma[i2] = start.blades[k].loads[i2].gamma;
    }
    if (p_.removal_distance > 0) {
      const double d2 = sq(p_.removal_distance);
      st.field.remove_if([&](std::size_t i) { return st.field.position(i).squaredNorm() > d2; });
    }
    st.field.compact();
    guard(st, step);
  }

  /// Tip-vortex particles of blade k still in the field, oldest first.
  static std::vector<tip_particle> tip_vortex(const state& st, int k) {
    std::vector<tip_particle> out;
    const auto& field = st.field;
    const auto& ids = st.blades.at(static_cast<std::size_t>(k)).tip_ids;
    std::size_t i = 0;
    for (std::size_t t = 0; t < ids.size(); ++t) {
      while (i < field.size() && field.id(i) < ids[t].first) ++i;
      if (i < field.size() && field.id(i) == ids[t].first)
        out.push_back({field.position(i), field.age(i), ids[t].second});
    }
    return out;
  }

  /// Total vorticity [m^3/s] of the particles plus every blade's bound vortices, trailing legs
  /// and shed filaments for the snapshot's poses and circulation (zero for an inviscid wake
  /// that lost no particle).
  static vec3 total_vorticity(const state& st, const rotor_snapshot& s) {
    vec3 w = vpm::diagnose(st.field).total_vorticity;
    if (!st.active) return w;
    vpm::lifting_line line;
    for (std::size_t k = 0; k < s.blades.size() && k < st.blades.size(); ++k) {
      line.build(s.blades[k].poses);
      const auto& loads = s.blades[k].loads;
      const auto& bw = st.blades[k];
      const std::size_t n = line.strips();
      for (std::size_t j = 0; j <= n; ++j) {
        const double gl = j > 0 ? loads[j - 1].gamma : 0.0, gr = j < n ? loads[j].gamma : 0.0;
        w += (gl - gr) * (bw.back[j] - line.qc[j]);
        if (j < n) {
          w += gr * (line.qc[j + 1] - line.qc[j]);
          w += (bw.gamma[j] - gr) * (bw.back[j + 1] - bw.back[j]);
        }
      }
    }
    return w;
  }

 private:
  static vortex_particles_params validated(vortex_particles_params p) {
    p.validate();
    return p;
  }
  // The field dynamics of the wake: the free stream enters with the blades' vortices as external
  // velocity (it is the snapshot's), and the strength guard is this wake's own.
  static vpm::field_dynamics_params dynamics_params(const vortex_particles_params& p) {
    auto d = p.dynamics;
    d.freestream = vec3::Zero();
    d.max_strength_growth = 0;  // replaced by this wake's own guard
    return d;
  }

  void check_blades(const state& st, const rotor_snapshot& s) const {
    require(s.blades.size() == st.blades.size(), "rotor_snapshot.blades",
            "the wake was initialized for ", st.blades.size(), " blades, got ", s.blades.size());
  }

  void activate(state& st, const rotor_snapshot& s, bool on) const {
    st.active = on;
    if (!on) return;
    for (std::size_t k = 0; k < st.blades.size(); ++k) {
      vpm::lifting_line l;
      l.build(s.blades[k].poses);
      auto& bw = st.blades[k];
      bw.back = l.te;  // impulsive start: the first release sheds the starting vortex
      bw.gamma.assign(l.strips(), 0.0);
      bw.core.resize(l.te.size());
      for (std::size_t j = 0; j < l.te.size(); ++j) bw.core[j] = p_.overlap * l.spacing[j];
      bw.tip_ids.clear();
    }
  }

  // Releases the sheet between the back lines and the start's trailing edges as particles.
  void release(state& st, workspace& ws, const rotor_snapshot& start, long wake_step) const {
    const int p = p_.particles_per_step;
    const bool cut = wake_step < p_.inboard_cutoff_steps && p_.inboard_cutoff_radius > 0;
    for (std::size_t k = 0; k < st.blades.size(); ++k) {
      auto& bw = st.blades[k];
      const auto& ls = ws.line_s[k];
      const auto& loads = start.blades[k].loads;
      const std::size_t n = ls.strips();
      auto& gam = ws.gam;
      auto& prev = ws.prev;
      gam.resize(n);
      prev.assign(bw.gamma.begin(), bw.gamma.end());
      for (std::size_t j = 0; j <= n; ++j)
        bw.core[j] = p_.overlap * std::max((ls.te[j] - bw.back[j]).norm() / p, ls.spacing[j]);
      for (int m = 0; m < p; ++m) {
        const double f0 = double(m) / p, f1 = double(m + 1) / p;
        // circulation of sub-row m, linear in time between the last release and now
        for (std::size_t i = 0; i < n; ++i)
          gam[i] = bw.gamma[i] + f1 * (loads[i].gamma - bw.gamma[i]);
        for (std::size_t j = 0; j <= n; ++j) {
          const vec3 a = bw.back[j] + f0 * (ls.te[j] - bw.back[j]);  // older line
          const vec3 b = bw.back[j] + f1 * (ls.te[j] - bw.back[j]);  // newer line
          const double gl = j > 0 ? gam[j - 1] : 0.0, gr = j < n ? gam[j] : 0.0;
          vec3 alpha = (gl - gr) * (a - b);  // trailing vorticity along the sweep (aft)
          // shed vorticity on the older line of this sub-row, half to each end node
          auto shed = [&](std::size_t i) -> vec3 {
            const vec3 ai = bw.back[i] + f0 * (ls.te[i] - bw.back[i]);
            const vec3 bi = bw.back[i + 1] + f0 * (ls.te[i + 1] - bw.back[i + 1]);
            return (prev[i] - gam[i]) * (bi - ai);
          };
          if (j > 0) alpha += 0.5 * shed(j - 1);
          if (j < n) alpha += 0.5 * shed(j);
          if (cut && ls.radius[j] < p_.inboard_cutoff_radius) continue;
          const std::size_t idx = st.field.add(0.5 * (a + b), alpha, bw.core[j]);
          st.max_shed_strength = std::max(st.max_shed_strength, alpha.norm());
          st.max_shed_core = std::max(st.max_shed_core, bw.core[j]);
          if (j == n) bw.tip_ids.emplace_back(st.field.id(idx), wake_step);
        }
        prev = gam;
      }
    }
  }

  // Sources standing for every blade's bound vortices and trailing legs at fraction f of the
  // step (positions interpolated between the start and end lifting lines; legs end at the
  // tracers, the start's trailing edges being convected).
  void blade_sources(const state& st, workspace& ws, double f, const rotor_snapshot& start,
                     const vpm::target_view<S>& tgt, std::size_t tracers) const {
    ws.src.clear();
    std::size_t ti = tracers;
    for (std::size_t k = 0; k < st.blades.size(); ++k) {
      const auto& ls = ws.line_s[k];
      const auto& le = ws.line_e[k];
      const auto& loads = start.blades[k].loads;
      const auto& bw = st.blades[k];
      const std::size_t n = ls.strips();
      for (std::size_t j = 0; j <= n; ++j, ++ti) {
        const vec3 qc = (1 - f) * ls.qc[j] + f * le.qc[j];
        const vec3 te = (1 - f) * ls.te[j] + f * le.te[j];
        const vec3 tr(double(tgt.x[ti]), double(tgt.y[ti]), double(tgt.z[ti]));
        const double gl = j > 0 ? loads[j - 1].gamma : 0.0, gr = j < n ? loads[j].gamma : 0.0;
        add_source(ws, 0.5 * (qc + te), (gl - gr) * (te - qc), bw.core[j]);
        add_source(ws, 0.5 * (te + tr), (gl - gr) * (tr - te), bw.core[j]);
        if (j < n) {
          const vec3 qc1 = (1 - f) * ls.qc[j + 1] + f * le.qc[j + 1];
          add_source(ws, 0.5 * (qc + qc1), gr * (qc1 - qc), 0.5 * (bw.core[j] + bw.core[j + 1]));
        }
      }
    }
  }

  static void add_source(workspace& ws, const vec3& x, const vec3& a, double sigma) {
    ws.src.x.push_back(S(x[0]));
    ws.src.y.push_back(S(x[1]));
    ws.src.z.push_back(S(x[2]));
    ws.src.ax.push_back(S(a[0]));
    ws.src.ay.push_back(S(a[1]));
    ws.src.az.push_back(S(a[2]));
    ws.src.sigma.push_back(S(sigma));
  }

  // Moves the field by dt; tracers: index of the first tracer (the start's trailing edges).
  void convect(state& st, workspace& ws, double dt, const rotor_snapshot& start,
               std::size_t tracers) const {
    const double t0 = start.time;
    const vec3 fs = start.freestream;
    auto ext = [&](const vpm::target_view<S>& tgt, double t, vpm::induced_view<double> add) {
      const double f = std::clamp((t - t0) / dt, 0.0, 1.0);
      blade_sources(st, ws, f, start, tgt, tracers);
      const bool grad = add.has_gradient();
      ws.out.resize(tgt.n, grad);
      vpm::induced_view<S> iv;
      iv.u = ws.out.u.data();
      iv.v = ws.out.v.data();
      iv.w = ws.out.w.data();
      if (grad)
        for (int q = 0; q < 9; ++q) iv.grad[q] = ws.out.g[q].data();
      vpm::induction_options opt;
      opt.threads = p_.dynamics.induction.threads;
      vpm::simd_evaluator::induce<Kernel, S>(ws.src.view(), tgt, iv, opt);
      // the free stream first, then the blades' vortices: the sum of the field dynamics' free
      // stream, external and induced velocities in the order they are added
      for (std::size_t i = 0; i < tgt.n; ++i) {
        add.u[i] += fs[0] + double(ws.out.u[i]);
        add.v[i] += fs[1] + double(ws.out.v[i]);
        add.w[i] += fs[2] + double(ws.out.w[i]);
      }
      if (grad)
        for (int q = 0; q < 9; ++q)
          for (std::size_t i = 0; i < tgt.n; ++i) add.grad[q][i] += double(ws.out.g[q][i]);
    };
    st.history.time = t0;
    try {
      dyn_.step(st.field, st.history, ws.dynamics, dt, ext);
    } catch (const divergence_error& e) {
      throw divergence_error("free wake, step " + std::to_string(st.steps) + ": " + e.what());
    }
  }

  void guard(const state& st, long step) const {
    const auto& field = st.field;
    const auto d = vpm::diagnose(field);
    if (d.particles == 0) return;
    if (d.max_strength > p_.max_strength_growth * st.max_shed_strength)
      throw divergence_error("free wake diverged at step " + std::to_string(step + 1) +
                             ": particle " + std::to_string(d.max_strength_index) + " (id " +
                             std::to_string(field.id(d.max_strength_index)) +
                             ") has |alpha| = " + azimuth::detail::fmt(d.max_strength) +
                             " m^3/s, more than " + azimuth::detail::fmt(p_.max_strength_growth) +
                             " x the largest shed strength " +
                             azimuth::detail::fmt(st.max_shed_strength) +
                             "; reduce the time step, raise the overlap or turn on relaxation");
    if (d.max_sigma > p_.max_core_growth * st.max_shed_core) {
      std::size_t worst = 0;
      for (std::size_t i = 0; i < field.size(); ++i)
        if (field.sigma(i) >= d.max_sigma) worst = i;
      throw divergence_error("free wake diverged at step " + std::to_string(step + 1) +
                             ": particle " + std::to_string(worst) + " (id " +
                             std::to_string(field.id(worst)) + ") has core " +
                             azimuth::detail::fmt(d.max_sigma) + " m, more than " +
                             azimuth::detail::fmt(p_.max_core_growth) +
                             " x the largest shed core " + azimuth::detail::fmt(st.max_shed_core));
    }
  }

  vortex_particles_params p_;
  Evaluator ev_;
  dynamics_type dyn_;
};

static_assert(circulation_coupled_wake<vortex_particles<>> &&
              linear_bound_wake<vortex_particles<>>);

}  // namespace azimuth::wake

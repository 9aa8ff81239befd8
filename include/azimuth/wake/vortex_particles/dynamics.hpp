// Evolution of a vortex particle field: convection, stretching, core spreading, relaxation, RK.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "azimuth/core/error.hpp"
#include "azimuth/core/types.hpp"
#include "azimuth/wake/vortex_particles/evaluators.hpp"
#include "azimuth/wake/vortex_particles/particle_field.hpp"
#include "azimuth/wake/vortex_particles/views.hpp"

namespace azimuth::vpm {

// --- parameters -----------------------------------------------------------------------------

/// Vortex stretching term of d alpha_p / dt.
enum class stretching_scheme {
  none,        ///< alpha constant (pure convection)
  classic,     ///< (alpha_p . grad) u (x_p): d alpha_i/dt = (du_i/dx_j) alpha_j
  transposed,  ///< (grad u)^T alpha_p: d alpha_i/dt = (du_j/dx_i) alpha_j; conserves sum alpha
};

/// Viscous diffusion model.
enum class diffusion_scheme {
  none,            ///< inviscid
  core_spreading,  ///< d sigma^2/dt = 2 nu (alpha unchanged), integrated exactly by every scheme
};

/// Time integration scheme of the particle ODEs.
enum class time_scheme {
  euler,  ///< forward Euler, 1 evaluation per step, order 1
  rk3,    ///< Williamson low-storage RK3, 3 evaluations per step, order 3
  ab2,    ///< Adams-Bashforth 2 (variable step), 1 evaluation per step, order 2; Euler start.
          ///< The history follows the particles by id across additions and removals: a
          ///< particle without a previous rate takes an Euler step
};

/// Immutable parameters of the field dynamics (a small value type).
struct field_dynamics_params {
  stretching_scheme stretching = stretching_scheme::transposed;  ///< stretching term
  diffusion_scheme diffusion = diffusion_scheme::none;           ///< viscous model
  double viscosity = 0;                       ///< kinematic viscosity nu [m^2/s] (core spreading)
  time_scheme integrator = time_scheme::rk3;  ///< time scheme
  /// Pedrizzetti relaxation factor f per step, in [0, 1] (0 = off): after the first evaluation of
  /// each step alpha_p <- (1 - f) alpha_p + f |alpha_p| omega_hat(x_p).
  double relaxation = 0;
  vec3 freestream = vec3::Zero();  ///< uniform velocity added to the induced one [m/s]
  /// Symmetric core and thread count of the induction sums (induction_options::self is set by
  /// the integrator).
  induction_options induction{};
  /// Runaway guard: a step throws divergence_error when max |alpha| exceeds this factor times
  /// the largest max |alpha| seen when the field was last structurally changed (0 = off).
  double max_strength_growth = 1e6;

  /// Throws parameter_error on an inconsistent set.
  void validate() const {
    require_non_negative(viscosity, "field_dynamics_params.viscosity");
    require(diffusion == diffusion_scheme::none || viscosity > 0, "field_dynamics_params.viscosity",
            "core spreading needs a positive viscosity");
    require_finite(relaxation, "field_dynamics_params.relaxation");
    require(relaxation >= 0 && relaxation <= 1, "field_dynamics_params.relaxation",
            "Pedrizzetti factor must be in [0, 1], got ", relaxation);
    for (int k = 0; k < 3; ++k) require_finite(freestream[k], "field_dynamics_params.freestream");
    require_non_negative(max_strength_growth, "field_dynamics_params.max_strength_growth");
    require(induction.threads >= 0, "field_dynamics_params.induction.threads", "must be >= 0");
  }
};

// --- diagnostics ----------------------------------------------------------------------------

/// Integral invariants and extrema of a field (all sums in double, serial, deterministic).
struct field_diagnostics {
  std::size_t particles = 0;            ///< number of particles
  vec3 total_vorticity = vec3::Zero();  ///< sum alpha_p [m^4/s]
  vec3 linear_impulse = vec3::Zero();   ///< 1/2 sum x_p x alpha_p [m^5/s]
  vec3 angular_impulse = vec3::Zero();  ///< 1/3 sum x_p x (x_p x alpha_p) [m^6/s]
  double max_strength = 0;              ///< max |alpha_p| [m^4/s]
  std::size_t max_strength_index = 0;   ///< index of that particle
  double min_sigma = 0, max_sigma = 0;  ///< core size range [m]
};

/// Computes the diagnostics of a field (about the frame origin).
template <class S>
field_diagnostics diagnose(const particle_field<S>& f) {
  field_diagnostics d;
  d.particles = f.size();
  if (f.empty()) return d;
  d.min_sigma = d.max_sigma = f.sigma(0);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const vec3 x = f.position(i), a = f.alpha(i);
    d.total_vorticity += a;
    const vec3 xa = x.cross(a);
    d.linear_impulse += 0.5 * xa;
    d.angular_impulse += (1.0 / 3.0) * x.cross(xa);
    const double s = a.norm();
    if (s > d.max_strength) {
      d.max_strength = s;
      d.max_strength_index = i;
    }
    d.min_sigma = std::min(d.min_sigma, f.sigma(i));
    d.max_sigma = std::max(d.max_sigma, f.sigma(i));
  }
  return d;
}

/// Throws divergence_error naming the step, the particle (index and id) and the value of the
/// first non-finite position, strength or core size, or of a non-positive core size.
template <class S>
void check_finite(const particle_field<S>& f, std::uint64_t step) {
  static constexpr const char* names[7] = {"x", "y", "z", "alpha_x", "alpha_y", "alpha_z", "sigma"};
  const S* arr[7] = {f.x(), f.y(), f.z(), f.ax(), f.ay(), f.az(), f.sigma()};
  for (std::size_t i = 0; i < f.size(); ++i) {
    for (int k = 0; k < 7; ++k) {
      const double v = double(arr[k][i]);
      if (!std::isfinite(v) || (k == 6 && !(v > 0)))
        throw divergence_error("vortex particles diverged at step " + std::to_string(step) +
                               ": particle " + std::to_string(i) + " (id " +
                               std::to_string(f.id(i)) + ") has " + names[k] + " = " +
                               ::azimuth::detail::fmt(v));
    }
  }
}

// --- velocity at external points ------------------------------------------------------------

/// Reusable scratch of `induced_velocity`: target coordinates and outputs, grown on demand and
/// kept between calls, so repeated evaluations (every stage of a rotor step) do not allocate.
template <class S, class Out>
struct point_workspace {
  aligned_vector<S> x, y, z;
  aligned_vector<Out> u, v, w;
  /// Sizes every array for m points (capacity is kept when shrinking).
  void resize(std::size_t m) {
    for (auto* a : {&x, &y, &z}) a->resize(m);
    for (auto* a : {&u, &v, &w}) a->resize(m);
  }
};

/// Velocity [m/s] induced by the particles of f at arbitrary points [m] (e.g. blade stations),
/// same frame as the field, computed by the evaluator ev (which keeps its own scratch, e.g. the
/// tree's buffers), with caller-owned scratch `ws` (no allocation in this function once ws is
/// large enough). Targets have no core: opt.symmetric_core must be false; opt.self is ignored
/// (forced false). Writes out[k] (not accumulated). Throws parameter_error on a size mismatch
/// or a symmetric core request.
template <class Kernel, class E, class S>
requires induction_evaluator<std::remove_cvref_t<E>>
void induced_velocity(const particle_field<S>& f, std::span<const vec3> points, std::span<vec3> out,
                      point_workspace<S, typename std::remove_cvref_t<E>::template output<S>>& ws,
                      E&& ev, induction_options opt = {}) {
  require(points.size() == out.size(), "induced_velocity.out",
          "must have as many entries as points");
  require(!opt.symmetric_core, "induced_velocity.opt.symmetric_core",
          "external points have no core size");
  opt.self = false;
  using out_t = typename std::remove_cvref_t<E>::template output<S>;
  const std::size_t m = points.size();
  if (f.empty() || m == 0) {
    for (auto& o : out) o.setZero();
    return;
  }
  ws.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    ws.x[k] = S(points[k][0]);
    ws.y[k] = S(points[k][1]);
    ws.z[k] = S(points[k][2]);
  }
  induced_view<out_t> iv;
  iv.u = ws.u.data();
  iv.v = ws.v.data();
  iv.w = ws.w.data();
  ev.template induce<Kernel, S>(
      f.view(), target_view<S>{ws.x.data(), ws.y.data(), ws.z.data(), nullptr, m}, iv, opt);
  for (std::size_t k = 0; k < m; ++k)
    out[k] = vec3(double(ws.u[k]), double(ws.v[k]), double(ws.w[k]));
}

/// As above with scratch allocated for this call only.
template <class Kernel, class E, class S>
requires induction_evaluator<std::remove_cvref_t<E>>
void induced_velocity(const particle_field<S>& f, std::span<const vec3> points, std::span<vec3> out,
                      E&& ev, induction_options opt = {}) {
  point_workspace<S, typename std::remove_cvref_t<E>::template output<S>> ws;
  induced_velocity<Kernel>(f, points, out, ws, ev, opt);
}

/// As above with a default-constructed Evaluator (reference_evaluator: the double oracle;
/// simd_evaluator; tree_evaluator with its default parameters and crossover) and caller-owned
/// scratch `ws`.
template <class Kernel, class Evaluator = reference_evaluator, class S>
requires induction_evaluator<Evaluator>
void induced_velocity(const particle_field<S>& f, std::span<const vec3> points, std::span<vec3> out,
                      point_workspace<S, typename Evaluator::template output<S>>& ws,
                      induction_options opt = {}) {
  Evaluator ev{};
  induced_velocity<Kernel>(f, points, out, ws, ev, opt);
}

/// As above with scratch allocated for this call only (convenient for one-off evaluations).
template <class Kernel, class Evaluator = reference_evaluator, class S>
requires induction_evaluator<Evaluator>
void induced_velocity(const particle_field<S>& f, std::span<const vec3> points, std::span<vec3> out,
                      induction_options opt = {}) {
  point_workspace<S, typename Evaluator::template output<S>> ws;
  Evaluator ev{};
  induced_velocity<Kernel>(f, points, out, ws, ev, opt);
}

// --- the integrator -------------------------------------------------------------------------

/// No external velocity: the default of field_integrator::step.
struct no_external_velocity {
  /// Adds nothing.
  template <class S>
  void operator()(const target_view<S>&, double, induced_view<double>) const noexcept {}
};

/// What the dynamics of a field carries from step to step besides the particles (a value: copy
/// it with the field to save a run, assign both to restore it): the simulated time, counters,
/// the strength reference of the runaway guard and the Adams-Bashforth history.
struct field_history {
  double time = 0;                      ///< simulated time [s]
  std::uint64_t steps = 0;              ///< steps taken
  std::uint64_t evaluations = 0;        ///< induction evaluations (N^2 sums), for cost accounting
  double strength_ref = 0;              ///< largest max |alpha| at a structural change [m^4/s]
  bool has_prev = false;                ///< AB2 history valid
  std::uint64_t prev_revision = 0;      ///< field revision the history belongs to
  double prev_dt = 0;                   ///< step of the history [s]
  std::vector<std::uint64_t> prev_ids;  ///< AB2: particle ids of the history, increasing
  /// AB2: previous rates (x, y, z, ax, ay, az, sigma^2) of the particles prev_ids, in double.
  std::array<aligned_vector<double>, 7> prev;
};

/// Saves or restores a field_history (core/archive.hpp).
template <class Ar>
void serialize(Ar& ar, field_history& h) {
  ar("time", h.time);
  ar("steps", h.steps);
  ar("evaluations", h.evaluations);
  ar("strength_ref", h.strength_ref);
  ar("has_prev", h.has_prev);
  ar("prev_revision", h.prev_revision);
  ar("prev_dt", h.prev_dt);
  ar("prev_ids", h.prev_ids);
  for (int k = 0; k < 7; ++k) ar("prev" + std::to_string(k), h.prev[k]);
}

/// Scratch memory of a field_dynamics (reallocated when the field grows), with the evaluator
/// that does the sums (its buffers, e.g. the tree's, are scratch too).
template <class Evaluator, class Out>
struct field_workspace {
  Evaluator evaluator{};  ///< evaluator of the induction sums (a copy of the model's)
  /// Induced velocity and gradient at the particles (kernel output type).
  aligned_vector<Out> u, v, w;
  std::array<aligned_vector<Out>, 9> grad;  ///< grad[3i+j] = du_i/dx_j
  /// Per-particle rates (x, y, z, ax, ay, az, sigma^2) in double: current stage and RK3
  /// accumulator, and the double-precision copy of the external velocity.
  std::array<aligned_vector<double>, 7> rate, acc;
  aligned_vector<double> eu, ev, ew;
  std::array<aligned_vector<double>, 9> egrad;
  std::vector<std::uint8_t> has_history;  ///< AB2: particle i has a previous rate

  /// Sizes every array for n particles (gradients only when needed).
  void resize(std::size_t n, bool gradient) {
    for (auto* a : {&u, &v, &w}) a->resize(n);
    for (auto& g : grad) g.resize(gradient ? n : 0);
    for (auto& r : rate) r.resize(n);
    for (auto& r : acc) r.resize(n);
    for (auto* a : {&eu, &ev, &ew}) a->resize(n);
    for (auto& g : egrad) g.resize(gradient ? n : 0);
  }
};

/// The dynamics of a particle_field<S> with the induction of Kernel computed by Evaluator (an
/// induction_evaluator: reference_evaluator, simd_evaluator or tree_evaluator): an immutable
/// model (parameters and the evaluator's settings) that advances a field and its history
/// (`state`, a field_history) with scratch in a `workspace`.
///
/// The particle ODEs (inertial frame, SI units):
///   dx_p/dt      = U_inf + u_ext(x_p, t) + u(x_p),    u = induced velocity of the other particles
///   dalpha_p/dt  = S(alpha_p, grad u(x_p))             (classic / transposed / none)
///   dsigma_p^2/dt = 2 nu                               (core spreading)
/// plus, once per step, the Pedrizzetti relaxation of alpha toward the local vorticity
/// direction omega_hat = curl u / |curl u|, where curl u is taken from the gradient of the
/// particles' induced velocity (the particle's own, antisymmetric, contribution is excluded, as
/// in FLOWVPM; the external velocity's curl is not vorticity of this field and is left out).
template <class Kernel, class S = double, induction_evaluator Evaluator = reference_evaluator>
class field_dynamics {
 public:
  using out_t = typename Evaluator::template output<S>;  ///< induction output scalar
  using state = field_history;
  using workspace = field_workspace<Evaluator, out_t>;

  /// Validates and stores the parameters (throws parameter_error), with a default evaluator.
  explicit field_dynamics(field_dynamics_params p = {}) : p_(std::move(p)) { p_.validate(); }
  /// Validates and stores the parameters, with the evaluator ev (e.g. a tree_evaluator with
  /// its own theta, order and crossover).
  field_dynamics(field_dynamics_params p, Evaluator ev) : p_(std::move(p)), ev_(std::move(ev)) {
    p_.validate();
  }

  /// The parameters.
  const field_dynamics_params& params() const noexcept { return p_; }
  /// Scratch for steps of this model (a copy of its evaluator).
  workspace make_workspace() const {
    workspace ws;
    ws.evaluator = ev_;
    return ws;
  }

  /// Advances f and its history h by dt [s] > 0. ext(targets, t, add) adds, for the particles
  /// at time t, an external velocity into add.u/v/w [m/s] (e.g. bound vortices of blades) and,
  /// when add.has_gradient(), its gradient into add.grad (du_i/dx_j [1/s]); arrays arrive
  /// zeroed. Throws divergence_error if the field becomes non-finite or its strength runs away.
  template <class External>
  void step(particle_field<S>& f, state& h, workspace& ws, double dt, External&& ext) const {
    require_positive(dt, "field_integrator.step.dt");
    const std::size_t n = f.size();
    bool remapped = false;
    if (f.revision() != h.prev_revision) {
      // AB2: carry the previous rates over to the particles that survived, by id
      remapped = p_.integrator == time_scheme::ab2 && h.has_prev && remap_history(f, h, ws);
      h.has_prev = remapped;
      h.strength_ref = std::max(h.strength_ref, diagnose(f).max_strength);
    }
    if (n > 0) {
      ws.resize(n, needs_gradient());
      if (!remapped) ws.has_history.assign(n, 1);
      switch (p_.integrator) {
        case time_scheme::euler:
          evaluate(f, h, ws, h.time, ext, true);
          update(f, dt, ws.rate);
          break;
        case time_scheme::ab2:
          evaluate(f, h, ws, h.time, ext, true);
          if (h.has_prev) {
            const double r = dt / h.prev_dt;
            const double c1 = 1.0 + 0.5 * r, c0 = -0.5 * r;
            for (int k = 0; k < 7; ++k)
              for (std::size_t i = 0; i < n; ++i)
                ws.acc[k][i] =
                    ws.has_history[i] ? c1 * ws.rate[k][i] + c0 * h.prev[k][i] : ws.rate[k][i];
            update(f, dt, ws.acc);
          } else {
            update(f, dt, ws.rate);
          }
          std::swap(h.prev, ws.rate);
          h.has_prev = true;
          h.prev_dt = dt;
          h.prev_ids.resize(n);
          for (std::size_t i = 0; i < n; ++i) h.prev_ids[i] = f.id(i);
          break;
        case time_scheme::rk3: {
          static constexpr double a[3] = {0.0, -5.0 / 9.0, -153.0 / 128.0};
          static constexpr double b[3] = {1.0 / 3.0, 15.0 / 16.0, 8.0 / 15.0};
          static constexpr double c[3] = {0.0, 1.0 / 3.0, 3.0 / 4.0};
          for (int s = 0; s < 3; ++s) {
            evaluate(f, h, ws, h.time + c[s] * dt, ext, s == 0);
            for (int k = 0; k < 7; ++k)
              for (std::size_t i = 0; i < n; ++i)
                ws.acc[k][i] = a[s] * ws.acc[k][i] + dt * ws.rate[k][i];
            update(f, b[s], ws.acc);
          }
          break;
        }
      }
      f.age_by(dt);
    }
    h.time += dt;
    ++h.steps;
    h.prev_revision = f.revision();
    check_finite(f, h.steps);
    if (p_.max_strength_growth > 0 && h.strength_ref > 0) {
      const auto d = diagnose(f);
      if (d.max_strength > p_.max_strength_growth * h.strength_ref)
        throw divergence_error("vortex particles diverged at step " + std::to_string(h.steps) +
                               ": particle " + std::to_string(d.max_strength_index) + " (id " +
                               std::to_string(f.id(d.max_strength_index)) +
                               ") has |alpha| = " + ::azimuth::detail::fmt(d.max_strength) + " > " +
                               ::azimuth::detail::fmt(p_.max_strength_growth) + " x reference " +
                               ::azimuth::detail::fmt(h.strength_ref));
    }
  }

  /// Velocity [m/s] at particle i from the last evaluation (induced + freestream + external),
  /// valid after a step for the particles of its last stage.
  vec3 last_velocity(const state& h, const workspace& ws, std::size_t i) const {
    const auto& r = p_.integrator == time_scheme::ab2 ? h.prev : ws.rate;  // AB2 swapped them
    return {r[0].at(i), r[1].at(i), r[2].at(i)};
  }

 private:
  // Reorders the AB2 history (rates of the particles with h.prev_ids) to the particles of f,
  // matching ids (both increasing: ids are given in creation order and removal is stable);
  // ws.has_history[i] tells which particles have one. False when no particle survived.
  static bool remap_history(const particle_field<S>& f, state& h, workspace& ws) {
    const std::size_t n = f.size(), m = h.prev_ids.size();
    if (m == 0 || n == 0 || h.prev[0].size() < m) return false;
    ws.has_history.assign(n, 0);
    for (auto& r : ws.acc) r.resize(n);
    std::size_t j = 0, found = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t id = f.id(i);
      if (i > 0 && id <= f.id(i - 1)) return false;  // not in creation order: no history
      while (j < m && h.prev_ids[j] < id) ++j;
      if (j < m && h.prev_ids[j] == id) {
        for (int k = 0; k < 7; ++k) ws.acc[k][i] = h.prev[k][j];
        ws.has_history[i] = 1;
        ++found;
      } else {
        for (int k = 0; k < 7; ++k) ws.acc[k][i] = 0.0;
      }
    }
    std::swap(h.prev, ws.acc);
    return found > 0;
  }

  bool needs_gradient() const noexcept {
    return p_.stretching != stretching_scheme::none || p_.relaxation > 0;
  }

  // Fills ws.rate with the right-hand side at the field's current state and time t.
  // first: the first evaluation of the step (where relaxation is applied).
  template <class External>
  void evaluate(particle_field<S>& f, state& h, workspace& ws, double t, External& ext,
                bool first) const {
    const std::size_t n = f.size();
    const bool grad = needs_gradient();
    induced_view<out_t> iv;
    iv.u = ws.u.data();
    iv.v = ws.v.data();
    iv.w = ws.w.data();
    if (grad)
      for (int k = 0; k < 9; ++k) iv.grad[k] = ws.grad[k].data();
    induction_options opt = p_.induction;
    opt.self = true;
    ws.evaluator.template induce<Kernel, S>(f.view(), f.targets(), iv, opt);
    ++h.evaluations;

    // External velocity (double, zeroed, then added).
    induced_view<double> ev;
    ev.u = ws.eu.data();
    ev.v = ws.ev.data();
    ev.w = ws.ew.data();
    std::fill(ws.eu.begin(), ws.eu.end(), 0.0);
    std::fill(ws.ev.begin(), ws.ev.end(), 0.0);
    std::fill(ws.ew.begin(), ws.ew.end(), 0.0);
    if (grad)
      for (int k = 0; k < 9; ++k) {
        std::fill(ws.egrad[k].begin(), ws.egrad[k].end(), 0.0);
        ev.grad[k] = ws.egrad[k].data();
      }
    ext(f.targets(), t, ev);

    S* ax = f.ax();
    S* ay = f.ay();
    S* az = f.az();
    const double nu2 = p_.diffusion == diffusion_scheme::core_spreading ? 2.0 * p_.viscosity : 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      ws.rate[0][i] = p_.freestream[0] + ws.eu[i] + double(ws.u[i]);
      ws.rate[1][i] = p_.freestream[1] + ws.ev[i] + double(ws.v[i]);
      ws.rate[2][i] = p_.freestream[2] + ws.ew[i] + double(ws.w[i]);
      ws.rate[6][i] = nu2;
      if (!grad) {
        ws.rate[3][i] = ws.rate[4][i] = ws.rate[5][i] = 0.0;
        continue;
      }
      mat3 g;  // g(r, c) = du_r/dx_c
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c)
          g(r, c) = double(ws.grad[3 * r + c][i]) + ws.egrad[3 * r + c][i];
      vec3 a{double(ax[i]), double(ay[i]), double(az[i])};
      if (first && p_.relaxation > 0) {
        // the particles' own vorticity: the external velocity (e.g. blades' bound vortices)
        // is not vorticity of this field
        mat3 gi;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) gi(r, c) = double(ws.grad[3 * r + c][i]);
        const vec3 omega(gi(2, 1) - gi(1, 2), gi(0, 2) - gi(2, 0), gi(1, 0) - gi(0, 1));
        const double on = omega.norm();
        if (on > 0 && std::isfinite(on)) {
          const double fr = p_.relaxation;
          a = (1.0 - fr) * a + (fr * a.norm() / on) * omega;
          ax[i] = S(a[0]);
          ay[i] = S(a[1]);
          az[i] = S(a[2]);
        }
      }
      vec3 da = vec3::Zero();
      if (p_.stretching == stretching_scheme::classic)
        da = g * a;
      else if (p_.stretching == stretching_scheme::transposed)
        da = g.transpose() * a;
      ws.rate[3][i] = da[0];
      ws.rate[4][i] = da[1];
      ws.rate[5][i] = da[2];
    }
  }

  // q <- q + c * inc for every state component (sigma through sigma^2).
  void update(particle_field<S>& f, double c,
              const std::array<aligned_vector<double>, 7>& inc) const {
    S* arr[6] = {f.x(), f.y(), f.z(), f.ax(), f.ay(), f.az()};
    const std::size_t n = f.size();
    for (int k = 0; k < 6; ++k)
      for (std::size_t i = 0; i < n; ++i) arr[k][i] = S(double(arr[k][i]) + c * inc[k][i]);
    if (p_.diffusion != diffusion_scheme::none) {
      S* sg = f.sigma();
      for (std::size_t i = 0; i < n; ++i) {
        const double s = double(sg[i]);
        sg[i] = S(std::sqrt(s * s + c * inc[6][i]));
      }
    }
  }

  field_dynamics_params p_;
  Evaluator ev_{};
};

/// A field_dynamics with its history and workspace in one object: the convenient stepper for a
/// program that advances one field (the vortex-ring driver, tests). Parameters are fixed at
/// construction; one integrator advances one field.
template <class Kernel, class S = double, induction_evaluator Evaluator = reference_evaluator>
class field_integrator {
 public:
  using dynamics_type = field_dynamics<Kernel, S, Evaluator>;
  using out_t = typename dynamics_type::out_t;  ///< induction output scalar

  /// Validates and stores the parameters (throws parameter_error), with a default evaluator.
  explicit field_integrator(field_dynamics_params p = {})
      : dyn_(std::move(p)), ws_(dyn_.make_workspace()) {}
  /// Validates and stores the parameters, with the evaluator ev.
  field_integrator(field_dynamics_params p, Evaluator ev)
      : dyn_(std::move(p), std::move(ev)), ws_(dyn_.make_workspace()) {}

  /// The parameters.
  const field_dynamics_params& params() const noexcept { return dyn_.params(); }
  /// The dynamics model.
  const dynamics_type& dynamics() const noexcept { return dyn_; }
  /// The evaluator of the induction sums (e.g. tree_evaluator::stats, last_was_tree).
  const Evaluator& evaluator() const noexcept { return ws_.evaluator; }
  /// The history (time, counters, AB2 rates): a value, saved and restored with the field.
  const field_history& history() const noexcept { return h_; }
  /// Replaces the history (a restart).
  void set_history(field_history h) { h_ = std::move(h); }
  /// Simulated time [s] (sum of the steps taken, plus the start time).
  double time() const noexcept { return h_.time; }
  /// Sets the simulated time [s] (e.g. the start time).
  void set_time(double t) {
    require_finite(t, "field_integrator.set_time.t");
    h_.time = t;
  }
  /// Number of steps taken.
  std::uint64_t steps() const noexcept { return h_.steps; }
  /// Induction evaluations done (N^2 sums), for cost accounting.
  std::uint64_t evaluations() const noexcept { return h_.evaluations; }
  /// Forgets the multistep history (the next AB2 step is an Euler step).
  void reset_history() noexcept { h_.has_prev = false; }

  /// Advances f by dt [s] > 0 without an external velocity.
  void step(particle_field<S>& f, double dt) { step(f, dt, no_external_velocity{}); }
  /// Advances f by dt [s] > 0 with an external velocity (field_dynamics::step).
  template <class External>
  void step(particle_field<S>& f, double dt, External&& ext) {
    dyn_.step(f, h_, ws_, dt, ext);
  }
  /// Velocity [m/s] at particle i from the last evaluation (field_dynamics::last_velocity).
  vec3 last_velocity(std::size_t i) const { return dyn_.last_velocity(h_, ws_, i); }

 private:
  dynamics_type dyn_;
  typename dynamics_type::workspace ws_;
  field_history h_;
};

}  // namespace azimuth::vpm

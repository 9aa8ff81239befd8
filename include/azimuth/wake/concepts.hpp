// The wake policy concepts: a const model with a value state and a workspace; induced velocity
// at points of the hub frame, advanced once per step; the split a circulation-coupled wake
// offers the solver's fixed point.
#pragma once

#include <concepts>
#include <span>

#include "azimuth/core/stage_types.hpp"
#include "azimuth/core/types.hpp"

namespace azimuth::wake {

namespace detail {
/// Evaluation callable of the shape the solver passes to `initialize`: the rotor's snapshot
/// (poses and loads) evaluated with the wake in the given state.
template <class State>
struct probe_evaluate {
  const rotor_snapshot& operator()(const State&) const;
};
}  // namespace detail

/// A wake policy (requirements table in docs/concepts.md). The policy object is the immutable
/// model (parameters); what changes in time is `W::state` (a value: copy it to save the wake,
/// assign it to restore), what is scratch is `W::workspace` (one per concurrent evaluation).
///  - `w.make_workspace()`: scratch for evaluations and steps of this wake;
///  - `w.initialize(state, ws, snapshot, evaluate)`: the state at the start of a run, for the
///    snapshot's poses (zero loads). A wake whose start depends on the rotor's loads converges it
///    here: `evaluate(state)` returns the rotor's snapshot with the loads evaluated in that state
///    (wake::frozen solves its momentum balance so); a wake that starts empty ignores it;
///  - `w.induced_velocity(state, ws, snapshot, points, out)`: induced velocity [m/s] in the hub
///    frame H at points [m] in H. Const: the wake is frozen during a step, and concurrent calls
///    with distinct workspaces are safe. `snapshot` carries the rotor's poses and loads at the
///    instant of the evaluation (every Runge-Kutta stage);
///  - `w.advance(state, ws, dt, start, end)`: moves the state from t to t + dt after the blades
///    moved. `start` is the snapshot at t (poses and loads); `end` holds the poses at t + dt (its
///    loads are not yet solved and are zero: the circulation at t + dt is solved with the moved
///    wake);
///  - `W::circulation_coupled`: true when the induced velocity depends on the circulation being
///    solved in the same evaluation, so the solver iterates loads and wake to a fixed point
///    (such a wake also models `circulation_coupled_wake`).
template <class W>
concept wake_model = std::semiregular<typename W::state> &&
    requires(const W& w, typename W::state& st, const typename W::state& cst,
             typename W::workspace& ws, const rotor_snapshot& s, std::span<const vec3> points,
             std::span<vec3> out, double dt, detail::probe_evaluate<typename W::state> eval) {
  { w.make_workspace() } -> std::same_as<typename W::workspace>;
  w.initialize(st, ws, s, eval);
  w.induced_velocity(cst, ws, s, points, out);
  w.advance(st, ws, dt, s, s);
  { W::circulation_coupled } -> std::convertible_to<bool>;
};

/// A wake whose induced velocity depends on the bound circulation of the snapshot, split so that
/// the solver's fixed point on Gamma re-evaluates only the part that changes:
///  - `w.free_velocity(state, ws, snapshot, points, out)` [m/s]: the part independent of the
///    snapshot's circulation (the free wake already shed), written to out;
///  - `w.bound_velocity(state, ws, snapshot, points, out)` [m/s]: the part set by the snapshot's
///    poses and circulation (bound vortices and the attached near wake), written to out;
///  - induced_velocity = free_velocity + bound_velocity.
template <class W>
concept circulation_coupled_wake = wake_model<W> && W::circulation_coupled &&
    requires(const W& w, const typename W::state& cst, typename W::workspace& ws,
             const rotor_snapshot& s, std::span<const vec3> points, std::span<vec3> out) {
  w.free_velocity(cst, ws, s, points, out);
  w.bound_velocity(cst, ws, s, points, out);
};

/// Optional fast path of a circulation-coupled wake whose bound part is linear in the
/// circulation: `w.bound_influence(state, ws, snapshot, points, A, b)` fills A (3 m x n: rows
/// 3i..3i+2 the velocity [m/s] at point i, column j per unit Gamma [m^2/s] of station j, stations
/// numbered blade by blade, root to tip) and b (3 m: the part independent of the circulation), so
/// that bound_velocity = b + A Gamma. The solver then solves the circulation by Newton's method
/// with this Jacobian instead of the relaxed fixed point (robust where strips are narrower than
/// the chord and the near-wake feedback is strong).
template <class W>
concept linear_bound_wake = circulation_coupled_wake<W> &&
    requires(const W& w, const typename W::state& cst, typename W::workspace& ws,
             const rotor_snapshot& s, std::span<const vec3> points, matx& a, vecx& b) {
  w.bound_influence(cst, ws, s, points, a, b);
};

}  // namespace azimuth::wake

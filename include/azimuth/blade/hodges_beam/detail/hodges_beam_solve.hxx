// Definitions of hodges_beam's solvers: Newton, static, consistent initial rates, generalized-alpha
// steps, station loads. Compiled in every translation unit (header-only), or once
// (AZIMUTH_BEAM_SEPARATE_COMPILATION, detail/config.hpp).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "azimuth/blade/hodges_beam/hodges_beam.hpp"

namespace azimuth::blade {

AZIMUTH_BEAM_DECL void hodges_beam::rescale(vecx& x, vecx* x_dot) const {
  using namespace azimuth::detail;
  for (int i = 0; i < node_count(); ++i) {
    const auto& nc = sys_.nodes[i];
    const int o = sys_.node_offset(i) + 3;
    if (!nc.interior) {
      const auto& v = i == 0 ? p_.root : p_.tip;
      bool ok = true;
      for (int k = 3; k < 6; ++k) ok = ok && (!nc.prescribed[k] || v.value[k] == 0);
      if (!ok) continue;
    }
    vec3 c;  // components along the condition's rotation axes (prescribed ones are zero)
    vec3 cd;
    for (int k = 0; k < 3; ++k) {
      const bool pr = nc.prescribed[3 + k];
      c[k] = pr ? 0.0 : x[o + k];
      cd[k] = pr || !x_dot ? 0.0 : (*x_dot)[o + k];
    }
    if (c.norm() <= detail_beam::rescale_threshold) continue;
    const vec3 cs = wm::rescaled(c);
    const vec3 cds = wm::d_rescaled(c) * cd;
    for (int k = 0; k < 3; ++k) {
      if (nc.prescribed[3 + k]) continue;
      x[o + k] = cs[k];
      if (x_dot) (*x_dot)[o + k] = cds[k];
    }
  }
}

template <class Eval>
bool hodges_beam::newton(vecx& x, workspace& ws, Eval&& eval, const newton_settings& st,
                         bool rescale_nodes, double& res, double& stp,
                         const transient_settings* reuse, double ax, double av) const {
  const auto& rr = sys_.row_ref;
  const auto& cr = sys_.col_ref;
  res = stp = std::numeric_limits<double>::infinity();
  const bool may_reuse = reuse && reuse->reuse_jacobian;
  if (!may_reuse || ws.lu_ax_ != ax || ws.lu_av_ != av) ws.lu_reusable_ = false;
  double prev_res = std::numeric_limits<double>::infinity(), prev_stp = prev_res;
  bool last_reused = false;  // the last update was made with an older factorization
  int fresh_count = 0;
  const auto scaled_residual = [&] {
    // NaN-propagating maximum (Eigen's maxCoeff may skip a NaN)
    double m = 0;
    for (int j = 0; j < sys_.size(); ++j) {
      const double v = std::abs(ws.r_[j] / rr[j]);
      if (!(v <= m)) m = v;
    }
    return m;
  };
  // The residual test follows a step tolerance loosened by the caller (a fixed point on external
  // loads that are not in the Jacobian, e.g. the elastic blade in a free wake at 1e-5: there the
  // residual after an update is of the order of the update, up to twice it).
  const double residual_tol = std::max(st.residual_tolerance, 100 * st.tolerance);
  bool step_small = false;  // the last increment was below the step tolerance
  for (int it = 0; fresh_count < st.max_iterations && it < 3 * st.max_iterations; ++it) {
    ws.iterations_ = it + 1;
    bool have_lu = may_reuse && ws.lu_reusable_;
    if (step_small) {
      // Converged only if the equations hold at the new iterate: a small increment alone may
      // come from an ill-conditioned tangent (a stall, e.g. a bending stiffness 1e-20 of the
      // others) rather than from a solution.
      eval(x, ws.r_, nullptr);
      res = scaled_residual();
      if (res <= residual_tol) return true;
      if (!std::isfinite(res)) return false;
      if (!have_lu) eval(x, ws.r_, ws.jac_.valuePtr());
    } else {
      eval(x, ws.r_, have_lu ? nullptr : ws.jac_.valuePtr());
      res = scaled_residual();
    }
    step_small = false;
    if (last_reused && !(res < prev_res)) {
      // The update made with an old factorization did not reduce the residual: undo it and
      // continue from there with a fresh Jacobian.
      x = ws.xdsave_;
      ws.lu_reusable_ = have_lu = false;
      eval(x, ws.r_, ws.jac_.valuePtr());
      res = scaled_residual();
    }
    if (!std::isfinite(res)) return false;
    if (res < 1e-14) {
      stp = 0;
      return true;
    }
    if (!have_lu) {
      bool regularized = false;
      if (!factorize(ws)) {
        // A tangent singular at this iterate only (e.g. a hinged blade before its centrifugal
        // tension builds up) gets a soft spring on the kinematic unknowns for this update.
        const double jmax = ws.jac_.coeffs().cwiseAbs().maxCoeff();
        for (int j = 0; j < sys_.size(); ++j)
          if (sys_.cclass[j] == azimuth::detail::beam::col_slot)
            ws.jac_.coeffRef(j, j) += 1e-8 * jmax;
        regularized = true;
        if (!factorize(ws))
          throw divergence_error(
              "hodges_beam: singular tangent matrix (" + ws.lu_->lastErrorMessage() +
              "): the beam is under-constrained (check the root and tip conditions) or at a "
              "bifurcation; scaled residual " +
              azimuth::detail::fmt(res));
      }
      ++fresh_count;
      if (may_reuse && !regularized) {
        ws.lu_reusable_ = true;
        ws.lu_ax_ = ax;
        ws.lu_av_ = av;
      }
    }
    ws.dx_ = -(ws.r_.array() / rr.array()).matrix();
    lu_solve(ws, ws.dx_);
    ws.dx_.array() *= cr.array();
    if (!ws.dx_.allFinite()) return false;
    // Limit the rotation change of any node per iterate (a safeguarded Newton step).
    double dc = 0;
    for (int i = 0; i < node_count(); ++i) {
      const auto& nc = sys_.nodes[i];
      const int o = sys_.node_offset(i) + 3;
      double n2 = 0;
      for (int k = 0; k < 3; ++k)
        if (!nc.prescribed[3 + k]) n2 += ws.dx_[o + k] * ws.dx_[o + k];
      dc = std::max(dc, std::sqrt(n2));
    }
    // An increment too large to measure (squares overflowing) is a failure, not a zero step.
    if (!std::isfinite(dc)) return false;
    if (dc > st.max_rotation_step) ws.dx_ *= st.max_rotation_step / dc;
    last_reused = have_lu;
    if (last_reused) ws.xdsave_ = x;
    x += ws.dx_;
    stp = (ws.dx_.array() / cr.array()).abs().maxCoeff();
    if (!x.allFinite()) return false;
    if (rescale_nodes) rescale(x, nullptr);
    step_small = stp < st.tolerance;
    // A chord iteration that contracts slowly gets a fresh Jacobian at the next iterate.
    if (may_reuse && !step_small && stp > reuse->reuse_contraction * prev_stp)
      ws.lu_reusable_ = false;
    prev_res = res;
    prev_stp = stp;
  }
  if (step_small) {  // the last iterate's increment was small: do the equations hold there?
    eval(x, ws.r_, nullptr);
    res = scaled_residual();
    return res <= residual_tol;
  }
  return false;
}

AZIMUTH_BEAM_DECL void hodges_beam::solve_static_impl(state& s, workspace& ws, double target,
                                                      const newton_settings& st,
                                                      loads_ref loads) const {
  require_finite(target, "load_factor");
  if (s.x.size() != sys_.size()) throw parameter_error("state", "does not belong to this beam");
  if (p_.omega.norm() == 0) require_constrained();
  const azimuth::detail::beam::jacobian_coefficients cf;  // a_x = 1, a_v = 0
  ws.xd1_.setZero();
  auto solve_to = [&](auto&& self, double b, int depth) -> void {
    const double a = s.load_factor;
    auto in = input(drive(b));
    in.extra = ws.stations_.empty() ? nullptr : &ws.extra_;
    auto eval = [&](const vecx& x, vecx& r, double* values) {
      evaluate_loads(in, s.time, x, ws, loads, b);
      assemble(in, x, ws.xd1_, r, values, cf, ws);
    };
    ws.xsave_ = s.x;
    double res = 0, stp = 0;
    if (newton(s.x, ws, eval, st, true, res, stp)) {
      s.load_factor = b;
      return;
    }
    s.x = ws.xsave_;
    if (depth >= st.max_bisections)
      throw divergence_error(
          "hodges_beam static solve: Newton did not converge at load factor " +
          azimuth::detail::fmt(b) + " (increment from " + azimuth::detail::fmt(a) + " after " +
          std::to_string(depth) + " halvings, " + std::to_string(st.max_iterations) +
          " iterations): scaled residual " + azimuth::detail::fmt(res) +
          ", last scaled increment " + azimuth::detail::fmt(stp) +
          ". Try smaller load increments ([static] load_factors), more elements or more "
          "iterations; a limit point (buckling) cannot be passed by load stepping");
    const double mid = 0.5 * (a + b);
    self(self, mid, depth + 1);
    self(self, b, depth + 1);
  };
  solve_to(solve_to, target, 0);
  s.x_dot.setZero();
}

AZIMUTH_BEAM_DECL void hodges_beam::compute_station_poses(
    const azimuth::detail::beam::eval_input& in, const vecx& x, workspace& ws) const {
  using namespace azimuth::detail;
  beam::node_values a, b;
  vec3 d1, d2;
  for (std::size_t j = 0; j < ws.stations_.size(); ++j) {
    const double sj = ws.stations_[j].s;
    const auto [e, xi] = sys_.line.locate(sj);
    sys_.node_state(in, e, x, x, a, d1, d2);
    sys_.node_state(in, e + 1, x, x, b, d1, d2);
    const vec3 c2 = wm::match(b.c, a.c).c;
    const auto [x0, axes0] = sys_.line.at(sj);
    auto& ps = ws.poses_[j];
    ps.s = sj;
    ps.position = x0 + (1 - xi) * a.u + xi * b.u;
    ps.axes = wm::rotation((1 - xi) * a.c + xi * c2) * axes0;
    ps.velocity = (1 - xi) * a.v + xi * b.v;
    ps.angular_velocity = (1 - xi) * a.w + xi * b.w;
  }
}

AZIMUTH_BEAM_DECL void hodges_beam::evaluate_loads(const azimuth::detail::beam::eval_input& in,
                                                   double t, const vecx& x, workspace& ws,
                                                   loads_ref loads, double factor) const {
  if (ws.stations_.empty()) return;
  compute_station_poses(in, x, ws);
  for (auto& l : ws.loads_) l = station_load{};
  loads(t, std::span<const station_pose>(ws.poses_), std::span<station_load>(ws.loads_));
  for (std::size_t j = 0; j < ws.loads_.size(); ++j)
    if (!ws.loads_[j].force.allFinite() || !ws.loads_[j].moment.allFinite())
      throw divergence_error("hodges_beam: the external load at station " + std::to_string(j) +
                             " (s = " + azimuth::detail::fmt(ws.stations_[j].s) +
                             ", t = " + azimuth::detail::fmt(t) + ") is not finite");
  transfer_station_loads(ws, factor);
}

AZIMUTH_BEAM_DECL void hodges_beam::start_transient_impl(state& s, workspace& ws, drive_ref drive,
                                                         loads_ref loads) const {
  using namespace azimuth::detail;
  if (s.x.size() != sys_.size()) throw parameter_error("state", "does not belong to this beam");
  const beam_drive d0 = drive(s.time);
  auto in = input(d0);
  vecx& xd = ws.xd1_;
  xd.setZero();
  beam::node_values nv;
  vec3 d1, d2;
  for (int i = 0; i < node_count(); ++i) {
    const auto& nc = sys_.nodes[i];
    const int o = sys_.node_offset(i);
    sys_.node_state(in, i, s.x, xd, nv, d1, d2);
    const vec3 ud = nv.v - in.omega.cross(sys_.line.node_position[i] + nv.u);
    const vec3 cd = wm::rate_map(nv.c) * (nv.w - in.omega);
    const auto* rate = sys_.rates(in, i);
    for (int k = 0; k < 6; ++k) {
      const double v = k < 3 ? nc.taxes.col(k).dot(ud) : nc.raxes.col(k - 3).dot(cd);
      if (!nc.prescribed[k]) {
        xd[o + k] = v;
      } else if (std::abs(v - (*rate)[k]) >
                 1e-8 * (k < 3 ? sys_.velocity_ref : sys_.velocity_ref / sys_.length_ref)) {
        throw parameter_error("initial state", "the velocities at node " + std::to_string(i) +
                                                   " do not satisfy its prescribed motion");
      }
    }
  }
  evaluate_loads(in, s.time, s.x, ws, loads);
  in.extra = ws.stations_.empty() ? nullptr : &ws.extra_;
  beam::jacobian_coefficients cf;
  cf.c[beam::col_slot] = {0.0, 0.0};
  cf.c[beam::col_velocity] = {0.0, 1.0};
  cf.c[beam::col_algebraic] = {1.0, 0.0};
  assemble(in, s.x, xd, ws.r_, ws.jac_.valuePtr(), cf, ws, true);
  if (!factorize(ws))
    throw divergence_error("hodges_beam: the consistent initial rates cannot be found (" +
                           ws.lu_->lastErrorMessage() + "): is the beam massless?");
  ws.dx_ = -(ws.r_.array() / sys_.row_ref.array()).matrix();
  lu_solve(ws, ws.dx_);
  ws.dx_.array() *= sys_.col_ref.array();
  if (!ws.dx_.allFinite())
    throw divergence_error(
        "hodges_beam: the consistent initial rates are not finite (a node "
        "without mass or a singular mass matrix?)");
  for (int j = 0; j < sys_.size(); ++j) {
    if (sys_.cclass[j] == beam::col_velocity) xd[j] = ws.dx_[j];
    if (sys_.cclass[j] == beam::col_algebraic) s.x[j] += ws.dx_[j];
  }
  s.x_dot = xd;
}

AZIMUTH_BEAM_DECL void hodges_beam::validate_time_step(double dt, double t) const {
  using azimuth::detail::fmt;
  require_positive(dt, "dt");
  const double ts = time_scale();
  if (!(dt <= max_step_in_time_scales * ts))
    throw parameter_error(
        "dt", "dt = " + fmt(dt) + " s is " + fmt(dt / ts) + " times the beam's time scale " +
                  fmt(ts) +
                  " s (1 / max(sqrt(EI / (m L^4)), |omega|)): over so long a step the inertia "
                  "drops below round-off in the step's equations (their tangent is then the "
                  "static one, singular for a free rigid motion). Take dt below " +
                  fmt(max_step_in_time_scales) +
                  " time scales, or a static analysis for the long-time limit");
  if (!(t + dt > t))
    throw parameter_error("dt", "dt = " + fmt(dt) + " s no longer advances the time t = " + fmt(t) +
                                    " s (below its round-off): take a larger dt");
}

AZIMUTH_BEAM_DECL void hodges_beam::step_impl(state& s, workspace& ws, double dt, drive_ref drive,
                                              loads_ref loads, const transient_settings& st) const {
  using namespace azimuth::detail;
  validate_time_step(dt, s.time);
  if (!(st.rho_inf >= 0 && st.rho_inf <= 1))
    throw parameter_error("rho_inf", "must be in [0, 1], got " + azimuth::detail::fmt(st.rho_inf));
  const double rho = st.rho_inf;
  const double am = (3 - rho) / (2 * (1 + rho)), af = 1 / (1 + rho), ga = 0.5 + am - af;
  const double ta = s.time + af * dt;
  auto in = input(drive(ta));
  in.extra = ws.stations_.empty() ? nullptr : &ws.extra_;
  beam::jacobian_coefficients cf;
  for (auto& c : cf.c) c = {af, am / (ga * dt)};
  const double kx = 1 / (ga * dt), kv = (1 - ga) / ga;
  auto states = [&](const vecx& x1) {
    ws.xd1_ = kx * (x1 - s.x) - kv * s.x_dot;
    ws.xa_ = s.x + af * (x1 - s.x);
    ws.xda_ = s.x_dot + am * (ws.xd1_ - s.x_dot);
  };
  auto eval = [&](const vecx& x1, vecx& r, double* values) {
    states(x1);
    evaluate_loads(in, ta, ws.xa_, ws, loads);
    assemble(in, ws.xa_, ws.xda_, r, values, cf, ws);
  };
  // Predictor: constant rates for the differential unknowns, constant values for the algebraic
  // ones (internal forces, reactions: their scheme rates carry no information).
  ws.x1_ = s.x + dt * s.x_dot;
  for (int j = 0; j < sys_.size(); ++j)
    if (sys_.cclass[j] == beam::col_algebraic) ws.x1_[j] = s.x[j];
  double res = 0, stp = 0;
  if (!newton(ws.x1_, ws, eval, st.newton, false, res, stp, &st, af, am / (ga * dt)))
    throw divergence_error(
        "hodges_beam transient: Newton did not converge in the step from t = " +
        azimuth::detail::fmt(s.time) + " to " + azimuth::detail::fmt(s.time + dt) + " after " +
        std::to_string(ws.iterations_) + " iterations: scaled residual " +
        azimuth::detail::fmt(res) + ", last scaled increment " + azimuth::detail::fmt(stp) +
        ". Try a smaller dt, numerical damping (rho_inf < 1) or more elements");
  states(ws.x1_);
  evaluate_loads(in, ta, ws.xa_, ws, loads);
  s.work += dt * external_power(in, ws.xa_, ws);
  s.x = ws.x1_;
  s.x_dot = ws.xd1_;
  s.time += dt;
  rescale(s.x, &s.x_dot);
}

AZIMUTH_BEAM_DECL void hodges_beam::transfer_station_loads(workspace& ws, double factor) const {
  for (auto& e : ws.extra_) e = azimuth::detail::beam::element_loads{};
  for (std::size_t j = 0; j < ws.stations_.size(); ++j) {
    const station_load ld{factor * ws.loads_[j].force, factor * ws.loads_[j].moment};
    for (const auto& t : ws.transfer_[j]) {
      auto& el = ws.extra_[t.element];
      el.f1 += t.w1 * ld.force;
      el.f2 += t.w2 * ld.force;
      el.m1 += t.w1 * ld.moment;
      el.m2 += t.w2 * ld.moment;
    }
  }
}

}  // namespace azimuth::blade

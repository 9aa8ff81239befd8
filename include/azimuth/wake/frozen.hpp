// wake::frozen<Law>: prescribed inflow (Glauert momentum + a linear law), relaxed toward the
// thrust.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <limits>
#include <span>
#include <string>
#include <utility>

#include "azimuth/core/error.hpp"
#include "azimuth/core/stage_types.hpp"
#include "azimuth/core/types.hpp"
#include "azimuth/wake/concepts.hpp"
#include "azimuth/wake/inflow_laws.hpp"
#include "azimuth/wake/momentum.hpp"

namespace azimuth::wake {

/// Rotor operating point in tip-speed units, derived from a rotor_snapshot.
struct operating_point {
  double ct = 0;         ///< thrust coefficient T / (rho pi R^2 (Omega R)^2) [-] (0 when rho = 0)
  double mu = 0;         ///< in-plane advance ratio |V_inplane| / (Omega R) [-]
  double lambda_fs = 0;  ///< freestream inflow ratio -(V . z_H) / (Omega R), positive down [-]
  double psi_wind =
      0;  ///< azimuth of the in-plane air velocity (downstream) in H [rad]; 0 if mu = 0

  /// Reads a snapshot (hub frame H). Throws parameter_error naming the snapshot member if
  /// omega <= 0 or radius <= 0 (the inflow ratio is scaled by Omega R), density < 0, or a value
  /// is not finite.
  static operating_point from(const rotor_snapshot& s) {
    if (!(std::isfinite(s.omega) && s.omega > 0))
      throw parameter_error("rotor_snapshot.omega",
                            "wake::frozen needs a spinning rotor (inflow is scaled by Omega R): "
                            "omega must be > 0, got " +
                                azimuth::detail::fmt(s.omega));
    if (!(std::isfinite(s.radius) && s.radius > 0))
      throw parameter_error(
          "rotor_snapshot.radius",
          "wake::frozen needs the rotor radius R > 0, got " + azimuth::detail::fmt(s.radius));
    require_non_negative(s.density, "rotor_snapshot.density");
    require_finite(s.thrust, "rotor_snapshot.thrust");
    require(s.freestream.allFinite(), "rotor_snapshot.freestream", "must be finite");
    const double vtip = s.omega * s.radius;
    operating_point op;
    op.ct = s.density > 0 ? s.thrust / (s.density * pi * sq(s.radius) * sq(vtip)) : 0.0;
    op.mu = std::hypot(s.freestream.x(), s.freestream.y()) / vtip;
    op.lambda_fs = -s.freestream.z() / vtip;
    op.psi_wind = op.mu > 0 ? std::atan2(s.freestream.y(), s.freestream.x()) : 0.0;
    return op;
  }
};

namespace detail {

/// Safeguarded secant on the start-up balance f(lambda_0) = momentum(CT(lambda_0)) - lambda_0 = 0:
/// one sample (x, f(x)) in, the next lambda_0 out. A fixed-point step x + f until the root is
/// bracketed, or a secant step when the last two samples give a decreasing f (more inflow, less
/// thrust); once bracketed, the secant of the last two samples when it falls strictly inside the
/// bracket, else the fixed-point step if it does, else the bisection, so the bracket shrinks and
/// the iterates converge even where the plain fixed point x <- x + f oscillates and grows (|d
/// momentum / d lambda_0| > 1: high solidity, low thrust, tip loss).
class start_search {
 public:
  /// Next estimate after the sample f(x) = f [-].
  double next(double x, double f) {
    // converged to round-off (or nothing to learn from)
    if (!std::isfinite(f) ||
        std::abs(f) <= 4 * std::numeric_limits<double>::epsilon() * std::abs(x))
      return x;
    if (f > 0) {
      lo_ = x;  // root above x (f decreasing)
      has_lo_ = true;
    } else {
      hi_ = x;
      has_hi_ = true;
    }
    double xn = x + f;  // the plain fixed-point step, kept inside the bracket if there is one
    const bool secant = samples_ > 0 && x != x_prev_ && f != f_prev_;
    const double xs = secant ? x - f * (x - x_prev_) / (f - f_prev_) : xn;
    if (has_lo_ && has_hi_) {
      const double a = std::min(lo_, hi_), b = std::max(lo_, hi_);
      if (secant && xs > a && xs < b)
        xn = xs;
      else if (!(xn > a && xn < b))
        xn = 0.5 * (a + b);
    } else if (secant && (f - f_prev_) / (x - x_prev_) < 0) {
      // extrapolate, at most 4 fixed-point steps far (the slope may be poorly known)
      xn = x + std::clamp(xs - x, -4 * std::abs(f), 4 * std::abs(f));
    }
    x_prev_ = x;
    f_prev_ = f;
    ++samples_;
    return xn;
  }
  /// Samples taken since the last restart.
  int samples() const noexcept { return samples_; }

 private:
  double lo_ = 0, hi_ = 0, x_prev_ = 0, f_prev_ = 0;
  bool has_lo_ = false, has_hi_ = false;
  int samples_ = 0;
};

}  // namespace detail

/// Parameters of wake::frozen (data members with the defaults of the validated cases).
struct frozen_params {
  /// true: lambda_0 follows Glauert momentum for the snapshot's thrust; false: lambda_0 is held at
  /// fixed_lambda_i.
  bool thrust_coupled = true;
  /// Mean induced inflow ratio [-] used when not thrust-coupled, and the initial value when
  /// thrust-coupled with initial_from_thrust = false. Positive down.
  double fixed_lambda_i = 0;
  /// Thrust-coupled only: true starts lambda_0 at the momentum balance of the rotor's thrust at
  /// the start (solved by `initialize`, at most start_passes evaluations of the rotor's loads);
  /// false starts it at fixed_lambda_i and lets the lag bring it to momentum.
  bool initial_from_thrust = true;
  /// Most evaluations of the rotor's loads in the start-up search of `initialize` (fewer when the
  /// thrust of two evaluations agrees to 1e-10); 0: lambda_0 from the start snapshot's thrust.
  int start_passes = 8;
  /// First-order lag time constant of lambda_0 toward its momentum value, in rotor revolutions
  /// (tau = relaxation_revs 2 pi / Omega). 0: lambda_0 follows the thrust instantly.
  double relaxation_revs = 0.5;
  bool tip_loss = false;   ///< divide lambda_i by Prandtl's tip-loss factor
  bool root_loss = false;  ///< divide lambda_i by Prandtl's root-loss factor
  double root_cutout = 0;  ///< root cut-out x_root = r_root / R for the root loss [-], in [0, 1)
  /// Floor of the loss factor F, in (0, 1]: F -> 0 at the tip would make lambda_i / F infinite.
  double loss_floor = 0.1;

  /// Throws parameter_error naming the member ("frozen_params.<member>") when invalid.
  void validate() const {
    require_finite(fixed_lambda_i, "frozen_params.fixed_lambda_i");
    require(start_passes >= 0 && start_passes <= 1000, "frozen_params.start_passes",
            "must be in [0, 1000], got ", start_passes);
    require_non_negative(relaxation_revs, "frozen_params.relaxation_revs");
    require_finite(root_cutout, "frozen_params.root_cutout");
    require(root_cutout >= 0 && root_cutout < 1, "frozen_params.root_cutout",
            "must be in [0, 1), got ", root_cutout);
    require_finite(loss_floor, "frozen_params.loss_floor");
    require(loss_floor > 0 && loss_floor <= 1, "frozen_params.loss_floor",
            "must be in (0, 1], got ", loss_floor);
  }
};

/// What a frozen inflow carries from step to step (the wake's `state`, a value).
struct frozen_state {
  double lambda_0 = 0;   ///< mean induced inflow ratio [-], positive down
  double target = 0;     ///< momentum value lambda_0 relaxes toward (last thrust read) [-]
  double kx = 0;         ///< longitudinal gradient of the law [-]
  double ky = 0;         ///< lateral gradient of the law [-]
  double ct = 0;         ///< thrust coefficient last read [-]
  double mu = 0;         ///< advance ratio last read [-]
  double lambda_fs = 0;  ///< freestream inflow ratio last read, positive down [-]
  double chi = 0;        ///< wake skew angle [rad]
  double psi_wind = 0;   ///< azimuth of the in-plane wind in H [rad]
  int blades = 0;        ///< N_b last read (Prandtl's losses)

  /// Total inflow ratio lambda_fs + lambda_0 [-].
  double lambda() const noexcept { return lambda_fs + lambda_0; }
  bool operator==(const frozen_state&) const = default;
};

/// Saves or restores a frozen_state (core/archive.hpp).
template <class Ar>
void serialize(Ar& ar, frozen_state& s) {
  ar("lambda_0", s.lambda_0);
  ar("target", s.target);
  ar("kx", s.kx);
  ar("ky", s.ky);
  ar("ct", s.ct);
  ar("mu", s.mu);
  ar("lambda_fs", s.lambda_fs);
  ar("chi", s.chi);
  ar("psi_wind", s.psi_wind);
  ar("blades", s.blades);
}

/// Prescribed (frozen) inflow: lambda_i(x, psi) = lambda_0 (1 + kx x cos psi' + ky x sin psi') / F.
///
///  - lambda_0: Glauert momentum mean inflow for the thrust in the snapshot (momentum_inflow),
///    reached through a first-order lag of time constant relaxation_revs revolutions; or fixed.
///  - kx, ky: from the law for the current mu, total lambda = lambda_fs + lambda_0 and skew chi.
///  - psi' = psi - psi_wind, with psi_wind the azimuth of the in-plane freestream (0 for the
///    usual flight with the air moving aft, +x_H), so the law's axes follow sideslip.
///  - x = r / R is clamped to [0, 1]: points outside the disc see the tip value, the inflow is
///    extended as a cylinder along z_H (independent of the point's height).
///  - F: optional Prandtl tip and root loss factors (product), floored at loss_floor.
///
/// The induced velocity is -lambda_i Omega R z_H (downward for positive thrust), in H [m/s].
/// The policy holds the parameters and the law (immutable); `frozen_state` what changes.
/// Satisfies wake_model with circulation_coupled = false. Law: any inflow_law; the default,
/// any_inflow_law, chooses among the built-in laws at run time (one type for all of them).
template <inflow_law Law = any_inflow_law>
class frozen {
 public:
  using law_type = Law;
  using state = frozen_state;
  /// A frozen inflow needs no scratch.
  struct workspace {};
  static constexpr bool circulation_coupled = false;

  /// Default parameters and law.
  frozen() requires std::default_initializable<Law>
  = default;
  /// Validated parameters; throws parameter_error naming the bad member.
  explicit frozen(const frozen_params& params, const Law& law = Law{})
      : params_(params), law_(law) {
    params_.validate();
  }

  workspace make_workspace() const { return {}; }

  /// The state at the start of a run for the snapshot (poses, no loads): the operating point and
  /// lambda_0 = fixed_lambda_i, or (thrust-coupled with initial_from_thrust) the momentum balance
  /// lambda_0 = momentum(CT(lambda_0)) solved with `evaluate(state)` (the rotor's loads in that
  /// inflow) by a safeguarded secant (detail::start_search): the plain substitution
  /// lambda_0 <- momentum(CT) oscillates with growing amplitude where |d momentum / d lambda_0|
  /// > 1 (high solidity, low thrust, tip loss). Stops after start_passes evaluations or when the
  /// thrust of two evaluations agrees to 1e-10. A rotor at rest (omega = 0, the first instant of
  /// a spin-up) starts without inflow.
  template <class Evaluate>
  void initialize(state& st, workspace&, const rotor_snapshot& s, Evaluate&& evaluate) const {
    params_.validate();
    st = state{};
    if (at_rest(s)) {  // the first instant of a spin-up: no inflow yet
      st.lambda_0 = params_.thrust_coupled ? 0.0 : params_.fixed_lambda_i;
      st.target = st.lambda_0;
      return;
    }
    const bool searching = params_.thrust_coupled && params_.initial_from_thrust;
    read(st, s);
    st.lambda_0 = searching ? st.target : params_.fixed_lambda_i;
    update_law(st);
    if (!searching) return;
    detail::start_search search;
    double previous = std::numeric_limits<double>::quiet_NaN();
    for (int pass = 0; pass < params_.start_passes; ++pass) {
      const rotor_snapshot& e = evaluate(std::as_const(st));
      if (std::abs(e.thrust - previous) <= 1e-10 * std::abs(e.thrust)) return;
      previous = e.thrust;
      read(st, e);
      st.lambda_0 = search.next(st.lambda_0, st.target - st.lambda_0);
      update_law(st);
    }
  }

  /// The state at the start without the rotor's loads: lambda_0 from the snapshot's thrust
  /// (momentum) or fixed_lambda_i (a wake used on its own, outside a rotor_solver).
  void initialize(state& st, workspace& ws, const rotor_snapshot& s) const {
    initialize(st, ws, s, [&s](const state&) -> const rotor_snapshot& { return s; });
  }

  /// Induced velocity [m/s] in H at points [m] in H: out[i] = -lambda_i(x, psi) Omega R z_H.
  /// Uses the snapshot only for Omega R (and its checks). Throws parameter_error when the spans
  /// differ in size or the snapshot has omega < 0 or radius <= 0. A rotor at rest (omega == 0,
  /// the first instant of a spin-up) has no inflow.
  void induced_velocity(const state& st, workspace&, const rotor_snapshot& s,
                        std::span<const vec3> points, std::span<vec3> out) const {
    if (points.size() != out.size())
      throw parameter_error("frozen.induced_velocity.out",
                            "needs one velocity per point: " + std::to_string(points.size()) +
                                " points, " + std::to_string(out.size()) + " outputs");
    if (at_rest(s)) {
      for (auto& v : out) v = vec3::Zero();
      return;
    }
    (void)operating_point::from(s);
    const double vtip = s.omega * s.radius;
    const double cw = std::cos(st.psi_wind), sw = std::sin(st.psi_wind);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const vec3& p = points[i];
      const double r = std::hypot(p.x(), p.y());
      const double x = std::min(r / s.radius, 1.0);
      // x cos(psi - psi_wind) and x sin(psi - psi_wind) without trig: (p_xy rotated) * x / r.
      double xc = 0, xs = 0;
      if (r > 0) {
        const double k = x / r;
        xc = k * (p.x() * cw + p.y() * sw);
        xs = k * (p.y() * cw - p.x() * sw);
      }
      double li = st.lambda_0 * (1.0 + st.kx * xc + st.ky * xs);
      if (params_.tip_loss || params_.root_loss) li /= loss_factor(st, x);
      out[i] = vec3(0, 0, -li * vtip);
    }
  }

  /// Advances by dt [s] (>= 0) with the thrust of the step's start `s`: updates CT, mu,
  /// lambda_fs, relaxes lambda_0 toward the momentum value with the exact first-order lag
  /// lambda_0 <- target + (lambda_0 - target) exp(-dt / tau), tau = relaxation_revs 2 pi / Omega,
  /// then recomputes kx, ky. The poses at the step's end (`end`) are not needed.
  void advance(state& st, workspace&, double dt, const rotor_snapshot& s,
               const rotor_snapshot& /*end*/) const {
    require_non_negative(dt, "frozen.advance.dt");
    if (at_rest(s)) return;  // nothing to relax toward while the rotor is at rest
    read(st, s);
    if (!params_.thrust_coupled) {
      st.lambda_0 = params_.fixed_lambda_i;
    } else if (params_.relaxation_revs == 0) {
      st.lambda_0 = st.target;
    } else {
      const double tau = params_.relaxation_revs * 2.0 * pi / s.omega;
      st.lambda_0 = st.target + (st.lambda_0 - st.target) * std::exp(-dt / tau);
    }
    update_law(st);
  }

  /// Inflow ratio lambda_i(x, psi) [-] of a state, positive down, psi [rad] in H (0 aft),
  /// x = r/R clamped to [0, 1], loss factors included.
  double inflow_ratio(const state& st, double x, double psi) const {
    const double xc = std::clamp(x, 0.0, 1.0);
    double li = st.lambda_0 * (1.0 + st.kx * xc * std::cos(psi - st.psi_wind) +
                               st.ky * xc * std::sin(psi - st.psi_wind));
    if (params_.tip_loss || params_.root_loss) li /= loss_factor(st, xc);
    return li;
  }

  /// Combined loss factor F(x) [-] of the enabled losses (1 when none), floored at loss_floor,
  /// with the state's total inflow ratio and blade count.
  double loss_factor(const state& st, double x) const {
    double f = 1.0;
    if (params_.tip_loss) f *= prandtl_tip_factor(st.blades, x, st.lambda(), params_.loss_floor);
    if (params_.root_loss)
      f *= prandtl_root_factor(st.blades, x, params_.root_cutout, st.lambda(), params_.loss_floor);
    return std::max(f, params_.loss_floor);
  }

  const frozen_params& params() const noexcept { return params_; }  ///< parameters
  const Law& law() const noexcept { return law_; }                  ///< the inflow law

 private:
  // Omega == 0 exactly: a rotor at rest (start of a spin-up ramp). Negative Omega is an error.
  static bool at_rest(const rotor_snapshot& s) noexcept { return s.omega == 0.0; }

  void read(state& st, const rotor_snapshot& s) const {
    const operating_point op = operating_point::from(s);
    if (params_.tip_loss || params_.root_loss)
      require(s.number_of_blades >= 1, "rotor_snapshot.number_of_blades",
              "the tip/root loss needs >= 1 blade, got ", s.number_of_blades);
    st.ct = op.ct;
    st.mu = op.mu;
    st.lambda_fs = op.lambda_fs;
    st.psi_wind = op.psi_wind;
    st.blades = s.number_of_blades;
    st.target = params_.thrust_coupled ? momentum_inflow(st.ct, st.mu, st.lambda_fs)
                                       : params_.fixed_lambda_i;
  }

  void update_law(state& st) const {
    const skew_state sk = skew_state::from(st.mu, st.lambda());
    st.chi = sk.chi;
    const linear_inflow k = law_.coefficients(sk);
    st.kx = k.kx;
    st.ky = k.ky;
  }

  frozen_params params_{};
  Law law_{};
};

static_assert(wake_model<frozen<uniform>> && wake_model<frozen<drees>> &&
              wake_model<frozen<any_inflow_law>>);

}  // namespace azimuth::wake

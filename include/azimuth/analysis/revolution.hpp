// Per-revolution analysis: harmonics of the blade observables, CT, CQ, CP, FM, hub loads.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "azimuth/core/error.hpp"
#include "azimuth/core/stage_types.hpp"
#include "azimuth/geometry/planform.hpp"

namespace azimuth::analysis {

/// Mean and first harmonics of a periodic quantity x(psi) over a revolution, in its own units:
/// x(psi) = mean + cos cos(psi) + sin sin(psi) + higher harmonics (psi the blade's azimuth).
struct harmonics {
  double mean = 0;  ///< x0
  double cos = 0;   ///< x1c, the coefficient of cos(psi)
  double sin = 0;   ///< x1s, the coefficient of sin(psi)
};

/// Harris's (Gessow-Myers) view of a flap angle's harmonics [rad]:
/// beta(psi) = beta0 - a1 cos(psi) - b1 sin(psi), so a1 = -beta1c, b1 = -beta1s (the modern
/// coefficients of the harmonics, docs/conventions.md).
struct flapping {
  double beta0 = 0;  ///< coning [rad]
  double a1 = 0;     ///< longitudinal flapping [rad], positive tilting the disc aft
  double b1 = 0;     ///< lateral flapping [rad], positive tilting the disc toward psi = 90 deg
  double beta1c() const noexcept { return -a1; }  ///< modern cosine coefficient [rad]
  double beta1s() const noexcept { return -b1; }  ///< modern sine coefficient [rad]
  /// The view of a flap angle's harmonics.
  static flapping of(const harmonics& h) noexcept { return {h.mean, -h.cos, -h.sin}; }
};

/// Harmonics of one observable of the blade model over a revolution (all blades).
struct observable_summary {
  std::string name;                               ///< observable_info::name
  bool angle = true;                              ///< an angle [rad] (else a fraction of R)
  observable_role role = observable_role::other;  ///< observable_info::role
  harmonics h;     ///< mean and first harmonics against each blade's azimuth
  double min = 0;  ///< extreme of blade 1 over the revolution
  double max = 0;  ///< extreme of blade 1 over the revolution
};

/// What one revolution gives (averages over the revolution and over the blades).
struct revolution_summary {
  int revolution = 0;  ///< 1-based count of analysed revolutions
  double time = 0;     ///< time at the end of the revolution [s]
  /// Every observable the blade model reports (Blade::observables), in its order.
  std::vector<observable_summary> observables;
  double thrust = 0;               ///< mean rotor thrust along +z_H [N]
  double torque = 0;               ///< mean aerodynamic torque [N m]
  vec3 hub_force = vec3::Zero();   ///< mean aerodynamic force on the hub, frame H [N]
  vec3 hub_moment = vec3::Zero();  ///< mean aerodynamic moment about the hub centre, H [N m]
  double ct = 0;                   ///< CT = T / (rho pi R^2 (Omega R)^2)
  double cq = 0;                   ///< CQ = Q / (rho pi R^3 (Omega R)^2)
  double cp = 0;                   ///< CP = P / (rho pi R^2 (Omega R)^3) = CQ
  double ct_over_sigma = 0;        ///< CT / sigma
  /// Figure of merit CT^1.5 / (sqrt 2 CP) (meaningful in hover; 0 when CP <= 0 or CT <= 0).
  double figure_of_merit = 0;
  double collective =
      0;  ///< collective flown over the revolution [rad] (at the controls' reference)

  /// The observable of that name, or nullptr.
  const observable_summary* find(std::string_view name) const {
    for (const auto& o : observables)
      if (o.name == name) return &o;
    return nullptr;
  }
  /// The first observable of that role, or nullptr.
  const observable_summary* find(observable_role role) const {
    for (const auto& o : observables)
      if (o.role == role) return &o;
    return nullptr;
  }
  /// Harris's view of the flap angle (the observable of role `flapping`) [rad]; zero when the
  /// blade model reports none.
  analysis::flapping flap() const {
    const auto* o = find(observable_role::flapping);
    return o ? flapping::of(o->h) : analysis::flapping{};
  }
  /// Harris's view of the lead-lag angle (role `lead_lag`) [rad]; zero when there is none.
  analysis::flapping lag() const {
    const auto* o = find(observable_role::lead_lag);
    return o ? flapping::of(o->h) : analysis::flapping{};
  }
};

/// Saves or restores harmonics (core/archive.hpp).
template <class Ar>
void serialize(Ar& ar, harmonics& h) {
  ar("mean", h.mean);
  ar("cos", h.cos);
  ar("sin", h.sin);
}
/// Saves or restores an observable's summary (core/archive.hpp).
template <class Ar>
void serialize(Ar& ar, observable_summary& o) {
  ar("name", o.name);
  ar("angle", o.angle);
  ar("role", o.role);
  ar("h", o.h);
  ar("min", o.min);
  ar("max", o.max);
}
/// Saves or restores a revolution summary (core/archive.hpp).
template <class Ar>
void serialize(Ar& ar, revolution_summary& r) {
  ar("revolution", r.revolution);
  ar("time", r.time);
  ar("observables", r.observables);
  ar("thrust", r.thrust);
  ar("torque", r.torque);
  ar("hub_force", r.hub_force);
  ar("hub_moment", r.hub_moment);
  ar("ct", r.ct);
  ar("cq", r.cq);
  ar("cp", r.cp);
  ar("ct_over_sigma", r.ct_over_sigma);
  ar("figure_of_merit", r.figure_of_merit);
  ar("collective", r.collective);
}

/// Thrust coefficient CT = T / (rho pi R^2 (Omega R)^2) for thrust T [N], density rho [kg/m^3],
/// rotor speed omega [rad/s] and radius R [m] (rotorcraft convention).
inline double thrust_coefficient(double thrust, double rho, double omega, double radius) {
  return thrust / (rho * pi * sq(radius) * sq(omega * radius));
}
/// Torque coefficient CQ = Q / (rho pi R^3 (Omega R)^2) for torque Q [N m].
inline double torque_coefficient(double torque, double rho, double omega, double radius) {
  return thrust_coefficient(torque, rho, omega, radius) / radius;
}

/// Accumulates one revolution of uniformly spaced samples and returns its summary.
/// Fourier integration with the periodic trapezoid rule, exact for harmonics below N/2.
class revolution_accumulator {
 public:
  /// steps_per_revolution samples make a revolution; nb blades; the blade model's observables.
  revolution_accumulator(int steps_per_revolution, int number_of_blades,
                         std::span<const observable_info> observables)
      : n_(steps_per_revolution),
        nb_(number_of_blades),
        info_(observables.begin(), observables.end()) {
    require(n_ >= 4, "revolution_accumulator.steps_per_revolution",
            "needs at least 4 samples per revolution, got ", n_);
    require(nb_ >= 1, "revolution_accumulator.number_of_blades", "needs at least one blade, got ",
            nb_);
    clear();
  }

  /// Adds the sample of blade k at azimuth psi [rad] with the blade's observable values (one per
  /// observable, in order). Call for every blade, then `end_sample` once per time step.
  void add_blade(int k, double psi, std::span<const double> values) {
    require(values.size() == info_.size(), "revolution_accumulator.add_blade.values",
            "needs one value per observable (", info_.size(), "), got ", values.size());
    const double c = std::cos(psi), s = std::sin(psi);
    for (std::size_t i = 0; i < values.size(); ++i) {
      const double v = values[i];
      sum_[i][0] += v;
      sum_[i][1] += v * c;
      sum_[i][2] += v * s;
      if (k == 0) {
        min_[i] = std::min(min_[i], v);
        max_[i] = std::max(max_[i], v);
      }
    }
  }
  /// Closes a time step with the rotor thrust [N], torque [N m], and the total force [N] and
  /// moment about the hub [N m] in H; true when the revolution is complete.
  bool end_sample(double thrust, double torque, const vec3& force = vec3::Zero(),
                  const vec3& moment = vec3::Zero()) {
    thrust_ += thrust;
    torque_ += torque;
    force_ += force;
    moment_ += moment;
    return ++count_ == n_;
  }
  /// Summary of the completed revolution for density rho, speed omega, planform p; resets.
  revolution_summary finish(double rho, double omega, const geometry::planform& p,
                            double collective, double time) {
    require(count_ > 0, "revolution_accumulator.finish", "needs at least one sample");
    const double m = static_cast<double>(count_) * nb_;
    revolution_summary r;
    for (std::size_t i = 0; i < info_.size(); ++i) {
      observable_summary o;
      o.name = info_[i].name;
      o.angle = info_[i].angle;
      o.role = info_[i].role;
      o.h = {sum_[i][0] / m, 2 * sum_[i][1] / m, 2 * sum_[i][2] / m};
      o.min = min_[i];
      o.max = max_[i];
      r.observables.push_back(o);
    }
    r.thrust = thrust_ / count_;
    r.torque = torque_ / count_;
    r.hub_force = force_ / count_;
    r.hub_moment = moment_ / count_;
    r.ct = thrust_coefficient(r.thrust, rho, omega, p.radius);
    r.cq = torque_coefficient(r.torque, rho, omega, p.radius);
    r.cp = r.cq;
    r.ct_over_sigma = r.ct / geometry::solidity(p, nb_);
    r.figure_of_merit = (r.ct > 0 && r.cp > 0) ? std::pow(r.ct, 1.5) / (std::sqrt(2.0) * r.cp) : 0;
    r.collective = collective;
    r.time = time;
    r.revolution = ++revs_;
    clear();
    return r;
  }
  int samples() const noexcept { return count_; }

 private:
  void clear() {
    count_ = 0;
    sum_.assign(info_.size(), {0, 0, 0});
    min_.assign(info_.size(), 1e300);
    max_.assign(info_.size(), -1e300);
    thrust_ = torque_ = 0;
    force_ = moment_ = vec3::Zero();
  }
  int n_, nb_;
  std::vector<observable_info> info_;
  int revs_ = 0;
  int count_ = 0;
  std::vector<std::array<double, 3>> sum_;
  std::vector<double> min_, max_;
  double thrust_ = 0, torque_ = 0;
  vec3 force_ = vec3::Zero(), moment_ = vec3::Zero();
};

/// Largest change of the mean and first harmonics between two revolutions (their units).
inline double harmonic_change(const harmonics& a, const harmonics& b) {
  return std::max({std::abs(a.mean - b.mean), std::abs(a.cos - b.cos), std::abs(a.sin - b.sin)});
}

/// Largest change of any observable's harmonics between two revolutions of the same blade model
/// [rad, or fraction of R].
inline double observable_change(const revolution_summary& a, const revolution_summary& b) {
  double c = 0;
  const std::size_t n = std::min(a.observables.size(), b.observables.size());
  for (std::size_t i = 0; i < n; ++i)
    c = std::max(c, harmonic_change(a.observables[i].h, b.observables[i].h));
  return c;
}

/// Mean and scatter of a run of revolutions (a window): what a flow that never repeats exactly
/// (a free wake in hover) is judged and reported by.
struct revolution_statistics {
  /// Means over the window of every field of the summaries (observable harmonics and extremes,
  /// loads, coefficients, collective); the figure of merit from the mean CT and CP; revolution and
  /// time of the window's last revolution.
  revolution_summary mean;
  /// Sample standard deviations (n - 1) over the window, field by field, in the same units; zero
  /// for a window of one revolution. revolution and time: as in `mean`.
  revolution_summary stddev;
  int revolutions = 0;  ///< revolutions in the window
};

namespace detail {
/// Calls f on every numeric field of a summary (R: revolution_summary, const or not), in a fixed
/// order.
template <class R, class F>
void for_each_summary_field(R& r, F&& f) {
  for (auto& o : r.observables) {
    f(o.h.mean);
    f(o.h.cos);
    f(o.h.sin);
    f(o.min);
    f(o.max);
  }
  f(r.thrust), f(r.torque);
  for (int i = 0; i < 3; ++i) f(r.hub_force[i]), f(r.hub_moment[i]);
  f(r.ct), f(r.cq), f(r.cp), f(r.ct_over_sigma), f(r.collective);
}
}  // namespace detail

/// Statistics of consecutive revolutions of one blade model (at least one).
inline revolution_statistics window_statistics(std::span<const revolution_summary> revs) {
  require(!revs.empty(), "window_statistics", "needs at least one revolution");
  const std::size_t no = revs.front().observables.size();
  for (const auto& r : revs)
    require(r.observables.size() == no, "window_statistics",
            "revolutions of different blade models (", r.observables.size(), " and ", no,
            " observables)");
  const double n = static_cast<double>(revs.size());
  revolution_statistics st;
  st.revolutions = static_cast<int>(revs.size());
  auto zeroed = [&] {
    revolution_summary z = revs.back();
    detail::for_each_summary_field(z, [](double& v) { v = 0; });
    return z;
  };
  st.mean = zeroed();
  st.stddev = zeroed();
  std::vector<double*> mean_fields, sd_fields;
  detail::for_each_summary_field(st.mean, [&](double& v) { mean_fields.push_back(&v); });
  detail::for_each_summary_field(st.stddev, [&](double& v) { sd_fields.push_back(&v); });
  for (const auto& r : revs) {
    std::size_t i = 0;
    detail::for_each_summary_field(r, [&](double v) { *mean_fields[i++] += v / n; });
  }
  if (revs.size() > 1)
    for (const auto& r : revs) {
      std::size_t i = 0;
      detail::for_each_summary_field(r, [&](double v) {
        *sd_fields[i] += sq(v - *mean_fields[i]) / (n - 1);
        ++i;
      });
    }
  for (double* v : sd_fields) *v = std::sqrt(*v);
  auto& m = st.mean;
  m.figure_of_merit = (m.ct > 0 && m.cp > 0) ? std::pow(m.ct, 1.5) / (std::sqrt(2.0) * m.cp) : 0;
  return st;
}

/// Whether two windows have the same means within tolerance: for every observable's mean and
/// first harmonics, |difference of the means| <= max(tolerance, z * standard error of the
/// difference), the standard error sqrt((s_a^2 + s_b^2) / n) from the windows' scatter (n: the
/// revolutions per window); and the same for CT and CQ over sigma with load_tolerance. Returns
/// the largest ratio |difference| / bound (<= 1: stationary).
inline double window_change_ratio(const revolution_statistics& a, const revolution_statistics& b,
                                  double tolerance, double load_tolerance, double sigma, double z) {
  const double n = std::min(a.revolutions, b.revolutions);
  double ratio = 0;
  auto check = [&](double ma, double mb, double sa, double sb, double tol) {
    const double bound = std::max(tol, z * std::sqrt((sa * sa + sb * sb) / n));
    ratio = std::max(ratio, std::abs(ma - mb) / bound);
  };
  const std::size_t no = std::min(a.mean.observables.size(), b.mean.observables.size());
  for (std::size_t i = 0; i < no; ++i) {
    const auto &ha = a.mean.observables[i].h, &hb = b.mean.observables[i].h;
    const auto &sa = a.stddev.observables[i].h, &sb = b.stddev.observables[i].h;
    check(ha.mean, hb.mean, sa.mean, sb.mean, tolerance);
    check(ha.cos, hb.cos, sa.cos, sb.cos, tolerance);
    check(ha.sin, hb.sin, sa.sin, sb.sin, tolerance);
  }
  check(a.mean.ct / sigma, b.mean.ct / sigma, a.stddev.ct / sigma, b.stddev.ct / sigma,
        load_tolerance);
  check(a.mean.cq / sigma, b.mean.cq / sigma, a.stddev.cq / sigma, b.stddev.cq / sigma,
        load_tolerance);
  return ratio;
}

/// Tip-path-plane angle [rad]: alpha_tpp = alpha_s + a1 (design §5).
inline double tip_path_plane_angle(double shaft_tilt, const flapping& f) {
  return shaft_tilt + f.a1;
}

}  // namespace azimuth::analysis

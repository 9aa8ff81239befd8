// The Harris (1972) CH-47C model rotor: blade, hub, test conditions, the rotor case of a test
// point, running it, and the comparison with the measurements (shared by examples/harris, the
// tests and bench/).
#pragma once

#include <chrono>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "azimuth/airfoil/radial.hpp"
#include "azimuth/airfoil/table.hpp"
#include "azimuth/blade/elastic_blade.hpp"
#include "azimuth/blade/rigid_hinged.hpp"
#include "azimuth/case/rotor_case.hpp"
#include "azimuth/case/run.hpp"
#include "azimuth/control/controls.hpp"
#include "azimuth/io/csv.hpp"

namespace harris {

using namespace azimuth;

/// Rotor data (data/harris_rotor.csv; thesis Table 4.1 and the SMARTROTOR input files).
inline constexpr double radius = 0.8321;  ///< [m]
inline constexpr double chord = 0.0582;   ///< [m]
inline constexpr int blades = 4;
inline constexpr double root_cutout = 0.16;       ///< [m]
inline constexpr double twist_total_deg = -9.14;  ///< linear, root cut-out to tip
inline constexpr double hinge_offset = 0.0191;    ///< flap and lag (coincident) [m]
inline constexpr double weight_moment = 0.06789;  ///< S_beta about the hinge [kg m] (Harris)
inline constexpr double flap_inertia = 0.03351;   ///< I_beta about the hinge [kg m^2] (Harris)
inline constexpr double mass_per_length = 0.2;    ///< from the root cut-out to the tip [kg/m]
inline constexpr double omega = 164.8;            ///< [rad/s]
inline constexpr double density = 1.255;          ///< [kg/m^3]
inline constexpr double speed_of_sound = 338.6;   ///< [m/s]
inline constexpr double lift_slope = 5.73;        ///< Harris's nominal airfoil slope [1/rad]
inline constexpr double solidity = 0.0892;        ///< the solidity Harris's CT/sigma uses

/// Choices the experiment does not document (docs/validation_harris.md):
/// lag damper as a fraction of critical damping of the lag mode; no hinge springs.
inline constexpr double lag_damping_ratio = 0.25;

/// One test point of data/harris_conditions.csv.
struct test_case {
  std::string sweep;  ///< collective | advance | shaft
  int index = 0;      ///< 1-based within the sweep
  double mu = 0, shaft_deg = 0, theta75_deg = 0, a1_deg = 0, b1_deg = 0, ct_over_sigma = 0;
};

/// Reads the 17 test points (file_error with file:line on malformed rows).
inline std::vector<test_case> read_conditions(const std::string& path) {
  const auto t = io::read_csv(path);
  std::vector<test_case> out;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    test_case c;
    c.sweep = t.text(i, "sweep");
    c.index = static_cast<int>(t.number(i, "case"));
    c.mu = t.number(i, "mu");
    c.shaft_deg = t.number(i, "shaft_deg");
    c.theta75_deg = t.number(i, "theta75_deg");
    c.a1_deg = t.number(i, "A1_deg");
    c.b1_deg = t.number(i, "B1_deg");
    c.ct_over_sigma = t.number(i, "ct_over_sigma");
    if (c.sweep != "collective" && c.sweep != "advance" && c.sweep != "shaft")
      throw file_error(path, t.lines[i], "unknown sweep '" + c.sweep + "'");
    out.push_back(c);
  }
  return out;
}

/// The blade model: rigid, coincident flap and lag hinges, Harris's measured S_beta and I_beta.
inline blade::rigid_hinged_params blade_params(int stations = 24) {
  blade::rigid_hinged_params p;
  p.planform.radius = radius;
  p.planform.root_cutout = root_cutout;
  p.planform.chord = geometry::radial_function::constant(chord);
  p.planform.twist =
      geometry::radial_function::linear(root_cutout, 0.0, radius, deg_to_rad(twist_total_deg));
  p.planform.stations = stations;
  p.hub.flap_hinge_offset = hinge_offset;
  p.hub.lag_hinge_offset = hinge_offset;
  p.mass_per_length = geometry::radial_function::constant(mass_per_length);
  p.mass_start = root_cutout;
  p.flap_first_moment = weight_moment;
  p.flap_inertia = flap_inertia;
  // lag damper: c = 2 zeta nu_z Omega I, nu_z^2 = e S / I (coincident hinges)
  const double nuz = std::sqrt(hinge_offset * weight_moment / flap_inertia);
  p.lag.damper = 2 * lag_damping_ratio * nuz * omega * flap_inertia;
  p.gravity = true;
  return p;
}

/// The elastic articulated blade (blade::elastic_blade on the Hodges beam): the rigid blade's
/// planform, coincident flap and lag hinges at its offset with the same lag damper, and an
/// assumed structure (the model rotor's stiffnesses are not documented; docs/elastic_blade.md):
/// flap EI 30 N m^2, lag EI 300 N m^2, GJ 20 N m^2, EA = GA = 5e6 N, each times
/// `stiffness_scale`. The mass per unit length is linear from the hinge to the tip, m(r) =
/// m0 + m1 (r - e), with m0, m1 such that the first and second mass moments about the hinge of
/// the beam's lumped masses (`elements` elements) are Harris's S_beta and I_beta (what the rigid
/// blade uses), so that a stiff beam is the rigid blade. Section inertia per unit length: m c^2 /
/// 12 about the span and the normal, 1e-6 kg m about the chord (thin section).
inline blade::elastic_blade_params elastic_blade_params(double stiffness_scale = 1,
                                                        int stations = 24, int elements = 16) {
  const auto rigid = blade_params(stations);
  blade::elastic_blade_params p;
  p.planform = rigid.planform;
  p.root = blade::blade_root::hinged;
  p.root_offset = hinge_offset;
  p.elements = elements;
  // The beam lumps half of each element's mass (m at the element's midpoint u_j, length h) at
  // each of its nodes: S = sum_j h m_j u_j, I = sum_j h m_j (u_j^2 + h^2 / 4), linear in m0, m1.
  const double u = radius - hinge_offset, h = u / elements;
  double a11 = 0, a12 = 0, a21 = 0, a22 = 0;
  for (int j = 0; j < elements; ++j) {
    const double uj = (j + 0.5) * h, q = uj * uj + h * h / 4;
    a11 += h * uj;
    a12 += h * uj * uj;
    a21 += h * q;
    a22 += h * uj * q;
  }
  const double det = a11 * a22 - a12 * a21;
  const double m0 = (weight_moment * a22 - a12 * flap_inertia) / det;
  const double m1 = (a11 * flap_inertia - a21 * weight_moment) / det;
  auto& sc = p.section;
  sc.mass_per_length = geometry::radial_function::linear(hinge_offset, m0, radius, m0 + m1 * u);
  sc.ei2 = 30;
  sc.ei3 = 300;
  sc.gj = 20;
  sc.ea = 5e6;
  sc.ga2 = 5e6;
  sc.ga3 = 5e6;
  const double i13 = mass_per_length * chord * chord / 12;
  sc.inertia = {i13, 1e-6, i13};
  p.stiffness_scale = stiffness_scale;
  p.lag.damper = rigid.lag.damper;
  p.omega = omega;
  p.gravity = rigid.gravity;
  return p;
}

/// Free stream: V = mu Omega R / cos(alpha_s) (the disc plane is the shaft plane here).
inline flight_condition flight(const test_case& c) {
  flight_condition f;
  f.shaft_tilt = deg_to_rad(c.shaft_deg);
  f.speed = c.mu * omega * radius / std::cos(f.shaft_tilt);
  f.density = density;
  f.speed_of_sound = speed_of_sound;
  f.gravity = standard_gravity;
  return f;
}

/// Controls of a test point: measured theta_75, A1 = 0, B1 = -0.73 deg.
inline controls controls_of(const test_case& c) {
  controls k;
  k.collective = deg_to_rad(c.theta75_deg);
  k.reference = collective_reference::r75;
  k.a1_cyclic = deg_to_rad(c.a1_deg);
  k.b1_cyclic = deg_to_rad(c.b1_deg);
  k.omega = omega;
  return k;
}

/// How a Harris test point is flown: the blade and wake models and their numerics
/// (docs/validation_harris.md, docs/free_wake.md, docs/elastic_blade.md). The defaults are the
/// harris driver's.
struct run_settings {
  int stations = 24;              ///< aerodynamic strips per blade
  int steps_per_revolution = 36;  ///< time steps per revolution
  bool trim = true;               ///< collective trimmed to the measured CT/sigma
  int max_revolutions = 80;       ///< of the periodic solve
  /// Periodicity tolerance on the harmonics [rad]; empty: 0.002 deg (frozen), 0.02 deg (vpm).
  std::optional<double> harmonic_tolerance;
  bool progress = false;  ///< run_to_periodic's line per revolution on stderr
  // blade
  blade_kind blade = blade_kind::rigid;
  double stiffness_scale = 1;  ///< beam: factor on every assumed stiffness
  int elements = 16;           ///< beam elements per blade
  // wake
  wake_kind wake = wake_kind::drees;
  bool tip_loss = false;          ///< Prandtl tip loss on the frozen inflow
  double relaxation_revs = 0.25;  ///< lag of the momentum inflow toward the thrust [rev]
  /// Free wake: the particle wake's parameters (removal distance in radii below) ...
  wake::vortex_particles_params particles = default_particles();
  double removal_radii = 3;         ///< particles farther than this many R are removed (0: never)
  double inboard_cutoff_radii = 0;  ///< no shedding inboard of this fraction of R ...
  double inboard_cutoff_revs = 0;   ///< ... during the first this many revolutions
  bool double_precision = false;    ///< particles in double (default float)
  bool tree = false;                ///< the treecode (default: the direct SIMD sum)
  /// The air density ramps from 0 to its value over this many revolutions (the seed's smooth
  /// start; 0: impulsive start).
  double density_ramp_revs = 0;
  /// Periodicity on the means of windows of this many revolutions; 0: 5 in hover with the free
  /// wake (it never repeats exactly there), else 1.
  int averaging_revolutions = 0;

  /// The free wake's defaults of the Harris runs: two particles per node and step.
  static wake::vortex_particles_params default_particles() {
    wake::vortex_particles_params p;
    p.particles_per_step = 2;
    return p;
  }
};

/// The rotor case of one test point (one rotor case per test point, then the one runner,
/// run_rotor_case): Harris's blade (rigid, or elastic on the Hodges beam), hub, airfoil table
/// and operating point, the measured collective and cyclic as the first guess, the collective
/// trimmed to the measured thrust by the march method (Harris's lift slope 5.73 for the Newton
/// slope), the wake and numerics of `rs`.
inline rotor_case make_case(const test_case& c, const airfoil::table& foil,
                            const run_settings& rs = {}) {
  rotor_case k;
  k.title = "Harris (1972) " + c.sweep + ":" + std::to_string(c.index);
  k.blades = blades;
  if (rs.blade == blade_kind::rigid) {
    k.blade.params = blade_params(rs.stations);
  } else {
    k.blade.params = elastic_blade_params(rs.stiffness_scale, rs.stations, rs.elements);
    // the circulation solve's residual stalls the beam's Newton iteration at scaled increments
    // of 1e-7 to 1e-6 with the free wake (docs/elastic_blade.md): 1e-5 there, below 0.001 deg
    if (rs.wake == wake_kind::vpm) k.blade.beam_integrator.tolerance = 1e-5;
  }
  k.airfoil = airfoil::radial_distribution<>(airfoil::any_airfoil(foil));
  k.control = controls_of(c);
  k.flight = flight(c);
  k.settings.steps_per_revolution = rs.steps_per_revolution;
  k.wake.kind = rs.wake;
  const bool free_wake = rs.wake == wake_kind::vpm;
  if (!free_wake) {
    k.wake.frozen.relaxation_revs = rs.relaxation_revs;
    k.wake.frozen.tip_loss = rs.tip_loss;
  } else {
    auto& wp = k.wake.particles;
    wp = rs.particles;
    wp.removal_distance = rs.removal_radii * radius;
    wp.inboard_cutoff_radius = rs.inboard_cutoff_radii * radius;
    wp.inboard_cutoff_steps = std::lround(rs.inboard_cutoff_revs * rs.steps_per_revolution);
    k.wake.double_precision = rs.double_precision;
    if (!rs.tree) k.wake.evaluator.crossover = vpm::tree_evaluator::never_tree;
    k.flight.density_ramp_time = rs.density_ramp_revs * 2 * pi / omega;
  }
  // the collective trimmed once per revolution (window) to Harris's CT/sigma converted from his
  // solidity to the planform's
  k.method = trim_method::march;
  k.trim.target = rs.trim ? trim_target::thrust : trim_target::none;
  if (rs.trim)
    k.trim.ct_over_sigma =
        c.ct_over_sigma * solidity / geometry::solidity(k.blade.planform(), blades);
  k.lift_slope = lift_slope;
  auto& p = k.trim.periodic;
  p.max_revolutions = rs.max_revolutions;
  p.progress = rs.progress;
  p.harmonic_tolerance =
      rs.harmonic_tolerance ? *rs.harmonic_tolerance : deg_to_rad(free_wake ? 0.02 : 0.002);
  if (free_wake) p.load_tolerance = 2e-4;
  // hover: the free wake below the disc never repeats exactly (docs/free_wake.md, All 17 points)
  p.averaging_revolutions = rs.averaging_revolutions > 0 ? rs.averaging_revolutions
                            : free_wake && c.mu < 0.01   ? 5
                                                         : 1;
  return k;
}

/// What one test point gives.
struct point_result {
  test_case c;
  rotor_case_result run;             ///< the runner's result
  double theta75_deg = 0;            ///< collective flown at the end [deg]
  double ct_over_sigma = 0;          ///< with Harris's solidity
  double ct_over_sigma_scatter = 0;  ///< its standard deviation over the averaged revolutions
  std::vector<std::pair<double, double>> history;  ///< blade 1 (psi, beta) [deg], one more rev
  double seconds = 0;                              ///< wall time of the point [s]

  /// The trimmed, periodic revolution (or window means).
  const analysis::revolution_summary& last() const noexcept { return run.trim.last; }
  /// Harris's flapping of that revolution [rad].
  analysis::flapping flap() const { return run.trim.last.flap(); }
};

/// Runs a test point's case (run_rotor_case, one more revolution recording blade 1's flap angle
/// against azimuth); `on_step` sees every step (a time history, VTK, progress).
inline point_result run_point(const rotor_case& k, const test_case& c,
                              std::function<void(const rotor_view&)> on_step = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  point_result r;
  r.c = c;
  run_options o;
  o.extra_revolutions = 1;
  o.on_step = [&](const rotor_view& v) {
    if (on_step) on_step(v);
    if (v.after_trim())
      r.history.emplace_back(rad_to_deg(v.blade_azimuth(0)), rad_to_deg(v.observe(0)[0]));
  };
  r.run = run_rotor_case(k, o);
  const double sigma = r.run.solidity;
  r.theta75_deg = rad_to_deg(r.run.trim.last.collective);
  r.ct_over_sigma = r.run.trim.last.ct_over_sigma * sigma / solidity;
  r.ct_over_sigma_scatter = r.run.scatter.ct_over_sigma * sigma / solidity;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

/// RMS errors [deg] of beta0, a1, b1 over the collective-sweep points against a reference table
/// with columns beta0_deg, a1_deg, b1_deg (row i = collective point i + 1).
struct rms_errors {
  double beta0 = 0, a1 = 0, b1 = 0;
  int points = 0;
};

/// One row of the collective-sweep comparison: model, Harris (measured), SMARTROTOR (thesis).
struct comparison_row {
  double theta75_deg = 0;
  analysis::flapping model, harris, smartrotor;  ///< [deg]
};

/// The collective sweep against Harris's measurements and the thesis's SMARTROTOR results
/// (data/harris_collective_sweep.csv, data/smartrotor_results_collective.csv in data_dir).
struct collective_comparison {
  std::vector<comparison_row> rows;
  rms_errors model, smartrotor;  ///< against Harris
  double mean_model_b1 = 0;      ///< [deg]
};

inline collective_comparison compare_collective(const std::vector<point_result>& results,
                                                const std::string& data_dir) {
  const auto meas = io::read_csv(data_dir + "/harris_collective_sweep.csv");
  const auto smart = io::read_csv(data_dir + "/smartrotor_results_collective.csv");
  auto row_of = [](const io::csv_table& t, std::size_t i) {
    return analysis::flapping{t.number(i, "beta0_deg"), t.number(i, "a1_deg"),
                              t.number(i, "b1_deg")};
  };
  collective_comparison out;
  auto add = [](rms_errors& e, const analysis::flapping& m, const analysis::flapping& h) {
    e.beta0 += sq(m.beta0 - h.beta0);
    e.a1 += sq(m.a1 - h.a1);
    e.b1 += sq(m.b1 - h.b1);
    ++e.points;
  };
  for (const auto& r : results) {
    if (r.c.sweep != "collective") continue;
    const std::size_t i = static_cast<std::size_t>(r.c.index - 1);
    if (i >= meas.rows.size() || i >= smart.rows.size()) continue;
    comparison_row row;
    row.theta75_deg = r.theta75_deg;
    const auto f = r.flap();
    row.model = {rad_to_deg(f.beta0), rad_to_deg(f.a1), rad_to_deg(f.b1)};
    row.harris = row_of(meas, i);
    row.smartrotor = row_of(smart, i);
    add(out.model, row.model, row.harris);
    add(out.smartrotor, row.smartrotor, row.harris);
    out.mean_model_b1 += row.model.b1;
    out.rows.push_back(row);
  }
  for (auto* e : {&out.model, &out.smartrotor})
    if (e->points > 0) {
      e->beta0 = std::sqrt(e->beta0 / e->points);
      e->a1 = std::sqrt(e->a1 / e->points);
      e->b1 = std::sqrt(e->b1 / e->points);
    }
  if (!out.rows.empty()) out.mean_model_b1 /= static_cast<double>(out.rows.size());
  return out;
}

}  // namespace harris

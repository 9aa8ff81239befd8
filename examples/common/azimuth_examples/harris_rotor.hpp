// The Harris (1972) CH-47C model rotor: blade, hub, test conditions, running a test point, and
// the comparison with the measurements (shared by examples/harris, the tests and bench/).
#pragma once

#include <chrono>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "azimuth/airfoil/table.hpp"
#include "azimuth/blade/elastic_blade.hpp"
#include "azimuth/blade/rigid_hinged.hpp"
#include "azimuth/control/controls.hpp"
#include "azimuth/control/trim.hpp"
#include "azimuth/integrate/generalized_alpha.hpp"
#include "azimuth/integrate/odeint.hpp"
#include "azimuth/io/csv.hpp"
#include "azimuth/solver/rotor_solver.hpp"
#include "azimuth/wake/free_wake.hpp"
#include "azimuth/wake/frozen.hpp"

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
  p.mass_per_length = geometry::radial_function::linear(hinge_offset, m0, radius, m0 + m1 * u);
  p.section.ei_flap = 30;
  p.section.ei_lag = 300;
  p.section.gj = 20;
  p.section.ea = 5e6;
  p.section.ga = 5e6;
  const double i13 = mass_per_length * chord * chord / 12;
  p.section.inertia = vec3(i13, 1e-6, i13);
  p.stiffness_scale = stiffness_scale;
  p.lag_damper = rigid.lag.damper;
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

/// Numerical settings of a Harris run (docs/validation_harris.md).
struct run_settings {
  int stations = 24;              ///< aerodynamic strips per blade
  int steps_per_revolution = 36;  ///< RK4 steps per revolution
  bool tip_loss = false;          ///< Prandtl tip loss on the frozen inflow
  double relaxation_revs = 0.25;  ///< lag of the momentum inflow toward the thrust [rev]
  /// Free wake: the air density ramps from 0 to its value over this many revolutions (the seed's
  /// smooth start; 0: impulsive start).
  double density_ramp_revs = 0;
};

/// The solver of one test point: rigid hinged blades, wake::frozen<Law>, the .cld table, RK4.
template <class Law>
auto make_solver(const test_case& c, const airfoil::table& foil, const run_settings& rs = {}) {
  wake::frozen_params wp;
  wp.relaxation_revs = rs.relaxation_revs;
  wp.tip_loss = rs.tip_loss;
  solver_settings ss;
  ss.steps_per_revolution = rs.steps_per_revolution;
  return rotor_solver(blade::rigid_hinged(blade_params(rs.stations)), wake::frozen<Law>(wp), foil,
                      integrate::rk4{}, blades, controls_of(c), flight(c), ss);
}

/// The solver of one test point with elastic hinged blades (elastic_blade_params),
/// wake::frozen<Law>, the .cld table and the beam's generalized-alpha scheme
/// (integrate::generalized_alpha) at rs.steps_per_revolution.
template <class Law>
auto make_beam_solver(const test_case& c, const airfoil::table& foil, const run_settings& rs,
                      double stiffness_scale = 1, int elements = 16) {
  wake::frozen_params wp;
  wp.relaxation_revs = rs.relaxation_revs;
  wp.tip_loss = rs.tip_loss;
  solver_settings ss;
  ss.steps_per_revolution = rs.steps_per_revolution;
  return rotor_solver(
      blade::elastic_blade(elastic_blade_params(stiffness_scale, rs.stations, elements)),
      wake::frozen<Law>(wp), foil, integrate::generalized_alpha{}, blades, controls_of(c),
      flight(c), ss);
}

/// Solver settings of a free-wake run: rs.steps_per_revolution, no start-up passes (the wake
/// starts empty: nothing to converge at t = 0).
inline solver_settings vpm_settings(const run_settings& rs) {
  solver_settings ss;
  ss.steps_per_revolution = rs.steps_per_revolution;
  ss.initial_passes = 0;
  return ss;
}

/// Flight condition of a free-wake run: the test point's, with the density ramped from 0 over
/// rs.density_ramp_revs revolutions.
inline flight_condition vpm_flight(const test_case& c, const run_settings& rs) {
  flight_condition f = flight(c);
  f.density_ramp_time = rs.density_ramp_revs * 2 * pi / omega;
  return f;
}

/// The solver of one test point with the free vortex particle wake (Winckelmans-Leonard
/// kernel, storage S, particle sums by Evaluator: the treecode above its crossover by default):
/// rigid hinged blades, the .cld table, RK4 at rs.steps_per_revolution.
template <class S = float, class Evaluator = vpm::tree_evaluator>
auto make_vpm_solver(const test_case& c, const airfoil::table& foil, const run_settings& rs,
                     const wake::vortex_particles_params& wp, Evaluator ev = {}) {
  return rotor_solver(blade::rigid_hinged(blade_params(rs.stations)),
                      wake::vortex_particles<vpm::winckelmans_leonard, S, Evaluator>(wp, ev), foil,
                      integrate::rk4{}, blades, controls_of(c), vpm_flight(c, rs),
                      vpm_settings(rs));
}

/// The solver of one test point with elastic hinged blades (elastic_blade_params, the beam's
/// generalized-alpha scheme) and the free vortex particle wake (as make_vpm_solver: the
/// Winckelmans-Leonard kernel, storage S, Evaluator), the .cld table, rs.steps_per_revolution.
/// The beam's loads are evaluated at every Newton iterate of each blade with the other blades at
/// their last poses (docs/elastic_blade.md, coupling of the blades). Those loads carry the
/// residual of the circulation solve (up to its tolerance 1e-6, and more where it stops
/// unconverged at the kinks of the table), which differs from iterate to iterate and stalls the
/// beam's Newton iteration at scaled increments of 1e-7 to 1e-6 (its default tolerance is 1e-9):
/// the beam's Newton tolerance is 1e-5 here (1e-5 of the beam's length in displacement, 1e-5
/// rad in rotation, below 0.001 deg).
template <class S = float, class Evaluator = vpm::tree_evaluator>
auto make_beam_vpm_solver(const test_case& c, const airfoil::table& foil, const run_settings& rs,
                          const wake::vortex_particles_params& wp, double stiffness_scale = 1,
                          int elements = 16, Evaluator ev = {}) {
  integrate::generalized_alpha ga;
  ga.tolerance = 1e-5;
  return rotor_solver(
      blade::elastic_blade(elastic_blade_params(stiffness_scale, rs.stations, elements)),
      wake::vortex_particles<vpm::winckelmans_leonard, S, Evaluator>(wp, ev), foil, ga, blades,
      controls_of(c), vpm_flight(c, rs), vpm_settings(rs));
}

/// Trim options of a test point: collective trimmed to the measured CT/sigma (converted from
/// Harris's solidity to the planform's) when `trim`, else flown at the measured collective.
inline trim_options trim_for(const test_case& c, const geometry::planform& p, bool trim) {
  trim_options to;
  if (trim) to.target_ct_over_sigma = c.ct_over_sigma * solidity / geometry::solidity(p, blades);
  to.lift_slope = lift_slope;
  return to;
}

/// What one test point gives.
struct point_result {
  test_case c;
  trim_result trim;
  double theta75_deg = 0;            ///< collective flown at the end [deg]
  double ct_over_sigma = 0;          ///< with Harris's solidity
  double ct_over_sigma_scatter = 0;  ///< its standard deviation over trim.averaged_revolutions
  std::vector<std::pair<double, double>> history;  ///< blade 1 (psi, beta) [deg], one more rev
  double seconds = 0;                              ///< wall time of the point [s]
  std::size_t particles = 0;                       ///< free wake: particles at the end
  long steps = 0;                                  ///< time steps run
};

/// Runs a test point on a composed solver: quasi-static start where the blade model has one,
/// run_to_periodic with `to` (on_step after each step), then one more revolution recording blade
/// 1's flap angle (observable 0) against azimuth.
template <class Solver, class OnStep = no_observer>
point_result run_point(Solver& solver, const test_case& c, const trim_options& to,
                       OnStep&& on_step = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  const double sigma = geometry::solidity(solver.blade().planform(), blades);
  if constexpr (hinge_equilibrium_model<typename Solver::blade_type>)
    quasi_static_start(solver, to);
  point_result r;
  r.c = c;
  r.trim = run_to_periodic(solver, to, no_observer{}, on_step);
  r.theta75_deg = rad_to_deg(r.trim.last.collective);
  r.ct_over_sigma = r.trim.last.ct_over_sigma * sigma / solidity;
  r.ct_over_sigma_scatter = r.trim.scatter.ct_over_sigma * sigma / solidity;
  const int n = solver.settings().steps_per_revolution;
  for (int i = 0; i < n; ++i) {
    solver.step();
    on_step(std::as_const(solver));
    r.history.emplace_back(rad_to_deg(solver.blade_azimuth(0)), rad_to_deg(solver.observe(0)[0]));
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.steps = solver.step_index();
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
  analysis::harmonics model, harris, smartrotor;  ///< [deg]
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
    return analysis::harmonics{t.number(i, "beta0_deg"), t.number(i, "a1_deg"),
                               t.number(i, "b1_deg")};
  };
  collective_comparison out;
  auto add = [](rms_errors& e, const analysis::harmonics& m, const analysis::harmonics& h) {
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
    const auto& f = r.trim.last.flap;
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

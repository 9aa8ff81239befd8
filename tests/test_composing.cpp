// The snippets of docs/composing.md, compiled and run (ctest composing_doc_in_sync checks that
// every cpp block of the page is in this file as it is): each composes a solver of one blade
// model and one wake model and flies the Harris rotor for a revolution or two. Run from the
// source directory, so that the snippets' data/23573.cld is the shipped table.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "azimuth/azimuth.hpp"

using namespace azimuth;

// The snippets are docs/composing.md's code blocks as they are (composing_doc_in_sync):
// hand-aligned comments, not reformatted.
// clang-format off

namespace {
// The snippets name data/23573.cld relative to the source directory.
struct in_source_dir {
  in_source_dir() { std::filesystem::current_path(AZIMUTH_SOURCE_DIR); }
};
}  // namespace

TEST_CASE("composing.md: the rigid hinged blade with a frozen inflow law", "[composing]") {
  const in_source_dir here;
  // 1. the blade: planform, hub, mass, hinges
  blade::rigid_hinged_params p;
  p.planform.radius = 0.8321;
  p.planform.root_cutout = 0.16;   // at or outboard of the lag hinge
  p.planform.chord = 0.0582;       // a number is a constant radial distribution
  p.planform.twist = geometry::radial_function::linear(0.16, 0.0, 0.8321, deg_to_rad(-9.14));
  p.planform.stations = 24;
  p.hub.flap_hinge_offset = p.hub.lag_hinge_offset = 0.0191;
  p.mass_per_length = 0.2;
  p.mass_start = 0.16;
  p.flap_first_moment = 0.06789;   // measured S_beta [kg m] replaces the integrated one
  p.flap_inertia = 0.03351;        // measured I_beta [kg m^2]
  p.lag.damper = 0.54;             // [N m s/rad], 25% of critical
  blade::rigid_hinged blade(p);    // validates, throws parameter_error naming the member

  // 2. the airfoil
  airfoil::table foil(airfoil::read_cld("data/23573.cld"));   // file_error with file:line

  // 3. controls, flight condition, settings
  controls c;
  c.collective = deg_to_rad(8.0);  // at 0.75 R by default
  c.b1_cyclic = deg_to_rad(-0.73);
  c.omega = 164.8;                 // required: NaN until set, validate() says so
  flight_condition f;
  f.speed = 10.97;
  f.shaft_tilt = deg_to_rad(-1.35);
  f.density = 1.255;
  f.speed_of_sound = 338.6;
  solver_settings s;
  s.steps_per_revolution = 36;

  // 4. the composition: Drees's linear inflow (wake::frozen<> holds any of the seven laws as a
  // value: wake::frozen<>(params, wake::uniform{}) is the same type)
  rotor_solver solver(blade, wake::frozen<wake::drees>(), foil, integrate::rk4{}, 4, c, f, s);

  // 5. run: trim the collective to CT/sigma = 0.08 during the march, stop when periodic
  trim_options t;
  t.target_ct_over_sigma = 0.08;
  t.lift_slope = 5.73;
  blade::quasi_static_start(solver, t);  // hinged blades: start at the hinge equilibrium
  trim_result r = run_to_periodic(solver, t, [](const analysis::revolution_summary& rev) {
    std::printf("rev %d CT/sigma %.4f\n", rev.revolution, rev.ct_over_sigma);
  });
  // r.last.flap().beta0, .a1, .b1 [rad] (Harris's view of the flap angle's harmonics);
  // r.last.observables (every blade observable's mean, cos and sin harmonics); r.last.ct, .cq,
  // .cp, .figure_of_merit; r.last.hub_force, .hub_moment (H frame); r.converged
  CHECK(r.last.ct_over_sigma > 0.05);
  CHECK(std::abs(rad_to_deg(r.last.flap().beta0)) < 10);
}

TEST_CASE("composing.md: the rigid hinged blade in the free vortex particle wake", "[composing]") {
  const in_source_dir here;
  airfoil::table foil(airfoil::read_cld("data/23573.cld"));
  blade::rigid_hinged_params p;
  p.planform.radius = 0.8321;
  p.planform.root_cutout = 0.16;
  p.planform.chord = 0.0582;
  p.planform.twist = geometry::radial_function::linear(0.16, 0.0, 0.8321, deg_to_rad(-9.14));
  p.planform.stations = 12;
  p.hub.flap_hinge_offset = p.hub.lag_hinge_offset = 0.0191;
  p.mass_per_length = 0.2;
  p.mass_start = 0.16;
  p.flap_first_moment = 0.06789;
  p.flap_inertia = 0.03351;
  p.lag.damper = 0.54;
  controls c;
  c.collective = deg_to_rad(8.0);
  c.omega = 164.8;
  flight_condition f;
  f.speed = 10.97;
  f.density = 1.255;
  f.speed_of_sound = 338.6;
  solver_settings s;
  s.steps_per_revolution = 18;     // 20 deg per step (10 deg is the converged setting)

  wake::vortex_particles_params wp;
  wp.particles_per_step = 2;       // two sub-rows per step
  wp.removal_distance = 3 * 0.8321;  // [m]: particles beyond 3 R are removed (>= 1.5 R)
  // the Winckelmans-Leonard kernel, float particles, the treecode above its crossover
  rotor_solver solver(blade::rigid_hinged(p), wake::vortex_particles<>(wp), foil,
                      integrate::rk4{}, 4, c, f, s);
  trim_options t;
  t.max_revolutions = 2;           // a short run; a free wake needs 10-30 revolutions
  t.min_revolutions = 2;
  blade::quasi_static_start(solver, t);
  const trim_result r = run_to_periodic(solver, t);
  const auto& particles = solver.wake_state().field;  // vpm::particle_field<float>, H frame
  std::printf("%zu particles, beta0 %.3f deg\n", particles.size(), rad_to_deg(r.last.flap().beta0));
  CHECK(particles.size() > 1000);
  CHECK(r.revolutions == 2);
}

TEST_CASE("composing.md: the elastic blade with a frozen inflow", "[composing]") {
  const in_source_dir here;
  airfoil::table foil(airfoil::read_cld("data/23573.cld"));
  blade::elastic_blade_params e;
  e.planform.radius = 0.8321;
  e.planform.root_cutout = 0.16;
  e.planform.chord = 0.0582;
  e.planform.twist = geometry::radial_function::linear(0.16, 0.0, 0.8321, deg_to_rad(-9.14));
  e.planform.stations = 12;
  e.root = blade::blade_root::hinged;  // or clamped (hingeless)
  e.root_offset = 0.0191;              // the hinges (or the clamp) [m]
  e.elements = 8;
  e.section.ei2 = 30;                  // flap bending [N m^2]; each a number or a radial table
  e.section.ei3 = 300;                 // lag bending
  e.section.gj = 20;
  e.section.ea = e.section.ga2 = e.section.ga3 = 5e6;
  e.section.mass_per_length = 0.2;     // [kg/m]
  e.section.inertia = {6e-5, 1e-6, 6e-5};  // [kg m] about the section axes 1, 2, 3
  e.lag.damper = 0.54;                 // at the lag hinge [N m s/rad]
  e.omega = 164.8;                     // the beam's nominal speed (its scales)
  controls c;
  c.collective = deg_to_rad(8.0);
  c.omega = 164.8;
  flight_condition f;
  f.speed = 10.97;
  f.density = 1.255;
  f.speed_of_sound = 338.6;
  solver_settings s;
  s.steps_per_revolution = 36;
  rotor_solver solver(blade::elastic_blade(e), wake::frozen<>(wake::frozen_params{}, wake::drees{}),
                      foil, integrate::generalized_alpha{}, 4, c, f, s);
  trim_options t;
  t.max_revolutions = 2;
  t.min_revolutions = 2;
  const trim_result r = run_to_periodic(solver, t);  // no quasi-static start: the beam starts at rest
  std::printf("tip flap %.5f R\n", r.last.find("tip_flap")->h.mean);
  CHECK(r.revolutions == 2);
  CHECK(std::abs(r.last.find("tip_flap")->h.mean) < 0.1);
}

TEST_CASE("composing.md: the elastic blade in the free wake", "[composing]") {
  const in_source_dir here;
  airfoil::table foil(airfoil::read_cld("data/23573.cld"));
  blade::elastic_blade_params e;
  e.planform.radius = 0.8321;
  e.planform.root_cutout = 0.16;
  e.planform.chord = 0.0582;
  e.planform.stations = 8;
  e.root_offset = 0.0191;
  e.elements = 6;
  e.stiffness_scale = 100;             // a stiff blade, for a short example
  e.section.mass_per_length = 0.2;
  e.section.inertia = {6e-5, 1e-6, 6e-5};
  e.lag.damper = 0.54;
  e.omega = 164.8;
  controls c;
  c.collective = deg_to_rad(8.0);
  c.omega = 164.8;
  flight_condition f;
  f.speed = 10.97;
  f.density = 1.255;
  f.speed_of_sound = 338.6;
  solver_settings s;
  s.steps_per_revolution = 12;
  integrate::generalized_alpha ga;
  ga.tolerance = 1e-5;  // the circulation solve's residual stalls the beam's Newton below
  rotor_solver solver(blade::elastic_blade(e), wake::vortex_particles<>(), foil, ga, 4, c, f, s);
  for (int i = 0; i < 12; ++i) solver.step();  // one revolution, step by step
  std::printf("%zu particles\n", solver.wake_state().field.size());
  CHECK(solver.wake_state().field.size() > 100);
}
// clang-format on

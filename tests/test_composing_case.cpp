// The case-layer snippet of docs/composing.md, compiled and run (a translation unit of its own:
// the runner compiles the six solver stacks). ctest composing_doc_in_sync checks that it is the
// page's block as it is.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>

#include "azimuth/azimuth.hpp"

using namespace azimuth;

// The snippets are docs/composing.md's code blocks as they are (composing_doc_in_sync):
// hand-aligned comments, not reformatted.
// clang-format off

TEST_CASE("composing.md: the case layer, any blade, any wake, one runner", "[composing]") {
  std::filesystem::current_path(AZIMUTH_SOURCE_DIR);
  rotor_case k;
  k.blades = 4;
  blade::rigid_hinged_params p;
  p.planform.radius = 0.8321;
  p.planform.root_cutout = 0.16;
  p.planform.chord = 0.0582;
  p.planform.stations = 12;
  p.hub.flap_hinge_offset = p.hub.lag_hinge_offset = 0.0191;
  p.mass_per_length = 0.2;
  p.lag.damper = 0.54;
  k.blade.params = p;                    // or a blade::elastic_blade_params
  k.airfoil = airfoil::radial_distribution<>(airfoil::table(airfoil::read_cld("data/23573.cld")));
  k.control.collective = deg_to_rad(8.0);
  k.control.omega = 164.8;
  k.flight.speed = 10.97;
  k.flight.density = 1.255;
  k.flight.speed_of_sound = 338.6;
  k.settings.steps_per_revolution = 36;
  k.wake.kind = wake_kind::pitt_peters;  // any frozen law, or wake_kind::vpm
  k.trim.target = trim_target::thrust;
  k.trim.ct_over_sigma = 0.07;
  k.trim.periodic.max_revolutions = 30;
  run_options o;
  o.on_step = [](const rotor_view& v) {  // one observer type for every blade and wake
    if (v.step_index() % 36 == 0) std::printf("t = %.3f s\n", v.time());
  };
  o.restart_to = (std::filesystem::temp_directory_path() / "composing.rst").string();
  const rotor_case_result r = run_rotor_case(k, o);
  std::printf("collective %.3f deg, converged %d\n", rad_to_deg(r.trim.control.collective),
              int(r.converged));
  CHECK(r.converged);
  CHECK(r.trim.last.ct_over_sigma == Approx(0.07).margin(2e-5));
  CHECK(std::filesystem::exists(o.restart_to));
}
// clang-format on

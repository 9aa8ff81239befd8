// Refactoring guards on the Harris rotor. (1) The case layer (one rotor case per test point, one
// runner, the seven frozen laws as one wake type, the wake's state out of the policy) gives the
// results of the code before it (0b04c2e, the harris driver's CSV) within 0.001 deg on beta0,
// a1, b1: all 17 points with every frozen law and rigid blades, four points with elastic blades,
// and short free-wake runs with rigid and elastic blades. (2) The coupled rotor step gives the
// per-blade step's results within 0.01 deg (Drees and uniform inflow, all 17 points).
#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

#include "azimuth/airfoil/airfoil.hpp"
#include "azimuth_examples/harris_rotor.hpp"

using namespace azimuth;

namespace {

const std::string data = AZIMUTH_DATA_DIR;
const std::string regression = std::string(AZIMUTH_TEST_DIR "/data/regression/");

// Runs every point of the reference file `reference` (harris driver CSV columns: sweep, case,
// beta0_deg, a1_deg, b1_deg) with the settings `rs` and returns the largest difference [deg].
double largest_change(const std::string& reference, const harris::run_settings& rs,
                      double tolerance_deg) {
  const airfoil::table foil(airfoil::read_cld(data + "/23573.cld"));
  const auto cases = harris::read_conditions(data + "/harris_conditions.csv");
  const auto ref = io::read_csv(regression + reference);
  REQUIRE(!ref.rows.empty());
  double worst = 0;
  for (std::size_t i = 0; i < ref.rows.size(); ++i) {
    const std::string sweep = ref.text(i, "sweep");
    const int index = static_cast<int>(ref.number(i, "case"));
    const auto it = std::find_if(cases.begin(), cases.end(), [&](const auto& c) {
      return c.sweep == sweep && c.index == index;
    });
    REQUIRE(it != cases.end());
    const auto r = harris::run_point(harris::make_case(*it, foil, rs), *it);
    INFO(reference << ": " << sweep << ":" << index);
    const auto f = r.flap();
    const double d0 = std::abs(rad_to_deg(f.beta0) - ref.number(i, "beta0_deg"));
    const double d1 = std::abs(rad_to_deg(f.a1) - ref.number(i, "a1_deg"));
    const double d2 = std::abs(rad_to_deg(f.b1) - ref.number(i, "b1_deg"));
    CHECK(d0 < tolerance_deg);
    CHECK(d1 < tolerance_deg);
    CHECK(d2 < tolerance_deg);
    const auto& h = ref.header;
    if (std::find(h.begin(), h.end(), "converged") != h.end())
      CHECK(r.run.trim.converged == (ref.number(i, "converged") == 1));
    worst = std::max({worst, d0, d1, d2});
  }
  return worst;
}

}  // namespace

TEST_CASE("Harris, frozen inflow: the case layer reproduces the code before it",
          "[regression][harris]") {
  for (const auto& w : wake_kinds) {
    if (!w.frozen) continue;
    harris::run_settings rs;
    rs.wake = w.kind;
    const double worst =
        largest_change("harris_" + std::string(w.name) + "_before_case_layer.csv", rs, 1e-3);
    WARN(w.name << ": largest change " << worst << " deg");
  }
}

TEST_CASE("Harris, elastic blades: the case layer reproduces the code before it",
          "[regression][harris][beam]") {
  harris::run_settings rs;  // harris --blade beam --stations 12 --beam-elements 8 (Drees, trimmed)
  rs.blade = blade_kind::beam;
  rs.stations = 12;
  rs.elements = 8;
  WARN("beam: largest change " << largest_change("harris_beam_before_case_layer.csv", rs, 1e-3)
                               << " deg");
}

TEST_CASE("Harris, free wake: the case layer reproduces the code before it",
          "[regression][harris][vpm]") {
  // two revolutions at 20 deg per step with 12 strips, revolution against revolution: harris
  // --wake vpm --revs 2 --deg-per-step 20 --stations 12 --average-revs 1 [--trim none]
  // [--blade beam --beam-elements 8]
  harris::run_settings rs;
  rs.wake = wake_kind::vpm;
  rs.stations = 12;
  rs.steps_per_revolution = 18;
  rs.max_revolutions = 2;
  rs.averaging_revolutions = 1;
  harris::run_settings fixed = rs;
  fixed.trim = false;
  WARN("free wake: largest change "
       << largest_change("harris_vpm_before_case_layer.csv", fixed, 1e-3) << " deg");
  WARN("free wake, trimmed: largest change "
       << largest_change("harris_vpm_trim_before_case_layer.csv", rs, 1e-3) << " deg");
  harris::run_settings beam = fixed;
  beam.blade = blade_kind::beam;
  beam.elements = 8;
  WARN("free wake, elastic blades: largest change "
       << largest_change("harris_beam_vpm_before_case_layer.csv", beam, 1e-3) << " deg");
}

TEST_CASE("Harris, coupled step: reproduces the per-blade step it replaced",
          "[regression][harris]") {
  for (const auto law : {wake_kind::drees, wake_kind::uniform}) {
    harris::run_settings rs;
    rs.wake = law;
    const std::string name(info(law).name);
    WARN(name << ": largest change "
              << largest_change("harris_" + name + "_before_coupled_step.csv", rs, 0.01) << " deg");
  }
}

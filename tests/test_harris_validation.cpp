// Harris (1972) collective sweep: the frozen-inflow models against the measured flapping.
#include <catch2/catch.hpp>

#include "azimuth/airfoil/airfoil.hpp"
#include "azimuth_examples/harris_rotor.hpp"

using namespace azimuth;

namespace {

struct sweep_errors {
  double beta0 = 0, a1 = 0, b1 = 0, mean_b1 = 0;
};

sweep_errors collective_sweep(const airfoil::table& foil, wake_kind law) {
  const std::string data = AZIMUTH_DATA_DIR;
  const auto cases = harris::read_conditions(data + "/harris_conditions.csv");
  std::vector<harris::point_result> results;
  for (const auto& c : cases) {
    if (c.sweep != "collective") continue;
    harris::run_settings rs;
    rs.wake = law;
    const rotor_case k = harris::make_case(c, foil, rs);
    results.push_back(harris::run_point(k, c));
    const auto& r = results.back().run;
    INFO("collective case " << c.index);
    REQUIRE(r.converged);
    REQUIRE(r.trim.last.ct_over_sigma == Approx(*k.trim.ct_over_sigma).margin(2e-5));
  }
  const auto cmp = harris::compare_collective(results, data);
  REQUIRE(cmp.model.points == 6);
  return {cmp.model.beta0, cmp.model.a1, cmp.model.b1, cmp.mean_model_b1};
}

}  // namespace

TEST_CASE("Harris: uniform inflow under-predicts b1, linear (Drees) inflow recovers most of it",
          "[validation][harris]") {
  const airfoil::table foil(airfoil::read_cld(std::string(AZIMUTH_DATA_DIR "/23573.cld")));
  const auto uni = collective_sweep(foil, wake_kind::uniform);
  const auto drees = collective_sweep(foil, wake_kind::drees);
  INFO("uniform RMS beta0 " << uni.beta0 << " a1 " << uni.a1 << " b1 " << uni.b1);
  INFO("drees   RMS beta0 " << drees.beta0 << " a1 " << drees.a1 << " b1 " << drees.b1);
  // Harris's finding: measured b1 averages 2.5 deg over the sweep; uniform inflow gives a few
  // tenths, several times too small
  CHECK(uni.mean_b1 < 0.5);
  CHECK(uni.b1 > 2.0);
  // the fore-aft inflow gradient of a linear law recovers most of the lateral flapping
  CHECK(drees.mean_b1 > 3 * uni.mean_b1);
  CHECK(drees.b1 < 0.5 * uni.b1);
  // and beats the thesis's SMARTROTOR errors on a1 and b1 (1.14 and 1.43 deg)
  CHECK(drees.a1 < 1.14);
  CHECK(drees.b1 < 1.43);
  CHECK(drees.beta0 < 1.0);
}

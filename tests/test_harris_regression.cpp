// Refactoring guard: the coupled rotor step gives the same Harris results as the per-blade step
// it replaced (within 0.01 deg on beta0, a1, b1 for all 17 points, Drees and uniform inflow).
#include <catch2/catch.hpp>

#include "azimuth/airfoil/airfoil.hpp"
#include "azimuth_examples/harris_rotor.hpp"

using namespace azimuth;

namespace {
template <class Law>
void compare_with(const std::string& reference) {
  const std::string data = AZIMUTH_DATA_DIR;
  const airfoil::table foil(airfoil::read_cld(data + "/23573.cld"));
  const auto cases = harris::read_conditions(data + "/harris_conditions.csv");
  const auto ref = io::read_csv(std::string(AZIMUTH_TEST_DIR) + "/data/regression/" + reference);
  REQUIRE(ref.rows.size() == cases.size());
  double worst = 0;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    REQUIRE(ref.text(i, "sweep") == c.sweep);
    REQUIRE(ref.number(i, "case") == c.index);
    auto solver = harris::make_solver<Law>(c, foil);
    const auto r =
        harris::run_point(solver, c, harris::trim_for(c, solver.blade().planform(), true));
    INFO(c.sweep << ":" << c.index);
    REQUIRE(r.trim.converged);
    const auto& f = r.trim.last.flap();
    const double d0 = std::abs(rad_to_deg(f.beta0) - ref.number(i, "beta0_deg"));
    const double d1 = std::abs(rad_to_deg(f.a1) - ref.number(i, "a1_deg"));
    const double d2 = std::abs(rad_to_deg(f.b1) - ref.number(i, "b1_deg"));
    CHECK(d0 < 0.01);
    CHECK(d1 < 0.01);
    CHECK(d2 < 0.01);
    worst = std::max({worst, d0, d1, d2});
  }
  WARN(reference << ": largest change " << worst << " deg");
}
}  // namespace

TEST_CASE("Harris, Drees inflow: the coupled step reproduces the per-blade step",
          "[regression][harris]") {
  compare_with<wake::drees>("harris_drees_before_coupled_step.csv");
}

TEST_CASE("Harris, uniform inflow: the coupled step reproduces the per-blade step",
          "[regression][harris]") {
  compare_with<wake::uniform>("harris_uniform_before_coupled_step.csv");
}

// The solver's fixed point for circulation-coupled wakes: induced velocity and bound circulation
// of the same evaluation must agree at convergence, and every stage of the coupled step sees all
// blades' stations in one wake call.
#include <catch2/catch.hpp>

#include <limits>

#include "azimuth/airfoil/thin_airfoil.hpp"
#include "azimuth/blade/rigid_hinged.hpp"
#include "azimuth/integrate/odeint.hpp"
#include "azimuth/solver/rotor_solver.hpp"
#include "azimuth/wake/concepts.hpp"

using namespace azimuth;

namespace {
// A toy wake whose downwash at a station is proportional to that station's bound circulation
// in the snapshot: w = -k Gamma z_H (a local "near-wake" feedback), found by nearest station;
// plus a uniform "free wake" part w0 independent of Gamma. Counts its calls.
struct local_feedback_wake {
  static constexpr bool circulation_coupled = true;
  struct state {};  // nothing changes in time
  struct workspace {
    long free_calls = 0;  // counted where a wake may write during evaluations
    std::size_t last_points = 0;
  };
  double k = 0.5;   // [1/m]
  double w0 = 0.0;  // [m/s]
  workspace make_workspace() const { return {}; }
  template <class Evaluate>
  void initialize(state&, workspace&, const rotor_snapshot&, Evaluate&&) const {}
  void advance(state&, workspace&, double, const rotor_snapshot&, const rotor_snapshot&) const {}
  void free_velocity(const state&, workspace& ws, const rotor_snapshot&,
                     std::span<const vec3> points, std::span<vec3> out) const {
    ++ws.free_calls;
    ws.last_points = points.size();
    for (auto& o : out) o = vec3(0, 0, -w0);
  }
  void bound_velocity(const state&, workspace&, const rotor_snapshot& s,
                      std::span<const vec3> points, std::span<vec3> out) const {
    for (std::size_t i = 0; i < points.size(); ++i) {
      double best = std::numeric_limits<double>::infinity(), gamma = 0;
      for (const auto& b : s.blades)
        for (std::size_t j = 0; j < b.poses.size(); ++j) {
          const double d = (b.poses[j].position - points[i]).squaredNorm();
          if (d < best) {
            best = d;
            gamma = b.loads[j].gamma;
          }
        }
      out[i] = vec3(0, 0, -k * gamma);
    }
  }
  void induced_velocity(const state& st, workspace& ws, const rotor_snapshot& s,
                        std::span<const vec3> points, std::span<vec3> out) const {
    bound_velocity(st, ws, s, points, out);
    for (auto& o : out) o.z() -= w0;
  }
};
static_assert(wake::circulation_coupled_wake<local_feedback_wake>);

blade::rigid_hinged_params params() {
  blade::rigid_hinged_params p;
  p.planform.radius = 1.0;
  p.planform.root_cutout = 0.2;
  p.planform.chord = geometry::radial_function::constant(0.08);
  p.planform.stations = 12;
  p.mass_per_length = geometry::radial_function::constant(0.5);
  p.lag.locked = true;
  p.gravity = false;
  return p;
}
}  // namespace

TEST_CASE("circulation-coupled wake: the fixed point makes Gamma and downwash consistent",
          "[solver][coupling]") {
  controls c;
  c.collective = deg_to_rad(8);
  c.omega = 50;
  flight_condition f;
  solver_settings ss;
  ss.coupling.tolerance = 1e-10;
  ss.coupling.iterations = 200;
  ss.coupling.relaxation = 0.7;
  auto run = [&](double k) {
    local_feedback_wake w;
    w.k = k;
    w.w0 = 0.3;
    rotor_solver solver(blade::rigid_hinged(params()), w, airfoil::thin_airfoil{}, integrate::rk4{},
                        2, c, f, ss);
    const long calls0 = solver.wake_workspace().free_calls;
    for (int i = 0; i < 5; ++i) solver.step();
    // RK4: 4 stages per step, the first reused from the step's start snapshot; + 1 snapshot
    CHECK(solver.wake_workspace().free_calls - calls0 == 5 * (3 + 1));
    CHECK(solver.wake_workspace().last_points ==
          2 * 12);  // all stations of both blades in one call
    CHECK(solver.coupling().unconverged == 0);
    CHECK(solver.coupling().max_residual <= 1e-10);
    return solver.snapshot();
  };
  const auto snap = run(0.5);
  double gmax = 0;
  for (const auto& b : snap.blades)
    for (const auto& l : b.loads) {
      gmax = std::max(gmax, std::abs(l.gamma));
      // the downwash used for the loads is the one the final circulation induces
      CHECK(l.induced.z() == Approx(-0.5 * l.gamma - 0.3).margin(1e-8));
      // and the circulation is the one those loads produce (Kutta-Joukowski of the same load)
      const double u = std::hypot(l.ut, l.up);
      CHECK(l.gamma == Approx(0.5 * u * 0.08 * l.cl).epsilon(1e-8));
    }
  REQUIRE(gmax > 0.1);  // a loaded rotor, not a trivial fixed point
  // the feedback downwash reduces every station's circulation compared with no feedback
  const auto snap0 = run(0.0);
  for (std::size_t k = 0; k < snap.blades.size(); ++k)
    for (std::size_t i = 0; i < snap.blades[k].loads.size(); ++i) {
      const double g = snap.blades[k].loads[i].gamma, g0 = snap0.blades[k].loads[i].gamma;
      CHECK(g0 > 0);
      CHECK(g < g0);
    }
}

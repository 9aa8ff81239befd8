// Cost of rotor time steps: the Harris rotor (rigid hinged blades, frozen Drees inflow, RK4),
// and the free wake's evaluation at the blade stations of a wake-sized particle field.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>
#include <vector>

#include "azimuth/airfoil/airfoil.hpp"
#include "azimuth/wake/vortex_particles/dynamics.hpp"
#include "azimuth_examples/harris_rotor.hpp"

namespace {

// One Harris test point (collective sweep, point 4) as in data/harris_conditions.csv.
harris::test_case point4() {
  harris::test_case c;
  c.sweep = "collective";
  c.index = 4;
  c.mu = 0.0806;
  c.shaft_deg = -1.35;
  c.theta75_deg = 6.738;
  c.b1_deg = -0.73;
  return c;
}

// Time per step of the frozen-inflow rotor (24 stations, 36 steps per revolution).
void bm_rigid_drees_step(benchmark::State& st) {
  using namespace azimuth;
  const airfoil::table foil(airfoil::read_cld(AZIMUTH_DATA_DIR "/23573.cld"));
  // the harris driver's case of the point (harris::make_case), composed as one solver type
  const rotor_case k = harris::make_case(point4(), foil);
  rotor_solver solver(blade::rigid_hinged(*k.blade.rigid()),
                      wake::frozen<>(k.wake.frozen, k.wake.law()), k.airfoil, integrate::rk4{},
                      k.blades, k.control, k.flight, k.settings);
  for (int i = 0; i < 360; ++i) solver.step();  // past the start-up transient
  for (auto _ : st) {
    solver.step();
    benchmark::DoNotOptimize(solver.loads().thrust);
  }
  st.counters["stations"] = 24 * harris::blades;
}
BENCHMARK(bm_rigid_drees_step)->Name("rotor_step/rigid/drees")->Unit(benchmark::kMicrosecond);

// A wake-sized particle field of n particles: N_b helical sheets of 25 trailing lines below a
// rotor of radius R, pitch of a Harris-like descent, cores twice the spacing (float storage).
azimuth::vpm::particle_field<float> helical_wake(std::size_t n, double radius) {
  using azimuth::vec3;
  azimuth::vpm::particle_field<float> f;
  f.reserve(n);
  const int lines = 25 * harris::blades;
  const std::size_t per_line = std::max<std::size_t>(1, n / lines);
  for (int l = 0; l < lines && f.size() < n; ++l) {
    const int blade = l / 25;
    const double r = radius * (0.2 + 0.8 * (l % 25) / 24.0);
    for (std::size_t k = 0; k < per_line && f.size() < n; ++k) {
      const double psi = 2 * azimuth::pi * blade / harris::blades - 0.1 * double(k);
      const vec3 x(r * std::cos(psi), r * std::sin(psi), -0.05 * radius * 0.1 * double(k));
      const vec3 t(-std::sin(psi), std::cos(psi), -0.05);
      f.add(x, 1e-3 * t, 0.05 * radius);
    }
  }
  return f;
}

// Velocity at the 96 blade stations of the Harris rotor induced by a wake-sized field: the
// free wake's per-stage station evaluation (one SIMD call over all N_b x N_s stations).
void bm_vpm_stations(benchmark::State& st) {
  const std::size_t n = static_cast<std::size_t>(st.range(0));
  const auto field = helical_wake(n, harris::radius);
  std::vector<azimuth::vec3> pts, out(24 * harris::blades);
  for (int b = 0; b < harris::blades; ++b)
    for (int i = 0; i < 24; ++i) {
      const double r =
          harris::root_cutout + (i + 0.5) * (harris::radius - harris::root_cutout) / 24;
      const double psi = 2 * azimuth::pi * b / harris::blades;
      pts.emplace_back(r * std::cos(psi), r * std::sin(psi), 0.0);
    }
  azimuth::vpm::point_workspace<float, float> ws;
  for (auto _ : st) {
    azimuth::vpm::induced_velocity<azimuth::vpm::winckelmans_leonard, azimuth::vpm::simd_evaluator>(
        field, pts, out, ws);
    benchmark::DoNotOptimize(out.data());
  }
  st.counters["particles"] = double(field.size());
  st.counters["interactions_per_s"] = benchmark::Counter(
      double(field.size()) * double(pts.size()), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(bm_vpm_stations)
    ->Name("rotor_step/vpm/stations")
    ->Arg(1 << 14)
    ->Arg(1 << 16)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();

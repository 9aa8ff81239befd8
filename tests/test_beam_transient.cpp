// Beam transients: energy balance of an undamped free vibration (case E, the driver's code path),
// its period against the midpoint rule's exact dispersion, a suddenly loaded beam, a rotating
// blade with the support's work, a free rigid rotation past a full turn (rescaling in time),
// and the station-load interface against the model's own distributed load.
#include <catch2/catch.hpp>

#include "azimuth/io/beam_case.hpp"
#include "azimuth/io/csv.hpp"

using namespace azimuth;
using namespace azimuth::blade;

namespace {

const std::string cases = std::string(AZIMUTH_SOURCE_DIR "/examples/beam/cases/");

// max |KE + SE - W - E0| over a history.
double energy_drift(const std::vector<io::beam_sample>& h) {
  const double e0 = h.front().kinetic_energy + h.front().strain_energy - h.front().work;
  double d = 0;
  for (const auto& s : h)
    d = std::max(d, std::abs(s.kinetic_energy + s.strain_energy - s.work - e0));
  return d;
}

// Period from the upward zero crossings of x(t) - mean (linear interpolation).
double period(const std::vector<io::beam_sample>& h, double mean) {
  std::vector<double> up;
  for (std::size_t k = 1; k < h.size(); ++k) {
    const double a = h[k - 1].tip_displacement.z() - mean, b = h[k].tip_displacement.z() - mean;
    if (a < 0 && b >= 0) up.push_back(h[k - 1].t + (h[k].t - h[k - 1].t) * a / (a - b));
  }
  REQUIRE(up.size() >= 3);
  return (up.back() - up.front()) / (up.size() - 1);
}

}  // namespace

// [long]: the two longest cases (6 and 9 s under the sanitizers) are left out of the sanitizer
// build, where the suddenly loaded beam and the rotating blade run the same integrator.
TEST_CASE("E: undamped free vibration conserves energy (drift reported)", "[beam][long]") {
  const auto c = io::read_beam_case(cases + "e_free_vibration.toml");
  REQUIRE(c.released);
  REQUIRE(c.transient.rho_inf == 1.0);
  const auto beam = io::make_beam(c);
  const auto r = io::run_beam_case(c, beam);
  REQUIRE(r.history.size() == static_cast<std::size_t>(c.steps) + 1);
  const auto& h0 = r.history.front();
  REQUIRE(h0.work == 0);
  REQUIRE(h0.kinetic_energy < 1e-20);       // released from rest
  REQUIRE(h0.tip_displacement.z() > 0.15);  // a large deflection: lambda = 0.5
  double emax = 0;
  for (const auto& s : r.history) emax = std::max(emax, s.kinetic_energy + s.strain_energy);
  const double drift = energy_drift(r.history) / h0.strain_energy;
  // The kinetic and strain energies exchange fully (the free vibration is real).
  double kmax = 0;
  for (const auto& s : r.history) kmax = std::max(kmax, s.kinetic_energy);
  REQUIRE(kmax > 0.9 * h0.strain_energy);
  REQUIRE(drift < 2e-3);
  // The drift is the time discretization's: halving dt divides it by more than 2.5.
  auto c2 = c;
  c2.dt /= 2;
  c2.steps *= 2;
  const double drift2 = energy_drift(io::run_beam_case(c2, beam).history) / h0.strain_energy;
  WARN("free vibration (case E, 4 periods): relative energy drift "
       << drift << " at dt = " << c.dt << ", " << drift2 << " at dt / 2");
  REQUIRE(drift2 < drift / 2.5);
  // The transient CSV: the tip and the energies, one row per step, t = 0 first.
  const std::string path = "test_beam_transient_e.csv";
  io::write_beam_csv(c, beam, r, path);
  const auto t = io::read_csv(path);
  std::remove(path.c_str());
  REQUIRE(t.header == std::vector<std::string>{"t", "ux", "uy", "uz", "rx", "ry", "rz",
                                               "kinetic_energy", "strain_energy", "work"});
  REQUIRE(t.rows.size() == r.history.size());
  REQUIRE(t.number(0, "t") == 0);
  REQUIRE(t.number(t.rows.size() - 1, "t") == Approx(c.steps * c.dt));
  REQUIRE(t.number(0, "strain_energy") == Approx(h0.strain_energy).epsilon(1e-10));
}

TEST_CASE("Small free vibration: period of the midpoint rule's exact dispersion", "[beam]") {
  auto c = io::read_beam_case(cases + "e_free_vibration.toml");
  c.params.point_loads[0].force *= 1e-3;  // linear amplitude
  c.steps *= 5;                           // 20 periods: the higher modes average out
  const auto beam = io::make_beam(c);
  const auto r = io::run_beam_case(c, beam);
  // First bending frequency of this discretized beam (modal analysis) and of the continuum.
  auto s = beam.rest_state();
  auto ws = beam.make_workspace();
  beam.solve_static(s, ws, 0.0);
  const double w1 = beam_modes(beam, s, ws, 1)[0].frequency;
  REQUIRE(w1 == Approx(3.5160).epsilon(2e-3));
  // Implicit midpoint rule: tan(w_num dt / 2) = w dt / 2.
  const double wnum = 2 / c.dt * std::atan(w1 * c.dt / 2);
  const double tnum = period(r.history, 0.0);
  INFO("period " << tnum << ", midpoint-rule prediction " << 2 * pi / wnum << ", exact "
                 << 2 * pi / w1);
  REQUIRE(tnum == Approx(2 * pi / wnum).epsilon(5e-4));
  REQUIRE(energy_drift(r.history) < 1e-6 * r.history.front().strain_energy);
}

TEST_CASE("Suddenly loaded beam: the energy equals the work of the load", "[beam]") {
  auto c = io::read_beam_case(cases + "e_free_vibration.toml");
  c.released = false;  // at rest, the tip load applied at t = 0
  c.params.point_loads[0].force *= 0.02;
  const auto beam = io::make_beam(c);
  const auto r = io::run_beam_case(c, beam);
  double wmax = 0, mean = 0;
  for (const auto& s : r.history) {
    wmax = std::max(wmax, s.work);
    mean += s.tip_displacement.z() / r.history.size();
  }
  REQUIRE(r.history.front().strain_energy < 1e-20);
  REQUIRE(energy_drift(r.history) < 1e-4 * wmax);
  // Linear: the oscillation is about the static deflection P L^3 / (3 EI) (discrete value).
  const double p = c.params.point_loads[0].force.z(), h = 1.0 / 16;
  REQUIRE(mean == Approx(p / 3 - h * h * p / 12).epsilon(0.02));
}

TEST_CASE("Rotating blade: energy balance with the work of the rotating support", "[beam]") {
  auto c = io::read_beam_case(cases + "f_hingeless_blade.toml");
  c.analysis = io::beam_case::analysis_kind::transient;
  const double omega = c.params.omega.norm();
  c.dt = 2 * pi / omega / 72;
  c.steps = 144;  // two revolutions, from the steady state without loads; the lift is applied
  c.released = false;
  c.transient.rho_inf = 1.0;
  const auto beam = io::make_beam(c);
  const auto r = io::run_beam_case(c, beam);
  double se0 = r.history.front().strain_energy, dse = 0, wl = 0;
  for (const auto& s : r.history) {
    dse = std::max(dse, std::abs(s.strain_energy - se0));
    wl = std::max(wl, std::abs(s.work));
  }
  const double drift = energy_drift(r.history);
  INFO("energy drift " << drift << ", strain energy change " << dse << ", work " << wl
                       << ", kinetic energy " << r.history.front().kinetic_energy);
  REQUIRE(dse > 0.1);  // the lift flaps the blade up: the test sees real exchanges
  REQUIRE(wl > 10);    // and the hub drives it (Coriolis): the support's work counts
  REQUIRE(drift < 1e-2 * dse);
  // The balance error is the time discretization's, second order: 144 steps per revolution.
  c.dt /= 2;
  c.steps *= 2;
  const double drift2 = energy_drift(io::run_beam_case(c, beam).history);
  WARN("rotating blade (case F, 2 revolutions): energy balance error " << drift / dse
                                                                       << " of the strain energy "
                                                                          "change at 72 steps per "
                                                                          "revolution, "
                                                                       << drift2 / dse
                                                                       << " at 144");
  REQUIRE(drift2 < drift / 3.5);
}

TEST_CASE("Free rigid rotation past a full turn: parameters rescaled in time", "[beam][long]") {
  hodges_beam_params p;
  p.segments.resize(1);  // built in place: GCC 12 at -O1 warns falsely on copying the optional up
  p.segments[0].end = vec3(1, 0, 0);
  p.segments[0].elements = 8;
  p.sections = {beam_section::diagonal(1e6, 1e6, 1e6, 1, 1, 1, 1.0, vec3(2e-4, 1e-4, 1e-4))};
  const std::vector<vec3> axes{vec3(0, 0, 1)};
  p.root = end_condition::hinged(axes);
  const hodges_beam beam(p);
  const double w0 = 2.0;
  auto run = [&](double dt, int& flips, double& cmax, double& angle_err, double& drift) {
    auto s = beam.rest_state();
    for (int i = 0; i < beam.node_count(); ++i) {
      const int o = beam.system().node_offset(i);
      s.x.segment<3>(o + 6) = vec3(0, 0, w0).cross(beam.node_position(i));
      s.x.segment<3>(o + 9) = vec3(0, 0, w0);
    }
    auto ws = beam.make_workspace();
    beam.start_transient(s, ws, beam.drive(0.0));
    const double e0 = beam.kinetic_energy(s) + beam.strain_energy(s);
    transient_settings ts;
    ts.rho_inf = 1.0;
    flips = 0;
    cmax = angle_err = drift = 0;
    double prev_c = 0;
    const int tip = beam.node_count() - 1;
    for (int k = 1; k * dt <= 5.0 + 1e-12; ++k) {  // 10 rad, 1.6 turns
      beam.step(s, ws, dt, beam.drive(0.0), no_station_loads{}, ts);
      const double ct = beam.rotation_parameters(s, tip).norm();
      if (ct < prev_c - 1.0) ++flips;  // a jump down: the tip's parameters were rescaled
      prev_c = ct;
      for (int i = 0; i < beam.node_count(); ++i)
        cmax = std::max(cmax, beam.rotation_parameters(s, i).norm());
      const vec3 r = beam.displacement(s, tip) + beam.node_position(tip);
      angle_err = std::max(angle_err, std::abs(wrap_pi(std::atan2(r.y(), r.x()) - w0 * s.time)));
      REQUIRE(std::abs(r.norm() - 1) < 1e-4);  // the stretch under centrifugal tension is tiny
      drift = std::max(drift, std::abs(beam.kinetic_energy(s) + beam.strain_energy(s) - e0) / e0);
    }
  };
  int flips = 0;
  double cmax = 0, err = 0, drift = 0, err2 = 0, drift2 = 0;
  run(0.005, flips, cmax, err, drift);
  INFO("angle error " << err << ", energy drift " << drift << ", " << flips
                      << " rescalings of the tip");
  REQUIRE(flips >= 1);
  REQUIRE(cmax <= 5.0 + 1e-9);
  REQUIRE(err < 1e-3);
  REQUIRE(drift < 5e-3);
  // Both errors come from the time step (the stiff axial springs make the chords of the
  // midpoint rule cost strain energy): they fall with dt.
  run(0.0025, flips, cmax, err2, drift2);
  REQUIRE(err2 < err / 3);
  REQUIRE(drift2 < drift / 4);
}

TEST_CASE("Station loads reproduce the model's distributed load", "[beam]") {
  auto c = io::read_beam_case(cases + "e_free_vibration.toml");
  c.params.point_loads.clear();
  const vec3 q(0.1, 0.05, 0.3);
  auto with = c.params;
  with.distributed_loads.push_back({0.0, 0.0, q, vec3(0, 0.02, 0), false});
  const hodges_beam a(with), b(c.params);
  std::vector<load_station> st;
  for (int k = 0; k < 7; ++k) st.push_back({(k + 0.5) / 7.0, 1.0 / 7.0});  // strips cover [0, 1]
  auto loads = [&](double, std::span<const station_pose> poses, std::span<station_load> out) {
    REQUIRE(poses.size() == 7);
    for (auto& o : out) o = {q, vec3(0, 0.02, 0)};
  };
  auto sa = a.rest_state(), sb = b.rest_state();
  auto wa = a.make_workspace();
  auto wb = b.make_workspace(st);
  a.solve_static(sa, wa, 1.0);
  b.solve_static(sb, wb, 1.0, {}, loads);
  REQUIRE((sa.x - sb.x).cwiseAbs().maxCoeff() < 1e-12 * sa.x.cwiseAbs().maxCoeff());
  REQUIRE(a.displacement(sa, 16).norm() > 0.01);
  // Transient from rest with the loads on at t = 0.
  sa = a.rest_state();
  sb = b.rest_state();
  a.start_transient(sa, wa, a.drive(1.0));
  b.start_transient(sb, wb, b.drive(1.0), loads);
  for (int k = 0; k < 40; ++k) {
    a.step(sa, wa, 0.02, a.drive(1.0));
    b.step(sb, wb, 0.02, b.drive(1.0), loads);
  }
  REQUIRE((sa.x - sb.x).cwiseAbs().maxCoeff() < 1e-10 * sa.x.cwiseAbs().maxCoeff());
  REQUIRE(sa.work == Approx(sb.work).epsilon(1e-10));
  // The poses handed to the callable are the deformed line's.
  const auto pose = wb.poses()[6];
  const auto lp = b.at(sb, pose.s);
  REQUIRE(wb.poses().size() == 7);
  REQUIRE((pose.position - lp.position).norm() < 0.05);  // t + alpha_f dt, not t + dt
}

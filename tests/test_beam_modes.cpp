// Beam natural frequencies run through the driver's code path: C a rotating cantilever (flap 1-3,
// lag 1-2, lambda 0 to 12), D the rigid limit of a hinged blade; dense and Arnoldi agree.
#include <catch2/catch.hpp>

#include "azimuth/io/beam_case.hpp"
#include "azimuth/io/csv.hpp"
#include "beam_reference.hpp"

using namespace azimuth;
using namespace azimuth::blade;

namespace {

const std::string cases = std::string(AZIMUTH_SOURCE_DIR "/examples/beam/cases/");

enum class kind { flap, lag, other };

// Dominant motion of a mode: flap (z), lag (y) or other (axial, torsion).
kind classify(const beam_mode& m) {
  double ux = 0, uy = 0, uz = 0;
  for (const auto& u : m.displacement) {
    ux = std::max(ux, std::abs(u[0]));
    uy = std::max(uy, std::abs(u[1]));
    uz = std::max(uz, std::abs(u[2]));
  }
  if (uz > 10 * uy && uz > 10 * ux) return kind::flap;
  if (uy > 10 * uz && uy > 10 * ux) return kind::lag;
  return kind::other;
}

io::beam_case_result run(io::beam_case c, double omega_z) {
  c.params.omega = vec3(0, 0, omega_z);
  return io::run_beam_case(c, io::make_beam(c));
}

}  // namespace

TEST_CASE("C: rotating cantilever frequencies, flap 1-3 and lag 1-2, lambda 0 to 12, within 0.5%",
          "[beam]") {
  const auto c = io::read_beam_case(cases + "c_rotating_cantilever.toml");
  const auto ref = beam_reference::table("## C.");
  REQUIRE(ref.size() == 10);  // header + 9 rotation speeds
  REQUIRE(ref[0][1] == "flap 1");
  REQUIRE(ref[0][4] == "lag 1");
  double worst = 0;
  for (std::size_t k = 1; k < ref.size(); ++k) {
    const double lambda = beam_reference::number(ref[k][0]);
    // m = EI = L = 1 in the case: omega_bar = omega, lambda = Omega.
    const auto r = run(c, lambda);
    REQUIRE(r.modes.size() == 8);
    std::vector<double> flap, lag, all;
    for (const auto& m : r.modes) {
      REQUIRE(std::abs(m.damping_ratio) < 1e-8);  // conservative: no damping, no instability
      all.push_back(m.frequency);
      const kind kd = classify(m);
      REQUIRE(m.kind == mode_kind::elastic);
      // the energy-share label agrees with the displacement directions (flap z = axis 3)
      if (kd == kind::flap) REQUIRE(m.dominant == mode_direction::flap);
      if (kd == kind::lag) REQUIRE(m.dominant == mode_direction::lag);
      if (kd == kind::flap) flap.push_back(m.frequency);
      if (kd == kind::lag) lag.push_back(m.frequency);
    }
    auto check = [&](double got, const std::string& want_s, const std::string& what) {
      const double want = beam_reference::number(want_s);
      const double err = std::abs(got - want) / want;
      worst = std::max(worst, err);
      INFO("lambda " << lambda << " " << what << ": " << got << " vs " << want);
      REQUIRE(err < 0.005);
    };
    if (lambda == 0) {
      // Flap and lag coincide (equal stiffness): the modes come in pairs of any mix.
      std::sort(all.begin(), all.end());
      for (int q = 0; q < 3; ++q) {
        check(all[2 * q], ref[k][1 + q], "pair " + std::to_string(q + 1) + " (a)");
        check(all[2 * q + 1], ref[k][1 + q], "pair " + std::to_string(q + 1) + " (b)");
      }
      continue;
    }
    REQUIRE(flap.size() >= 3);
    REQUIRE(lag.size() >= 2);
    for (int q = 0; q < 3; ++q) check(flap[q], ref[k][1 + q], "flap " + std::to_string(q + 1));
    for (int q = 0; q < 2; ++q) check(lag[q], ref[k][4 + q], "lag " + std::to_string(q + 1));
  }
  WARN("rotating cantilever: largest relative error " << worst);
}

TEST_CASE("D: rigid limit of a hinged blade, flap sqrt(1 + 1.5 e), lag sqrt(1.5 e)", "[beam]") {
  const auto c = io::read_beam_case(cases + "d_hinged_rigid_limit.toml");
  const double omega = c.params.omega.z();
  const double len = (c.params.segments[0].end - c.params.origin).norm();
  for (double e : {0.1, 0.05, 0.2}) {
    auto ce = c;  // the shipped case is e = 0.1; move the hinge for the others
    ce.params.origin = vec3(e * len, 0, 0);
    ce.params.segments[0].end = vec3((1 + e) * len, 0, 0);
    const auto r = io::run_beam_case(ce, io::make_beam(ce));
    double flap = 0, lag = 0;
    for (const auto& m : r.modes) {
      if (classify(m) == kind::flap && flap == 0) flap = m.frequency / omega;
      if (classify(m) == kind::lag && lag == 0) lag = m.frequency / omega;
    }
    INFO("e = " << e << ": flap " << flap << ", lag " << lag << " per rev");
    REQUIRE(flap == Approx(std::sqrt(1 + 1.5 * e)).epsilon(1e-3));
    REQUIRE(lag == Approx(std::sqrt(1.5 * e)).epsilon(1e-3));
  }
  // Zero offset, flap hinge only, no rotary inertia: the flap mode is exactly 1 / rev whatever
  // the flexibility (a rigid rocking about the hinge, (I_zz - I_xx) / I_yy = 1 for a line of
  // mass; a section inertia would lower it by about i2 L / I_yy).
  auto c0 = c;
  c0.params.sections[0].mass.bottomRightCorner<3, 3>().setZero();
  c0.params.origin = vec3::Zero();
  c0.params.segments[0].end = vec3(len, 0, 0);
  const std::vector<vec3> axes{vec3(0, 1, 0)};
  c0.params.root = end_condition::hinged(axes);
  for (double ei : {1e4, 10.0}) {
    auto ci = c0;
    ci.params.sections[0].compliance(4, 4) = 1 / ei;
    const auto r = io::run_beam_case(ci, io::make_beam(ci));
    double flap = 0;
    for (const auto& m : r.modes)
      if (classify(m) == kind::flap && flap == 0) flap = m.frequency / omega;
    INFO("EI2 = " << ei << ": flap " << flap << " per rev");
    REQUIRE(flap == Approx(1.0).epsilon(1e-6));
  }
}

TEST_CASE("Modal: dense and Arnoldi eigensolvers agree", "[beam]") {
  auto c = io::read_beam_case(cases + "c_rotating_cantilever.toml");
  c.params.segments[0].elements = 16;
  const auto beam = io::make_beam(c);
  auto s = beam.rest_state();
  auto ws = beam.make_workspace();
  beam.solve_static(s, ws, 1.0);
  const auto a = beam_modes(beam, s, ws, 8, modal_method::dense);
  const auto b = beam_modes(beam, s, ws, 8, modal_method::arnoldi);
  REQUIRE(a.size() == 8);
  REQUIRE(b.size() == 8);
  for (int k = 0; k < 8; ++k) {
    REQUIRE(b[k].frequency == Approx(a[k].frequency).epsilon(1e-9));
    REQUIRE(classify(a[k]) == classify(b[k]));
  }
  // The CSV of a modal run: one row per mode, lowest first.
  c.modes = 5;
  const auto r = io::run_beam_case(c, beam);
  const std::string path = "test_beam_modes_c.csv";
  io::write_beam_csv(c, beam, r, path);
  const auto t = io::read_csv(path);
  std::remove(path.c_str());
  REQUIRE(t.header == std::vector<std::string>{"mode", "omega_rad_s", "frequency_hz",
                                               "damping_ratio", "kind", "dominant"});
  REQUIRE(t.rows.size() == 5);
  for (std::size_t k = 0; k < 5; ++k) {
    REQUIRE(t.text(k, "kind") == "elastic");
    if (classify(a[k]) == kind::flap) REQUIRE(t.text(k, "dominant") == "flap");
    if (classify(a[k]) == kind::lag) REQUIRE(t.text(k, "dominant") == "lag");
    REQUIRE(t.number(k, "omega_rad_s") == Approx(a[k].frequency).epsilon(1e-7));
    REQUIRE(t.number(k, "frequency_hz") == Approx(a[k].frequency / (2 * pi)).epsilon(1e-7));
    if (k > 0) REQUIRE(t.number(k, "omega_rad_s") >= t.number(k - 1, "omega_rad_s"));
  }
}

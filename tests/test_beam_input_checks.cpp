// Regression tests of issue 18 for the beam: absurd loads and stiffnesses, Newton judged on the
// residual, ranges of the transient and arc keys, rigid modes of a hinged blade at the axis,
// progress reports.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <string>

#include "azimuth/io/beam_case.hpp"
#include "azimuth/io/csv.hpp"

using namespace azimuth;
using namespace azimuth::blade;

namespace {

const std::string cases = std::string(AZIMUTH_SOURCE_DIR "/examples/beam/cases/");

// The elastica cantilever (L = EI = 1, EA = GA = 1e6, 8 elements) with `extra` TOML appended.
const std::string cantilever = R"(analysis = "static"
[[segment]]
kind = "line"
end = [1.0, 0.0, 0.0]
elements = 8
[section]
EA = 1.0e6
GA2 = 1.0e6
GA3 = 1.0e6
GJ = 1.0
EI2 = 1.0
EI3 = 1.0
mass_per_length = 1.0
inertia = [1.0e-4, 1.0e-4, 1.0e-4]
)";

void run(const std::string& text) {
  const auto c = io::parse_beam_case(text, "case.toml");
  const auto beam = io::make_beam(c);
  (void)io::run_beam_case(c, beam);
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  s.replace(s.find(from), from.size(), to);
  return s;
}

}  // namespace

TEST_CASE("Beam: absurd loads are divergence errors naming the load factor, never zeros",
          "[beam]") {
  // Before: the overflowing increment was scaled to zero, "converged", all displacements 0.
  const std::string tip_load = "[[load]]\nat = \"tip\"\nforce = [0.0, 0.0, 1e300]\n";
  REQUIRE_THROWS_AS(run(cantilever + tip_load), divergence_error);
  REQUIRE_THROWS_WITH(
      run(cantilever + tip_load),
      Catch::Contains("case.toml: static solve at load factor 1") && Catch::Contains("Try"));
  const std::string factor =
      "[[load]]\nat = \"tip\"\nforce = [0.0, 0.0, 1.0]\n[static]\nload_factors = [1e300]\n";
  REQUIRE_THROWS_WITH(run(cantilever + factor), Catch::Contains("load factor 1e+300"));
  // the same load in a modal analysis: its steady state says so
  REQUIRE_THROWS_WITH(run(replaced(cantilever, "\"static\"", "\"modal\"") + tip_load),
                      Catch::Contains("steady state of the modal analysis"));
}

TEST_CASE("Beam: a section whose stiffnesses span beyond double precision is refused", "[beam]") {
  // EI2 = 1e-300 printed zeros; EI2 = 1e-20 "converged" to a folded beam whose tip sat at 0.875
  // of its length. Both are now errors at the key's line.
  for (const char* ei : {"1e-300", "1e-20"}) {
    INFO(ei);
    try {
      run(replaced(cantilever, "EI2 = 1.0", std::string("EI2 = ") + ei) +
          "[[load]]\nat = \"tip\"\nforce = [0.0, 0.0, 1.0]\n");
      FAIL("no error");
    } catch (const file_error& e) {
      INFO(e.what());
      CHECK(e.line() == 11);
      CHECK_THAT(e.what(), Catch::Contains("section.EI2") && Catch::Contains("span more than"));
    }
  }
  // a slender but resolvable section (EA L^2 / GJ = 1e12, the linear test's) is fine
  CHECK_NOTHROW(io::make_beam(
      io::parse_beam_case(replaced(cantilever, "EA = 1.0e6", "EA = 1.0e12"), "case.toml")));
}

TEST_CASE("Beam: Newton stops on the residual, not on a small increment", "[beam]") {
  // A stalled iteration: every increment limited to a rotation change of 1e-12 per iterate, so
  // that the first one is already below the step tolerance (1e-9). Before, Newton "converged"
  // there, the elastica at lambda = 2 left undeflected; now the equations must hold: the solve
  // fails with a divergence_error and the state keeps its last converged factor.
  auto c = io::read_beam_case(cases + "a_elastica.toml");
  const auto beam = io::make_beam(c);
  auto s = beam.rest_state();
  auto ws = beam.make_workspace();
  newton_settings ns;
  ns.max_rotation_step = 1e-12;
  ns.max_iterations = 5;
  ns.max_bisections = 1;
  REQUIRE_THROWS_AS(beam.solve_static(s, ws, 2.0, ns), divergence_error);
  CHECK(s.load_factor == 0);
  // with the normal step limit it converges to the elastica (beam_benchmarks.md A, lambda = 2:
  // tip deflection 0.49346, shortening 0.16064)
  beam.solve_static(s, ws, 2.0);
  const vec3 u = beam.displacement(s, beam.node_count() - 1);
  CHECK(u.z() == Approx(0.49346).epsilon(2e-3));
  CHECK(-u.x() == Approx(0.16064).epsilon(2e-3));
  // the residual test follows a loosened step tolerance (the elastic blade in a free wake uses
  // 1e-5), and a converged loose solve is still near the solution
  auto s2 = beam.rest_state();
  newton_settings loose;
  loose.tolerance = 1e-5;
  beam.solve_static(s2, ws, 2.0, loose);
  CHECK(beam.displacement(s2, beam.node_count() - 1).z() == Approx(u.z()).epsilon(1e-4));
}

TEST_CASE("Beam: transient and arc ranges are checked at the input with the real reason",
          "[beam]") {
  const std::string transient = replaced(cantilever, "\"static\"", "\"transient\"");
  auto error_of = [](const std::string& text) {
    try {
      run(text);
    } catch (const file_error& e) {
      return e;
    }
    FAIL("no file_error");
    return file_error("", 0, "");
  };
  // steps beyond the counter said "must be >= 1"
  auto e = error_of(transient + "[transient]\ndt = 0.01\nsteps = 200000000\n");
  CHECK(e.line() == 17);
  CHECK_THAT(e.what(), Catch::Contains("transient.steps") &&
                           Catch::Contains("at most 100000000, got 200000000"));
  e = error_of(transient + "[transient]\ndt = 0.01\nsteps = 0\n");
  CHECK_THAT(e.what(), Catch::Contains("transient.steps: must be >= 1, got 0"));
  // dt = 1e300 said "singular tangent ... under-constrained"
  e = error_of(transient + "[transient]\ndt = 1e300\nsteps = 2\n");
  CHECK(e.line() == 16);
  CHECK_THAT(e.what(), Catch::Contains("transient.dt") && Catch::Contains("time scale"));
  // an arc of 1e6 deg was accepted
  e = error_of(cantilever +
               "[[segment]]\nkind = \"arc\"\nelements = 4\ntangent = [1.0, 0.0, 0.0]\n"
               "center = [1.0, 1.0, 0.0]\nangle_deg = 1e6\n");
  CHECK(e.line() == 20);
  CHECK_THAT(e.what(),
             Catch::Contains("segment[1].angle_deg") && Catch::Contains("must be in (0, 360] deg"));
  CHECK_NOTHROW(io::make_beam(io::parse_beam_case(
      cantilever + "[[segment]]\nkind = \"arc\"\nelements = 16\ntangent = [1.0, 0.0, 0.0]\n"
                   "center = [1.0, 1.0, 0.0]\nangle_deg = 360.0\n",
      "case.toml")));
  // a step that fails names the step and what to try
  REQUIRE_THROWS_WITH(
      run(transient +
          "[[load]]\nat = \"tip\"\nforce = [0.0, 0.0, 5.0]\n[transient]\ndt = 0.05\nsteps = 3\n"
          "[solver]\nmax_iterations = 1\n"),
      Catch::Contains("transient step 1 of 3") && Catch::Contains("Try a smaller dt"));
}

TEST_CASE("Beam modes: a blade hinged in flap and lag at the rotation axis", "[beam]") {
  // Case D with zero offset: the lag mode is a free rigid rotation about the axis (frequency
  // exactly 0), the flap mode is 1 / rev (sqrt(1 + 1.5 e) at e = 0). Before: K singular to
  // round-off was factorized at zero shift, and four real "modes" of frequency 0 came out.
  auto c = io::read_beam_case(cases + "d_hinged_rigid_limit.toml");
  c.params.origin = vec3::Zero();
  c.params.segments[0].end = vec3(1, 0, 0);
  c.params.segments[0].elements = 16;
  const auto r = io::run_beam_case(c, io::make_beam(c));
  REQUIRE(r.modes.size() == 1 + static_cast<std::size_t>(c.modes));
  CHECK(r.modes[0].kind == mode_kind::rigid);
  CHECK(r.modes[0].frequency == 0.0);
  CHECK(r.modes[0].dominant == mode_direction::lag);
  CHECK(r.modes[0].energy_share[1] > 0.99);
  CHECK(r.modes[1].kind == mode_kind::elastic);
  CHECK(r.modes[1].dominant == mode_direction::flap);
  CHECK(r.modes[1].frequency == Approx(1.0).epsilon(1e-4));  // Omega = 1
  for (std::size_t k = 1; k < r.modes.size(); ++k) {
    CHECK(r.modes[k].kind == mode_kind::elastic);
    CHECK(std::abs(r.modes[k].damping_ratio) < 1e-6);
    if (k > 1) CHECK(r.modes[k].frequency > 100.0);  // the elastic bending modes
  }
  // the CSV says which is which
  const std::string path = "test_beam_input_checks_modes.csv";
  io::write_beam_csv(c, io::make_beam(c), r, path);
  const auto t = io::read_csv(path);
  std::remove(path.c_str());
  CHECK(t.text(0, "kind") == "rigid");
  CHECK(t.text(0, "dominant") == "lag");
  CHECK(t.number(0, "omega_rad_s") == 0.0);
  CHECK(t.text(1, "kind") == "elastic");
  CHECK(t.text(1, "dominant") == "flap");
  // with the 10 % offset (case D as shipped) nothing is rigid and lag, flap come first
  const auto d = io::read_beam_case(cases + "d_hinged_rigid_limit.toml");
  const auto rd = io::run_beam_case(d, io::make_beam(d));
  CHECK(rd.modes[0].kind == mode_kind::elastic);
  CHECK(rd.modes[0].dominant == mode_direction::lag);
  CHECK(rd.modes[1].dominant == mode_direction::flap);
}

TEST_CASE("Beam: transient progress reports", "[beam]") {
  io::beam_progress p{250, 1000, 0.025, 2.0};
  CHECK(io::format_progress(p) == "step 250 / 1000 (25.0 %), t = 0.025 s, 8 ms per step, ETA 6 s");
  p = {1, 100000000, 1e-4, 0.5};
  CHECK_THAT(io::format_progress(p),
             Catch::EndsWith("ETA 1.4e+04 h") || Catch::Contains("ETA 13888.9 h"));
  // the printer: silent before `first_after`, then every `interval`, and at the last step
  std::FILE* f = std::tmpfile();
  REQUIRE(f);
  io::beam_progress_printer printer(1.0, 2.0, f);
  for (long k = 1; k <= 50; ++k) printer({k, 50, 0.01 * k, 0.1 * k});
  std::rewind(f);
  int lines = 0;
  for (int ch; (ch = std::fgetc(f)) != EOF;) lines += ch == '\n';
  std::fclose(f);
  // at elapsed 2.0, 3.0, 4.0 (+ round-off) and the last step at 5.0
  CHECK(lines >= 3);
  CHECK(lines <= 5);
  // the runner calls it after every step
  auto c = io::read_beam_case(cases + "e_free_vibration.toml");
  c.steps = 7;
  long calls = 0, last = 0;
  (void)io::run_beam_case(c, io::make_beam(c), [&](const io::beam_progress& q) {
    ++calls;
    last = q.step;
    CHECK(q.steps == 7);
    CHECK(q.elapsed >= 0);
  });
  CHECK(calls == 7);
  CHECK(last == 7);
}

// Rotor case files: every key lands in the right member with the right unit; every kind of
// mistake gives one error naming the file, the line and the key; --set overrides.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <unistd.h>

#include "azimuth/airfoil/cld.hpp"
#include "azimuth/io/rotor_case_reader.hpp"

using namespace azimuth;
namespace fs = std::filesystem;

namespace {

// A scratch directory per test run for case files written by the tests.
fs::path scratch() {
  static const fs::path dir = [] {
    const fs::path d =
        fs::temp_directory_path() / ("azimuth_case_reader_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p) << text;
  return p;
}

// A valid case; line numbers below refer to this text (line 1 is the title).
const std::string base = R"(title = "base"
[rotor]
blades = 3
radius = 2.0
root_cutout = 0.2
chord = [[0.2, 0.12], [2.0, 0.08]]
twist_deg = [[0.2, 4.0], [2.0, -8.0]]
airfoil = "thin"
lift_slope = 5.9
cd0 = 0.009
stations = 16
[hub]
flap_hinge_offset = 0.05
lag_hinge_offset = 0.08
flap = "free"
lag = "locked"
flap_spring = 120.0
lag_damper = 3.0
precone_deg = 2.5
[mass]
mass_per_length = 1.5
mass_start = 0.2
[operating]
rpm = 600
density = 1.1
speed_of_sound = 330.0
advance_ratio = 0.1
shaft_tilt_deg = -2.0
gravity = 9.8
[controls]
collective_deg = 7.0
cyclic_cos_deg = 0.5
cyclic_sin_deg = -1.0
[trim]
target = "thrust_and_flapping"
ct_over_sigma = 0.07
a1_deg = 0.25
[wake]
model = "pitt_peters"
tip_loss = true
relaxation_revs = 0.3
[numerics]
steps_per_revolution = 48
max_revolutions = 30
)";

// Replaces the first occurrence of `from` in base.
std::string edit(const std::string& from, const std::string& to) {
  std::string s = base;
  const auto at = s.find(from);
  REQUIRE(at != std::string::npos);
  s.replace(at, from.size(), to);
  return s;
}

struct caught {
  std::string what;
  std::size_t line = 0;
  std::string file;
  bool file_error = false, parameter_error = false;
};

caught error_of(const std::function<void()>& f) {
  caught c;
  try {
    f();
    c.what = "(no error)";
  } catch (const azimuth::file_error& e) {
    c.what = e.what();
    c.line = e.line();
    c.file = e.file();
    c.file_error = true;
  } catch (const azimuth::parameter_error& e) {
    c.what = e.what();
    c.parameter_error = true;
  }
  return c;
}

caught read_error(const std::string& name, const std::string& text,
                  const io::rotor_case_options& opt = {}) {
  const fs::path p = write(name, text);
  return error_of([&] { (void)io::read_rotor_case(p, opt); });
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("a case file fills every member with SI units and radians", "[case]") {
  const auto c = io::read_rotor_case(write("base.toml", base));
  CHECK(c.title == "base");
  CHECK(c.blades == 3);
  const auto& p = c.blade.planform();
  CHECK(p.radius == 2.0);
  CHECK(p.root_cutout == 0.2);
  CHECK(p.chord(1.1) == Approx(0.10));
  CHECK(p.twist(2.0) == Approx(deg_to_rad(-8.0)));
  CHECK(p.stations == 16);
  REQUIRE(c.airfoil.size() == 1);
  const auto* thin = c.airfoil.section(0).thin();
  REQUIRE(thin);
  CHECK(thin->lift_slope == 5.9);
  CHECK(thin->cd0 == 0.009);
  CHECK(c.blade.rigid()->hub.flap_hinge_offset == 0.05);
  CHECK(c.blade.rigid()->hub.lag_hinge_offset == 0.08);
  CHECK_FALSE(c.blade.rigid()->flap.locked);
  CHECK(c.blade.rigid()->lag.locked);
  CHECK(c.blade.rigid()->flap.spring == 120.0);
  CHECK(c.blade.rigid()->lag.damper == 3.0);
  CHECK(c.blade.rigid()->flap.preset == Approx(deg_to_rad(2.5)));
  CHECK(c.control.omega == Approx(600 * 2 * pi / 60));
  CHECK(c.flight.density == 1.1);
  CHECK(c.flight.shaft_tilt == Approx(deg_to_rad(-2.0)));
  // advance ratio in the shaft plane: mu = V cos(alpha_s) / (Omega R)
  CHECK(c.flight.advance_ratio(c.control.omega, 2.0) == Approx(0.1));
  CHECK(c.flight.gravity == 9.8);
  CHECK(c.control.collective == Approx(deg_to_rad(7.0)));
  CHECK(c.control.a1_cyclic == Approx(deg_to_rad(0.5)));
  CHECK(c.control.b1_cyclic == Approx(deg_to_rad(-1.0)));
  CHECK(c.trim.target == trim_target::thrust_and_flapping);
  CHECK(c.trim.ct_over_sigma == Approx(0.07));
  CHECK(c.trim.a1 == Approx(deg_to_rad(0.25)));
  CHECK(c.wake.kind == wake_kind::pitt_peters);
  CHECK(c.wake.frozen.tip_loss);
  CHECK(c.wake.frozen.relaxation_revs == 0.3);
  CHECK(c.wake.frozen.root_cutout == Approx(0.1));
  CHECK(c.settings.steps_per_revolution == 48);
  CHECK(c.trim.periodic.max_revolutions == 30);
  CHECK(c.trim.periodic.min_revolutions == 3);
  CHECK(c.notes.empty());
}

TEST_CASE("the example case of the issue reads, key for key", "[case]") {
  const auto c = io::read_rotor_case(fs::path(AZIMUTH_TEST_DIR) / "data/cases/issue_example.toml",
                                     {{}, {AZIMUTH_DATA_DIR}});
  CHECK(c.blades == 4);
  CHECK(c.blade.rigid()->lag.damper == 0.54);
  CHECK(c.flight.gravity == 9.81);
  CHECK(c.control.b1_cyclic == Approx(deg_to_rad(-0.73)));
  CHECK(c.trim.target == trim_target::none);
  CHECK(c.wake.kind == wake_kind::drees);
  CHECK(c.trim.periodic.max_revolutions == 80);
  REQUIRE(c.notes.size() == 1);
  CHECK(contains(c.notes[0], "issue_example.toml:11: rotor.lift_slope: applies to \"thin\""));
}

TEST_CASE("a malformed case gives one error naming the file, the line and the key", "[case]") {
  SECTION("unknown key") {
    const auto e = read_error("unknown.toml", edit("radius = 2.0", "radiuss = 2.0"));
    CHECK(e.file_error);
    CHECK(e.line == 4);
    CHECK(contains(e.what,
                   "unknown.toml:4: rotor.radiuss: unknown key in [rotor] (did you mean "
                   "radius?)"));
  }
  SECTION("unknown key next to the right ones") {
    const auto e = read_error("unknown2.toml", edit("stations = 16", "stations = 16\nstation = 3"));
    CHECK(e.line == 12);
    CHECK(contains(e.what, "unknown2.toml:12: rotor.station: unknown key in [rotor]"));
    CHECK(contains(e.what, "stations"));  // the known keys are listed
  }
  SECTION("unknown table") {
    const auto e = read_error("table.toml", base + "[rotr]\nblades = 2\n");
    CHECK(contains(e.what, "table.toml:"));
    CHECK(contains(e.what, "rotr: unknown key"));
  }
  SECTION("wrong type") {
    const auto e = read_error("type.toml", edit("radius = 2.0", "radius = \"large\""));
    CHECK(e.line == 4);
    CHECK(contains(e.what, "type.toml:4: rotor.radius: expected a number, found a string"));
  }
  SECTION("wrong type in an array") {
    const auto e = read_error("type2.toml", edit("[2.0, 0.08]]", "[2.0, \"x\"]]"));
    CHECK(e.line == 6);
    CHECK(contains(e.what, "rotor.chord[1]: expected a number"));
  }
  SECTION("integer expected") {
    const auto e = read_error("int.toml", edit("blades = 3", "blades = 3.5"));
    CHECK(contains(e.what, "int.toml:3: rotor.blades: expected an integer"));
  }
  SECTION("missing table") {
    std::string s = base;
    s.erase(s.find("[controls]"), s.find("[trim]") - s.find("[controls]"));
    const auto e = read_error("missing.toml", s);
    CHECK(e.file_error);
    CHECK(contains(e.what, "missing.toml:"));
    CHECK(contains(e.what, "controls: missing table [controls] (required)"));
  }
  SECTION("missing key") {
    const auto e = read_error("key.toml", edit("collective_deg = 7.0\n", ""));
    CHECK(contains(e.what, "controls.collective_deg: missing (required)"));
  }
  SECTION("a file that does not exist") {
    const auto e = read_error("nofile.toml", edit("airfoil = \"thin\"", "airfoil = \"none.cld\""));
    CHECK(e.line == 8);
    CHECK(contains(e.what, "nofile.toml:8: rotor.airfoil: airfoil file 'none.cld' not found"));
  }
  SECTION("a table that cannot be read") {
    write("broken.cld", "CL CD CM\nNPSPAN NPANGL\n2 x\n");
    const auto e = read_error(
        "broken.toml",
        edit("airfoil = \"thin\"\nlift_slope = 5.9\ncd0 = 0.009", "airfoil = \"broken.cld\""));
    CHECK(e.line == 8);
    CHECK(contains(e.what, "broken.toml:8: rotor.airfoil: cannot read airfoil file"));
    CHECK(contains(e.what, "broken.cld:3:"));  // and where in the table file
  }
  SECTION("an airfoil file of an unknown type") {
    write("foil.dat", "0 0\n");
    const auto e = read_error("ext.toml", edit("airfoil = \"thin\"\nlift_slope = 5.9\ncd0 = 0.009",
                                               "airfoil = \"foil.dat\""));
    CHECK(contains(e.what, "rotor.airfoil: unknown airfoil file type '.dat'"));
  }
  SECTION("thin-airfoil keys without a thin airfoil are noted, not an error") {
    const fs::path p = write("thin.toml", edit("airfoil = \"thin\"", "airfoil = \"23573.cld\""));
    const auto c = io::read_rotor_case(p, {{}, {AZIMUTH_DATA_DIR}});
    REQUIRE(c.notes.size() == 2);
    CHECK(contains(c.notes[0], "thin.toml:9: rotor.lift_slope: applies to \"thin\" airfoils only"));
    CHECK(contains(c.notes[1], "thin.toml:10: rotor.cd0:"));
    CHECK(c.airfoil.section(0).tabulated());
  }
  SECTION("bad values") {
    auto e = read_error("neg.toml", edit("radius = 2.0", "radius = -2.0"));
    CHECK(contains(e.what, "neg.toml:4: rotor.radius: must be > 0, got -2"));
    e = read_error("cut.toml", edit("root_cutout = 0.2", "root_cutout = 2.5"));
    CHECK(e.line == 5);
    CHECK(contains(e.what, "cut.toml:5: rotor.root_cutout: root cut-out 2.5 m must be smaller"));
    e = read_error("hinge.toml", edit("lag_hinge_offset = 0.08", "lag_hinge_offset = 0.01"));
    CHECK(e.line == 14);
    CHECK(contains(e.what,
                   "hinge.toml:14: hub.lag_hinge_offset: the lag hinge must be at or "
                   "outboard of the flap hinge"));
    e = read_error("chord.toml", edit("[2.0, 0.08]]", "[2.0, -0.08]]"));
    CHECK(contains(e.what, "chord.toml:6: rotor.chord: chord must be > 0"));
    e = read_error("order.toml", edit("[[0.2, 0.12], [2.0, 0.08]]", "[[2.0, 0.12], [0.2, 0.08]]"));
    CHECK(contains(e.what, "order.toml:6: rotor.chord[1]: radii must be strictly increasing"));
    e = read_error("choice.toml", edit("lag = \"locked\"", "lag = \"stiff\""));
    CHECK(contains(e.what,
                   "choice.toml:16: hub.lag: unknown value 'stiff', expected one of: "
                   "free, locked"));
    e = read_error("wake.toml", edit("model = \"pitt_peters\"", "model = \"free\""));
    CHECK(contains(e.what, "wake.model: unknown value 'free', expected one of: uniform, drees"));
    e = read_error("vpmkey.toml", edit("model = \"pitt_peters\"", "model = \"vpm\""));
    CHECK(contains(e.what, "vpmkey.toml:40: wake.tip_loss: unknown key in [wake]"));  // not vpm's
    e = read_error("overlap.toml",
                   edit("model = \"pitt_peters\"\ntip_loss = true\nrelaxation_revs = 0.3",
                        "model = \"vpm\"\noverlap = 0.5"));
    CHECK(contains(e.what, "overlap.toml:40: wake.overlap: must be >= 1"));
    e = read_error("trim.toml", edit("ct_over_sigma = 0.07", "ct = 0.005\nct_over_sigma = 0.07"));
    CHECK(contains(e.what, "trim.ct: give ct_over_sigma or ct, not both"));
    e = read_error("trim2.toml", edit("ct_over_sigma = 0.07\n", ""));
    CHECK(contains(e.what, "trim.ct_over_sigma: missing: target 'thrust_and_flapping' needs"));
    e = read_error("omega.toml", edit("rpm = 600", "rpm = 600\nomega = 62.8"));
    CHECK(contains(e.what, "operating.rpm: give omega or rpm, not both"));
    e = read_error("spr.toml", edit("steps_per_revolution = 48", "steps_per_revolution = 4"));
    CHECK(contains(e.what, "numerics.steps_per_revolution: must be in [8, 100000], got 4"));
    e = read_error("minrev.toml", edit("max_revolutions = 30",
                                       "max_revolutions = 30\n"
                                       "min_revolutions = 40"));
    CHECK(contains(e.what,
                   "minrev.toml:45: numerics.min_revolutions: must not exceed "
                   "max_revolutions (30)"));
    e = read_error("frozen.toml", edit("relaxation_revs = 0.3", "loss_floor = 0.0"));
    CHECK(contains(e.what, "wake.loss_floor: must be in (0, 1]"));
  }
  SECTION("a TOML syntax error") {
    const auto e = read_error("syntax.toml", edit("blades = 3", "blades = = 3"));
    CHECK(e.file_error);
    CHECK(e.line == 3);
    CHECK(contains(e.what, "syntax.toml:3: TOML syntax error"));
  }
  SECTION("a case file that does not exist") {
    const auto e = error_of([] { (void)io::read_rotor_case(scratch() / "absent.toml"); });
    CHECK(e.file_error);
    CHECK(e.line == 0);
    CHECK(contains(e.what, "absent.toml"));
  }
}

TEST_CASE("a table header that cannot start a key is an error, not toml++'s assertion", "[case]") {
  // found by fuzz/rotor_case.cpp: toml++ 3.3 asserts (undefined behaviour with NDEBUG) on these
  for (const std::string header : {"[\r", "[\n", "[ =", "[[[", "[#", "[.", "[[\t\r"}) {
    INFO("header " << header);
    const auto e = read_error("header.toml", base + header + "\nx = 1\n");
    CHECK(e.file_error);
    const auto line = std::size_t(std::count(base.begin(), base.end(), '\n')) + 1;
    CHECK(e.line == line);  // the header's line: the first after base
    CHECK(contains(e.what, "header.toml:" + std::to_string(line) +
                               ": TOML syntax error: a table header must start"));
  }
  // the same characters where TOML allows them: inside arrays, strings and comments
  const std::string fine = edit("chord = [[0.2, 0.12], [2.0, 0.08]]",
                                "chord = [\n  [\n 0.2, 0.12],\n[ 2.0, 0.08]\n]  # [=\n") +
                           "# [[[\n";
  CHECK(io::read_rotor_case(write("fine.toml", fine)).blade.planform().chord(1.0) ==
        Approx(0.12 + (0.08 - 0.12) * (1.0 - 0.2) / 1.8));
  const std::string in_string = edit("title = \"base\"", "title = \"\"\"\n[=\n[[[\"\"\"");
  CHECK(io::read_rotor_case(write("string.toml", in_string)).title == "[=\n[[[");
  // and in an override
  io::rotor_case_options o;
  o.overrides = {"rotor.cd0=1\n[="};
  CHECK_THROWS_AS(io::read_rotor_case(write("o.toml", base), o), azimuth::parameter_error);
}

TEST_CASE("--set overrides any key with a TOML value and names itself in errors", "[case]") {
  const fs::path p = write("set.toml", base);
  io::rotor_case_options o;
  o.overrides = {"controls.collective_deg=9", "operating.advance_ratio=0.12",
                 "wake.model=drees",  // a bare word: the shell ate the quotes
                 "rotor.chord=0.1",           "trim.target=\"thrust\"",
                 "hub.lag=\"free\"",          "numerics.small_angle_aerodynamics=true"};
  const auto c = io::read_rotor_case(p, o);
  CHECK(c.control.collective == Approx(deg_to_rad(9.0)));
  CHECK(c.flight.advance_ratio(c.control.omega, 2.0) == Approx(0.12));
  CHECK(c.wake.kind == wake_kind::drees);
  CHECK(c.blade.planform().chord(1.0) == 0.1);
  CHECK(c.trim.target == trim_target::thrust);
  CHECK_FALSE(c.blade.rigid()->lag.locked);
  CHECK(c.settings.aero.small_angle);

  auto with = [&](std::vector<std::string> sets) {
    io::rotor_case_options oo;
    oo.overrides = std::move(sets);
    return error_of([&] { (void)io::read_rotor_case(p, oo); });
  };
  auto e = with({"controls.collective_deg=high"});
  CHECK(e.parameter_error);
  CHECK(contains(e.what, "--set controls.collective_deg=high"));
  CHECK(contains(e.what, "controls.collective_deg: expected a number, found a string"));
  e = with({"rotor.radiuss=1"});
  CHECK(contains(e.what, "--set rotor.radiuss=1"));
  CHECK(contains(e.what, "unknown key"));
  e = with({"collective"});
  CHECK(contains(e.what, "--set collective"));
  CHECK(contains(e.what, "expected KEY=VALUE"));
  e = with({"rotor.radius.x=1"});
  CHECK(contains(e.what, "'rotor.radius' is a floating-point number, not a table"));
  e = with({"rotor.radius=[1, "});
  CHECK(contains(e.what, "the value is not a TOML value"));
  e = with({"operating.advance_ratio=-0.1"});
  CHECK(contains(e.what, "--set operating.advance_ratio=-0.1"));
  CHECK(contains(e.what, "must be >= 0"));
  // an override of a table that the file lacks creates it
  std::string no_trim = base;
  no_trim.erase(no_trim.find("[trim]"), no_trim.find("[wake]") - no_trim.find("[trim]"));
  io::rotor_case_options t;
  t.overrides = {"trim.target=thrust", "trim.ct=0.004"};
  const auto d = io::read_rotor_case(write("notrim.toml", no_trim), t);
  CHECK(d.trim.target == trim_target::thrust);
  CHECK(d.trim.ct == Approx(0.004));
  // a file name given bare (it starts with a digit: not a TOML value) is a string
  io::rotor_case_options f;
  f.data_dirs = {AZIMUTH_DATA_DIR};
  e = with({"rotor.airfoil=23573.cld"});
  CHECK(contains(e.what, "--set rotor.airfoil=23573.cld"));  // not found: no data directory
  CHECK(contains(e.what, "airfoil file '23573.cld' not found"));
  std::string tabled = base;
  tabled.erase(tabled.find("lift_slope = 5.9\ncd0 = 0.009\n"), 28);
  f.overrides = {"rotor.airfoil=23573.cld"};
  const auto g = io::read_rotor_case(write("tabled.toml", tabled), f);
  CHECK(g.airfoil.section(0).tabulated());
}

TEST_CASE("airfoils along the span, found next to the case file or in the data directory",
          "[case]") {
  fs::copy_file(fs::path(AZIMUTH_DATA_DIR) / "23573.cld", scratch() / "local.cld",
                fs::copy_options::overwrite_existing);
  const std::string text = edit("airfoil = \"thin\"",
                                "airfoil = [[0.0, \"thin\"], [1.0, \"local.cld\"], "
                                "[1.6, \"23573.cld\"]]");
  const auto c = io::read_rotor_case(write("radial.toml", text), {{}, {AZIMUTH_DATA_DIR}});
  REQUIRE(c.airfoil.size() == 3);
  CHECK(c.airfoil.section(0).thin());
  CHECK(c.airfoil.section(1).tabulated());
  CHECK(c.airfoil.section(2).tabulated());
  CHECK(c.airfoil.index(0.5) == 0);
  CHECK(c.airfoil.index(1.0) == 1);
  CHECK(c.airfoil.index(1.99) == 2);
  // the thin section's lift slope, the table's own CL at 4 deg
  const double a = deg_to_rad(4.0);
  CHECK(c.airfoil.coefficients(a, 0.3, 0.5).cl == Approx(5.9 * a));
  const airfoil::table t(airfoil::read_cld(fs::path(AZIMUTH_DATA_DIR) / "23573.cld"));
  CHECK(c.airfoil.coefficients(a, 0.3, 1.8).cl == Approx(t.coefficients(a, 0.3).cl));

  // the first section must cover the root cut-out
  const auto e = read_error(
      "gap.toml", edit("airfoil = \"thin\"", "airfoil = [[0.5, \"thin\"], [1.0, \"thin\"]]"));
  CHECK(contains(e.what,
                 "rotor.airfoil[0]: the first section must start at or inboard of the "
                 "root cut-out"));
}

TEST_CASE("the free vortex particle wake's keys", "[case]") {
  const auto c = io::read_rotor_case(
      write("vpm.toml", edit("model = \"pitt_peters\"\ntip_loss = true\nrelaxation_revs = 0.3",
                             "model = \"vpm\"\noverlap = 2.5\nparticles_per_step = 3\n"
                             "removal_radii = 4.0\nrelaxation = 0.3\nprecision = \"double\"\n"
                             "coupling_iterations = 40\ncoupling_relaxation = 0.4")));
  CHECK(c.wake.kind == wake_kind::vpm);
  CHECK(c.wake.particles.overlap == 2.5);
  CHECK(c.wake.particles.particles_per_step == 3);
  CHECK(c.wake.particles.removal_distance == Approx(4.0 * 2.0));
  CHECK(c.wake.particles.dynamics.relaxation == 0.3);
  CHECK(c.wake.double_precision);
  CHECK(c.settings.coupling.iterations == 40);
  CHECK(c.settings.coupling.relaxation == 0.4);
  CHECK_FALSE(info(c.wake.kind).frozen);
}

TEST_CASE("a locked (hingeless) rotor needs no [mass] table", "[case]") {
  std::string s = edit("flap = \"free\"", "flap = \"locked\"");
  s.erase(s.find("[mass]"), s.find("[operating]") - s.find("[mass]"));
  const auto c = io::read_rotor_case(write("locked.toml", s));
  CHECK(c.blade.rigid()->flap.locked);
  CHECK(c.blade.rigid()->lag.locked);
  // a free hinge needs the mass
  std::string f = base;
  f.erase(f.find("[mass]"), f.find("[operating]") - f.find("[mass]"));
  const auto e = read_error("free.toml", f);
  CHECK(contains(e.what, "mass: missing table [mass] (required)"));
}

// --- issue 18: silent wrong answers and errors that named the wrong thing -----------------------

TEST_CASE("a free wake that removes its particles inside the disc is refused", "[case][checks]") {
  for (const char* r : {"0.5", "1e-9", "1.4"}) {
    INFO("removal_radii = " << r);
    const auto e =
        read_error("removal.toml", edit("model = \"pitt_peters\"\ntip_loss = true\n"
                                        "relaxation_revs = 0.3",
                                        std::string("model = \"vpm\"\nremoval_radii = ") + r));
    CHECK(e.file_error);
    CHECK(contains(e.what, "removal.toml:"));
    CHECK(contains(e.what, "wake.removal_radii: particles removed within"));
    CHECK(contains(e.what, "give at least 1.5 R"));
  }
  // 0 (never) and the bound itself are fine
  for (const char* r : {"0", "1.5"}) {
    const auto p = write("removal_ok.toml",
                         edit("model = \"pitt_peters\"\ntip_loss = true\nrelaxation_revs = 0.3",
                              std::string("model = \"vpm\"\nremoval_radii = ") + r));
    CHECK_NOTHROW(io::read_rotor_case(p));
  }
}

TEST_CASE("a station beyond its airfoil's Mach range is refused, naming it", "[case][checks]") {
  // omega = 600 rad/s meant as rpm: Mach 3.6 at the tip
  auto e = read_error("mach.toml", edit("rpm = 600", "omega = 600"));
  CHECK(e.file_error);
  CHECK(contains(e.what, "mach.toml:24: operating.omega: station"));
  CHECK(contains(e.what, "reaches Mach"));
  CHECK(contains(e.what, "beyond its airfoil's Mach range [0, 1]"));
  CHECK(contains(e.what, "is omega in rad/s (not rpm)"));
  // a speed of sound of 34 m/s
  e = read_error("mach2.toml", edit("speed_of_sound = 330.0", "speed_of_sound = 34"));
  CHECK(contains(e.what, "reaches Mach"));
  // an overflowing radius or rpm is caught at the input, not as a non-finite thrust later
  e = read_error("mach3.toml", edit("radius = 2.0", "radius = 1e300"));
  CHECK((contains(e.what, "reaches Mach") || contains(e.what, "rotor.radius")));
  CHECK_FALSE(contains(e.what, "rotor_snapshot"));
  e = read_error("mach4.toml", edit("rpm = 600", "rpm = 1e300"));
  CHECK(contains(e.what, "operating.rpm"));
  CHECK_FALSE(contains(e.what, "rotor_snapshot"));
  e = read_error("mach5.toml", edit("advance_ratio = 0.1", "advance_ratio = 1e300"));
  CHECK(contains(e.what, "operating."));
  CHECK_FALSE(contains(e.what, "rotor_snapshot"));
}

TEST_CASE("each control angle is checked at its own key", "[case][checks]") {
  const auto e = read_error("cyclic.toml", edit("cyclic_sin_deg = -1.0", "cyclic_sin_deg = 95"));
  CHECK(contains(e.what, "cyclic.toml:33: controls.cyclic_sin_deg: must be within +-90 deg"));
  CHECK_FALSE(contains(e.what, "collective"));
  CHECK_FALSE(contains(e.what, "radians expected"));
  const auto p = read_error("precone.toml", edit("precone_deg = 2.5", "precone_deg = 1e300"));
  CHECK(contains(p.what, "hub.precone_deg: must be within +-90 deg"));
}

TEST_CASE("absurd inputs are caught at the input, naming the key", "[case][checks]") {
  // a chord of 350 m on a 2 m rotor: blades that would overlap
  auto e = read_error("chord.toml", edit("chord = [[0.2, 0.12], [2.0, 0.08]]", "chord = 350.0"));
  CHECK(contains(e.what, "rotor.chord"));
  CHECK(contains(e.what, "solidity"));
  // a flap inertia of 1e-9 kg m^2 with a real first moment
  e = read_error("inertia.toml", edit("mass_start = 0.2",
                                      "mass_start = 0.2\nflap_first_moment = "
                                      "2.0\nflap_inertia = 1e-9"));
  INFO(e.what);
  CHECK(contains(e.what, "mass.flap_inertia"));
  CHECK(contains(e.what, "check their units"));
  // a filament core of 1e-9 strip widths, a single circulation iteration
  const std::string vpm = "model = \"vpm\"";
  const std::string frozen = "model = \"pitt_peters\"\ntip_loss = true\nrelaxation_revs = 0.3";
  e = read_error("core.toml", edit(frozen, vpm + "\nfilament_core = 1e-9"));
  CHECK(contains(e.what, "wake.filament_core: must be in [0.001, 1]"));
  e = read_error("coupling.toml", edit(frozen, vpm + "\ncoupling_iterations = 1"));
  CHECK(contains(e.what, "wake.coupling_iterations"));
  // a root cut-out inboard of the lag hinge
  e = read_error("cutout.toml", edit("root_cutout = 0.2", "root_cutout = 0.0"));
  CHECK(contains(e.what, "rotor.root_cutout"));
  CHECK(contains(e.what, "outboard of the lag hinge"));
}

TEST_CASE("--set errors name the --set argument; an empty value unsets a key", "[case][set]") {
  io::rotor_case_options opt;
  // a table the file lacks, created by the override: its missing key names the override
  std::string s = base;
  s.erase(s.find("[trim]"), s.find("[wake]") - s.find("[trim]"));
  opt.overrides = {"trim.target=thrust"};
  auto e = read_error("set1.toml", s, opt);
  CHECK(e.parameter_error);
  CHECK(contains(e.what, "--set trim.target=thrust"));
  CHECK(contains(e.what, "trim.ct_over_sigma: missing"));
  // an unknown table from the command line
  opt.overrides = {"rotr.blades=2"};
  e = read_error("set2.toml", base, opt);
  CHECK(e.parameter_error);
  CHECK(contains(e.what, "--set rotr.blades=2"));
  // omega on an rpm case: the override is named, and unsetting rpm makes it work
  opt.overrides = {"operating.omega=40"};
  e = read_error("set3.toml", base, opt);
  CHECK(contains(e.what, "--set operating.omega=40"));
  CHECK(contains(e.what, "give omega or rpm, not both"));
  opt.overrides = {"operating.rpm=", "operating.omega=40"};
  const auto c = io::read_rotor_case(write("set4.toml", base), opt);
  CHECK(c.control.omega == 40.0);
  // unsetting a key that is not there
  opt.overrides = {"operating.nothing="};
  e = read_error("set5.toml", base, opt);
  CHECK(contains(e.what, "--set operating.nothing="));
  CHECK(contains(e.what, "nothing to unset"));
}

TEST_CASE("a hub-moment trim of a rotor without hub-moment authority is refused",
          "[case][checks]") {
  // flap hinge at the axis, no spring: the mean hub moments do not depend on the cyclic
  std::string s = edit("flap_hinge_offset = 0.05\nlag_hinge_offset = 0.08", "");
  s = std::string(s).replace(s.find("flap_spring = 120.0\n"), 20, "");
  s = s.replace(s.find("target = \"thrust_and_flapping\""), 30,
                "target = \"thrust_and_hub_moments\"");
  const auto e = read_error("authority.toml", s);
  INFO(e.what);
  CHECK(contains(e.what,
                 "trim.target: 'thrust_and_hub_moments': a rotor with a free flap hinge "
                 "at the axis"));
  // a flap spring gives it authority
  std::string t = edit("flap_hinge_offset = 0.05\nlag_hinge_offset = 0.08", "");
  t = t.replace(t.find("target = \"thrust_and_flapping\""), 30,
                "target = \"thrust_and_hub_moments\"");
  CHECK_NOTHROW(io::read_rotor_case(write("authority_ok.toml", t)));
}

TEST_CASE("a beam blade from a case file: section tables, hinges at the hub", "[case][beam]") {
  const std::string beam_keys = R"([blade]
model = "beam"
elements = 6
root = "hinged"
[blade.section]
EA = 5e6
GA2 = 5e6
GA3 = [[0.2, 5e6], [2.0, 4e6]]
GJ = 20.0
EI2 = [[0.2, 60.0], [2.0, 30.0]]
EI3 = 300.0
mass_per_length = [[0.05, 1.6], [2.0, 1.2]]
inertia = [[0.05, 1e-3, 1e-5, 1e-3], [2.0, 8e-4, 1e-5, 8e-4]]
)";
  std::string s = edit("lag_hinge_offset = 0.08", "lag_hinge_offset = 0.05");
  s.erase(s.find("[mass]"), s.find("[operating]") - s.find("[mass]"));
  s += beam_keys;
  const auto c = io::read_rotor_case(write("beam.toml", s));
  REQUIRE(c.blade.kind() == blade_kind::beam);
  const auto& b = *c.blade.beam();
  CHECK(b.elements == 6);
  CHECK(b.root == blade::blade_root::hinged);
  CHECK(b.root_offset == 0.05);
  CHECK(b.section.ei2(1.1) == Approx(45.0));  // linear in r
  CHECK(b.section.ga3(2.0) == 4e6);
  CHECK(b.section.inertia[1](1.0) == 1e-5);
  CHECK(b.section.mass_per_length(0.05) == 1.6);
  CHECK(b.flap.spring == 120.0);  // [hub] acts at the beam's hinges
  CHECK(b.lag.locked);
  CHECK(b.flap.preset == Approx(deg_to_rad(2.5)));
  CHECK(b.omega == Approx(600 * 2 * pi / 60));
  // a [mass] table next to a beam blade names the key to use
  const auto e = read_error("beam_mass.toml",
                            edit("lag_hinge_offset = 0.08", "lag_hinge_offset = 0.05") + beam_keys);
  CHECK(contains(e.what,
                 "mass.mass_per_length: a beam blade's mass is blade.section."
                 "mass_per_length"));
  // so does a lag hinge apart from the flap hinge
  std::string d = base;
  d.erase(d.find("[mass]"), d.find("[operating]") - d.find("[mass]"));
  const auto h = read_error("beam_hinge.toml", d + beam_keys);
  CHECK(contains(h.what, "hub.lag_hinge_offset: a beam blade's flap and lag hinges coincide"));
  // a missing section key
  std::string m = beam_keys;
  m.erase(m.find("GJ = 20.0\n"), 10);
  const auto g = read_error("beam_gj.toml", s.substr(0, s.size() - beam_keys.size()) + m);
  CHECK(contains(g.what, "blade.section.GJ: missing"));
}

// Restart files: a rotor's whole state (blades, wake, loads, trim memory) saved at the end of a
// run and resumed, against the uninterrupted run (to round-off: the states are bit for bit the
// same); a restart file from another case is refused, naming what differs.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "azimuth/airfoil/airfoil.hpp"
#include "azimuth/case/run.hpp"
#include "azimuth/core/archive.hpp"
#include "azimuth/io/rotor_case_reader.hpp"
#include "azimuth_examples/harris_rotor.hpp"

using namespace azimuth;

namespace {

std::filesystem::path dir() {
  const auto d = std::filesystem::temp_directory_path() / "azimuth_test_restart";
  std::filesystem::create_directories(d);
  return d;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// One row per revolution: what the driver's CSV writes (revolution, CT, CQ, controls, flapping,
// hub loads), as exact numbers.
struct row {
  int revolution;
  std::vector<double> values;
};

std::vector<row> run(const rotor_case& c, int revolutions, const std::string& from,
                     const std::string& to) {
  rotor_case k = c;
  k.trim.periodic.max_revolutions = revolutions;
  k.trim.periodic.min_revolutions = revolutions;  // a fixed-length run
  std::vector<row> rows;
  run_options o;
  o.restart_from = from;
  o.restart_to = to;
  o.on_revolution = [&](const trim_revolution& r) {
    const auto& s = r.summary;
    const auto f = s.flap();
    rows.push_back({s.revolution,
                    {s.ct, s.cq, r.control.collective, f.beta0, f.a1, f.b1, s.hub_force.x(),
                     s.hub_moment.y(), s.time}});
  };
  (void)run_rotor_case(k, o);
  return rows;
}

// The Harris rotor at advance:5 (mu 0.22), rigid blades, flown at the measured collective or
// trimmed to thrust by the march.
rotor_case harris_case(wake_kind w, bool trim) {
  const std::string data = AZIMUTH_DATA_DIR;
  const airfoil::table foil(airfoil::read_cld(data + "/23573.cld"));
  const auto all = harris::read_conditions(data + "/harris_conditions.csv");
  harris::test_case point;
  for (const auto& c : all)
    if (c.sweep == "advance" && c.index == 5) point = c;
  harris::run_settings rs;
  rs.wake = w;
  rs.trim = trim;
  rs.stations = 8;
  rs.steps_per_revolution = w == wake_kind::vpm ? 18 : 36;
  return harris::make_case(point, foil, rs);
}

// Runs n1 + n2 revolutions at once and as n1, then n2 resumed from a restart file: the rows of
// the resumed run are those of the uninterrupted run's last n2 revolutions, exactly, and so is
// the state at the end.
void check_resume(const rotor_case& c, int n1, int n2, const std::string& tag) {
  const auto d = dir();
  const std::string whole = (d / (tag + "_whole.rst")).string();
  const std::string first = (d / (tag + "_first.rst")).string();
  const std::string second = (d / (tag + "_second.rst")).string();
  const auto all = run(c, n1 + n2, "", whole);
  const auto a = run(c, n1, "", first);
  const auto b = run(c, n2, first, second);
  REQUIRE(all.size() == static_cast<std::size_t>(n1 + n2));
  REQUIRE(a.size() == static_cast<std::size_t>(n1));
  REQUIRE(b.size() == static_cast<std::size_t>(n2));
  for (int i = 0; i < n1; ++i) CHECK(a[i].values == all[i].values);
  for (int i = 0; i < n2; ++i) {
    INFO(tag << ": resumed revolution " << b[i].revolution);
    CHECK(b[i].revolution == n1 + i + 1);  // the count continues
    CHECK(b[i].values == all[n1 + i].values);
  }
  // the whole state at the end, bit for bit (hexadecimal floating point)
  CHECK(slurp(second) == slurp(whole));
}

}  // namespace

TEST_CASE("archive: every value type round-trips bit for bit", "[restart]") {
  archive_writer w;
  const double tricky = 0.1 + 0.2;
  const float f = 1.0f / 3.0f;
  const std::vector<double> v{1e-300, -0.0, 3.5, tricky};
  const std::vector<std::pair<std::string, std::string>> kv{{"rotor.radius", "0.8321"},
                                                            {"title", "a \\ b\nc"}};
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, tricky;
  std::optional<double> none, some = 2.5;
  w("d", tricky);
  w("f", f);
  w("v", v);
  w("kv", kv);
  w("m", m);
  w("none", none);
  w("some", some);
  w("n", -7L);
  archive_reader r(w.text(), "test");
  double d2 = 0;
  float f2 = 0;
  std::vector<double> v2;
  std::vector<std::pair<std::string, std::string>> kv2;
  Eigen::MatrixXd m2;
  std::optional<double> none2 = 1.0, some2;
  long n2 = 0;
  r("d", d2);
  r("f", f2);
  r("v", v2);
  r("kv", kv2);
  r("m", m2);
  r("none", none2);
  r("some", some2);
  r("n", n2);
  CHECK(d2 == tricky);
  CHECK(f2 == f);
  CHECK(v2 == v);
  CHECK(std::signbit(v2[1]));
  CHECK(kv2 == kv);
  CHECK(m2 == m);
  CHECK_FALSE(none2);
  CHECK(some2 == 2.5);
  CHECK(n2 == -7);
  // a missing or mistyped entry names itself
  CHECK_THROWS_WITH(r("missing", d2), Catch::Contains("no entry 'missing'"));
  CHECK_THROWS_WITH(r("kv", d2), Catch::Contains("kv"));
  CHECK_THROWS_WITH(archive_reader("not an archive\n", "x.rst"),
                    Catch::Contains("x.rst:1: not an azimuth archive"));
}

TEST_CASE("restart: a frozen-inflow run resumed after N revolutions repeats the whole run",
          "[restart]") {
  check_resume(harris_case(wake_kind::drees, false), 2, 2, "drees");
  // the collective trimmed during the march: the same updates in the resumed run
  check_resume(harris_case(wake_kind::drees, true), 2, 2, "drees_march");
}

TEST_CASE("restart: a free-wake run resumed after N revolutions repeats the whole run",
          "[restart][vpm]") {
  // particles, near wakes, the AB2 history by particle id, the circulation's first guesses
  check_resume(harris_case(wake_kind::vpm, false), 1, 1, "vpm");
}

TEST_CASE("restart: a file from another case is refused, naming what differs", "[restart]") {
  const auto d = dir();
  const std::string file = (d / "refuse.rst").string();
  const rotor_case drees = harris_case(wake_kind::drees, false);
  (void)run(drees, 1, "", file);
  rotor_case other = drees;
  other.wake.kind = wake_kind::uniform;
  CHECK_THROWS_WITH(
      run(other, 1, file, ""),
      Catch::Contains("wake.model = drees in the restart file, uniform in this case"));
  other = drees;
  other.blade.planform().stations = 9;
  CHECK_THROWS_WITH(run(other, 1, file, ""), Catch::Contains("rotor.stations"));
  // a case file's model keys: a changed chord is named with its key
  const std::string data = AZIMUTH_DATA_DIR;
  const std::string cases = AZIMUTH_CASES_DIR;
  io::rotor_case_options opt;
  opt.data_dirs = {data};
  opt.overrides = {"numerics.max_revolutions=1", "trim.target=none"};
  const rotor_case from_file = io::read_rotor_case(cases + "/harris_collective4.toml", opt);
  const std::string file2 = (d / "refuse_file.rst").string();
  (void)run(from_file, 1, "", file2);
  opt.overrides.push_back("rotor.chord=0.06");
  const rotor_case changed = io::read_rotor_case(cases + "/harris_collective4.toml", opt);
  CHECK_THROWS_WITH(run(changed, 1, file2, ""),
                    Catch::Contains("rotor.chord = 0.0582 in the restart file, 0.06 in this case"));
  // the run-control keys may change: more revolutions, another trim
  opt.overrides = {"numerics.max_revolutions=3", "trim.target=thrust"};
  CHECK_NOTHROW(run(io::read_rotor_case(cases + "/harris_collective4.toml", opt), 1, file2, ""));
}

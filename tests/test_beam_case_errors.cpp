// Malformed beam case files: every error names the file, the key and the line.
#include <catch2/catch.hpp>

#include "azimuth/io/beam_case.hpp"

using namespace azimuth;

namespace {

const std::string bad = std::string(AZIMUTH_TEST_DIR "/data/beam/");

// Reads, builds and runs a case as the driver does; returns the file_error it throws.
file_error error_of(const std::string& name) {
  const std::string path = bad + name;
  try {
    const auto c = io::read_beam_case(path);
    const auto beam = io::make_beam(c);
    (void)io::run_beam_case(c, beam);
  } catch (const file_error& e) {
    return e;
  }
  FAIL("no file_error from " << name);
  return file_error("", 0, "");
}

void check(const std::string& name, std::size_t line, const std::string& key,
           const std::string& what) {
  const file_error e = error_of(name);
  INFO(e.what());
  REQUIRE(e.file() == bad + name);
  REQUIRE(e.line() == line);
  REQUIRE_THAT(e.what(), Catch::Contains(bad + name + ":" + std::to_string(line) + ":"));
  REQUIRE_THAT(e.what(), Catch::Contains(key));
  REQUIRE_THAT(e.what(), Catch::Contains(what));
}

io::beam_case parse(const std::string& text) {
  return io::parse_beam_case(text, "inline.toml");
}

const std::string good = R"(analysis = "static"
[[segment]]
kind = "line"
end = [1.0, 0.0, 0.0]
elements = 4
[section]
EA = 1.0e6
GA2 = 1.0e6
GA3 = 1.0e6
GJ = 1.0
EI2 = 1.0
EI3 = 1.0
)";

}  // namespace

TEST_CASE("Beam cases: malformed files name file, key and line", "[beam]") {
  check("unknown_key.toml", 7, "segment[0].elemnts", "unknown key");
  check("wrong_type.toml", 13, "section.EI2", "expected a number, found a string");
  check("missing_section.toml", 3, "section", "missing");
  check("zero_length.toml", 10, "segment[1].end", "zero length");
  check("singular_stiffness.toml", 11, "section.GJ", "singular stiffness");
  check("singular_stiffness_matrix.toml", 8, "section.stiffness", "singular");
  check("under_constrained.toml", 15, "root.condition", "under-constrained");
  check("syntax_error.toml", 6, "TOML syntax", "expected comma");
  check("missing_transient.toml", 1, "transient", "missing");
}

TEST_CASE("Beam cases: inline errors", "[beam]") {
  REQUIRE_NOTHROW(parse(good));
  auto expect = [](const std::string& text, std::size_t line, const std::string& key) {
    try {
      parse(text);
      FAIL("no error for key " << key);
    } catch (const file_error& e) {
      INFO(e.what());
      REQUIRE(e.line() == line);
      REQUIRE(e.file() == "inline.toml");
      REQUIRE_THAT(e.what(), Catch::Contains(key));
    }
  };
  expect(good + "[rotation]\nomega = [0.0, 1.0]\n", 14, "rotation.omega");
  expect(good + "[rotation]\nomega = [0.0, \"a\", 1.0]\n", 14, "rotation.omega[1]");
  expect(good + "[tip]\ncondition = \"glued\"\n", 14, "tip.condition");
  expect(good + "[root]\ncondition = \"hinged\"\n", 14, "root.hinge_axes");
  expect(good + "[root]\ncondition = \"hinged\"\nhinge_axes = [[0.0, 1.0, 0.0], [0.0, 1.0, 0.1]]\n",
         15, "root.hinge_axes");
  expect(good + "[[load]]\nat = 7\nforce = [0.0, 0.0, 1.0]\n", 14, "load[0].at");
  expect(good + "[[load]]\nat = \"middle\"\n", 14, "load[0].at");
  expect(good + "[static]\nload_factors = []\n", 14, "static.load_factors");
  expect(good + "[modal]\nmodes = 2.5\n", 14, "modal.modes");
  expect(good + "[transient]\ndt = -1.0\nsteps = 3\n", 14, "transient.dt");
  expect(good +
             "[[segment]]\nkind = \"arc\"\nelements = 2\ntangent = [1.0, 0.0, 0.0]\n"
             "center = [1.0, 1.0, 0.0]\n",
         13, "segment[1].angle_deg");
  expect(good +
             "[[segment]]\nkind = \"line\"\nstart = [0.0, 0.0, 0.0]\nend = [2.0, 0.0, 0.0]\n"
             "elements = 2\n",
         15, "segment[1].start");
  expect("analysis = \"modal\"\n" + good.substr(good.find('\n') + 1), 6, "mass_per_length");
  expect(std::string("[[segment]]\nkind = \"line\"\nend = [1.0, 0.0, 0.0]\nelements = 4\n"), 1,
         "analysis");
  // toml++ 3.3 asserts on these table headers (found by fuzzing the rotor case reader)
  for (const std::string header : {"[\r", "[[[", "[=", "[#"})
    expect(good + header + "\n", 13, "table header must start with a key");  // the header line
  // A model error found when building the beam: an arc whose tangent is not normal to the
  // radius.
  {
    const auto c = parse(good +
                         "[[segment]]\nkind = \"arc\"\nelements = 2\n"
                         "tangent = [1.0, 0.0, 0.0]\ncenter = [2.0, 0.0, 0.0]\n"
                         "angle_deg = 30.0\n");
    try {
      io::make_beam(c);
      FAIL("no error");
    } catch (const file_error& e) {
      INFO(e.what());
      REQUIRE(e.line() == 16);
      REQUIRE_THAT(e.what(), Catch::Contains("segment[1].tangent"));
    }
  }
}

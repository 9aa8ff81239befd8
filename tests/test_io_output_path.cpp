// io::require_distinct_output: an output that is one of the inputs is refused (issue 18:
// `rotor CASE.toml --csv CASE.toml` overwrote the case file), however the path is spelled.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "azimuth/io/output_path.hpp"

using namespace azimuth;
namespace fs = std::filesystem;

TEST_CASE("require_distinct_output refuses an input as an output", "[io]") {
  const fs::path dir = fs::absolute("test_io_output_path_dir");
  fs::remove_all(dir);
  fs::create_directories(dir / "sub");
  const std::string in = (dir / "case.toml").string();
  std::ofstream(in) << "analysis = \"static\"\n";
  const std::vector<std::string> inputs{in};
  // the same file spelled differently: relative, with . and .., a symbolic and a hard link
  fs::create_symlink(dir / "case.toml", dir / "link.toml");
  fs::create_hard_link(dir / "case.toml", dir / "hard.toml");
  const std::string rel = fs::relative(in).string();
  for (const std::string& out :
       {in, rel, (dir / "sub" / ".." / "case.toml").string(), (dir / "." / "case.toml").string(),
        (dir / "link.toml").string(), (dir / "hard.toml").string()}) {
    INFO(out);
    try {
      io::require_distinct_output(out, inputs, "--csv");
      FAIL("no error");
    } catch (const parameter_error& e) {
      CHECK(e.parameter() == "--csv");
      CHECK_THAT(e.what(),
                 Catch::Contains("is the input file") && Catch::Contains("refusing to overwrite"));
    }
  }
  // other files, new files, an empty option: fine
  for (const std::string& out : {(dir / "case.csv").string(), (dir / "sub" / "case.toml").string(),
                                 std::string("case.toml"), std::string()})
    CHECK_NOTHROW(io::require_distinct_output(out, inputs, "--csv"));
  CHECK(io::same_file((dir / "sub" / ".." / "new.csv").string(), (dir / "new.csv").string()));
  CHECK_FALSE(io::same_file("", ""));
  // the input is untouched
  std::ifstream f(in);
  std::string line;
  std::getline(f, line);
  CHECK(line == "analysis = \"static\"");
  fs::remove_all(dir);
}

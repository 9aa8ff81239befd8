// Tests of the airfoil table readers and writer: .cld, C81 fixed and free, round trips, and one
// malformed file per failure kind (exception type, file name and line number).
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "azimuth/airfoil/airfoil.hpp"

using namespace azimuth;
using namespace azimuth::airfoil;
namespace fs = std::filesystem;

namespace {

const std::string data_dir = AZIMUTH_DATA_DIR;
const std::string test_dir = std::string(AZIMUTH_TEST_DIR "/data/airfoil");

// A scratch directory unique to this process.
fs::path scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("azimuth_airfoil_io_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

// Every node of `b` equals `a` within `tol` (same grids required).
void check_grid_close(const coefficient_grid& a, const coefficient_grid& b, double tol,
                      double alpha_tol_deg) {
  REQUIRE(a.n_alpha() == b.n_alpha());
  REQUIRE(a.n_mach() == b.n_mach());
  for (std::size_t j = 0; j < a.n_mach(); ++j) CHECK(b.mach[j] == Approx(a.mach[j]).margin(5e-5));
  for (std::size_t i = 0; i < a.n_alpha(); ++i)
    CHECK(rad_to_deg(b.alpha[i]) == Approx(rad_to_deg(a.alpha[i])).margin(alpha_tol_deg));
  for (std::size_t j = 0; j < a.n_mach(); ++j)
    for (std::size_t i = 0; i < a.n_alpha(); ++i) CHECK(b(i, j) == Approx(a(i, j)).margin(tol));
}

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  std::string s;
  while (std::getline(in, s)) out.push_back(s);
  return out;
}

}  // namespace

TEST_CASE("read_cld: the real V23010-1.58 table") {
  const table_data d = read_cld(data_dir + "/23573.cld");
  CHECK(d.name == "CL ,CD ,CM input for V23010-1.58");
  const std::vector<double> mach{0.0, 0.2, 0.4, 0.5, 0.6, 0.7, 0.75, 0.8, 0.85, 0.9, 1.0};
  const std::vector<double> alpha{-20, -16, -14, -13, -12, -11, -10, -9, -8, -7, -6, -4, -2, 0,
                                  2,   4,   6,   7,   8,   9,   10,  11, 12, 13, 14, 16, 20};
  for (const coefficient_grid* g : {&d.cl, &d.cd, &d.cm}) {
    CHECK(g->mach == mach);
    REQUIRE(g->n_alpha() == alpha.size());
    for (std::size_t i = 0; i < alpha.size(); ++i) CHECK(g->alpha[i] == deg_to_rad(alpha[i]));
  }
  // Spot checks against the file text: first, last and a middle line.
  CHECK(d.cl(0, 0) == -0.542);
  CHECK(d.cd(0, 0) == 0.140);
  CHECK(d.cm(0, 0) == 0.155);
  CHECK(d.cl(26, 10) == 0.0);
  CHECK(d.cd(26, 10) == 0.230);
  CHECK(d.cm(26, 10) == -0.100);
  CHECK(d.cl(13, 1) == -0.045);  // Mach 0.2, alpha 0
}

TEST_CASE("C81 round trip: .cld -> write_c81 -> read_c81 equal within the written precision") {
  const table_data d = read_cld(data_dir + "/23573.cld");
  const fs::path p = scratch("v23010.c81");
  write_c81(d, p);
  // Layout: 11 Mach numbers > 9, so every row has one continuation line.
  const auto lines = lines_of(p);
  REQUIRE(lines.size() == 1 + 3 * (2 + 27 * 2));
  CHECK(lines[0].size() == 42);
  CHECK(lines[0].substr(30) == "112711271127");
  for (const auto& l : lines) CHECK(l.size() <= 70);
  CHECK(lines[1].substr(0, 7) == "       ");
  CHECK(lines[2].substr(0, 7) == "       ");
  CHECK(lines[3].substr(0, 7) == "-20.000");
  CHECK(lines[3].size() == 70);
  CHECK(lines[4].size() == 7 + 2 * 7);

  const table_data r = read_c81(p);
  CHECK(r.name == d.name.substr(0, 30));
  check_grid_close(d.cl, r.cl, 5e-5 + 1e-12, 5e-4);
  check_grid_close(d.cd, r.cd, 5e-5 + 1e-12, 5e-4);
  check_grid_close(d.cm, r.cm, 5e-5 + 1e-12, 5e-4);
  // The .cld has 3 decimals: the round trip is exact here.
  for (std::size_t k = 0; k < d.cl.values.size(); ++k) CHECK(r.cl.values[k] == d.cl.values[k]);

  // The same through the table type, with a lift scale written into CL.
  const table t(d, extrapolation_mode::viterna, 1.05);
  const fs::path q = scratch("v23010_scaled.c81");
  write_c81(t, q);
  const table back(read_c81(q));
  for (std::size_t j = 0; j < d.cl.n_mach(); ++j)
    for (std::size_t i = 0; i < d.cl.n_alpha(); ++i) {
      const auto a = t.coefficients(d.cl.alpha[i], d.cl.mach[j]);
      const auto b = back.coefficients(d.cl.alpha[i], d.cl.mach[j]);
      CHECK(b.cl == Approx(a.cl).margin(5e-5 + 1e-12));
      CHECK(b.cd == Approx(a.cd).margin(5e-5 + 1e-12));
      CHECK(b.cm == Approx(a.cm).margin(5e-5 + 1e-12));
    }
}

TEST_CASE("C81 reference file: > 9 Mach numbers and different grids per coefficient") {
  // Written independently (by a script) from these functions, %7.4f values, %7.2f angles.
  const auto cl = [](double a, double m) { return 0.1 * a * (1 + 0.3 * m) + 0.05 * m; };
  const auto cd = [](double a, double m) { return 0.008 + 0.0001 * a * a + 0.01 * m * m; };
  const auto cm = [](double a, double m) { return -0.01 - 0.002 * a + 0.03 * m; };
  const table_data fixed = read_c81(test_dir + "/multi_grid.c81");
  const table_data free = read_c81(test_dir + "/multi_grid_free.c81");
  const table_data forced = read_c81(test_dir + "/multi_grid_free.c81", c81_format::free);
  CHECK(fixed.name == "MULTI GRID TEST");
  CHECK(free.name == "multi grid test");
  for (const table_data* d : {&fixed, &free, &forced}) {
    REQUIRE(d->cl.n_mach() == 12);
    REQUIRE(d->cl.n_alpha() == 12);
    REQUIRE(d->cd.n_mach() == 10);
    REQUIRE(d->cd.n_alpha() == 6);
    REQUIRE(d->cm.n_mach() == 3);
    REQUIRE(d->cm.n_alpha() == 4);
    CHECK(d->cl.mach.back() == Approx(1.1));
    CHECK(d->cl.alpha.back() == Approx(deg_to_rad(12.5)));
    CHECK(d->cd.alpha.back() == Approx(deg_to_rad(16.0)));
    CHECK(d->cm.mach == std::vector<double>{0.2, 0.5, 0.8});
    const std::pair<const coefficient_grid*, double (*)(double, double)> blocks[] = {
        {&d->cl, +cl}, {&d->cd, +cd}, {&d->cm, +cm}};
    for (const auto& [g, f] : blocks)
      for (std::size_t j = 0; j < g->n_mach(); ++j)
        for (std::size_t i = 0; i < g->n_alpha(); ++i)
          CHECK((*g)(i, j) == Approx(f(rad_to_deg(g->alpha[i]), g->mach[j])).margin(5e-5 + 1e-12));
  }
  // Fixed and free carry the same 4-decimal numbers.
  CHECK(fixed.cl.values == free.cl.values);
  CHECK(fixed.cm.values == free.cm.values);
  // Forcing the fixed layout on the free file fails on line 1.
  try {
    (void)read_c81(test_dir + "/multi_grid_free.c81", c81_format::fixed);
    FAIL("no exception");
  } catch (const file_error& e) {
    CHECK(e.line() == 1);
  }
  // A table over those grids interpolates each coefficient on its own grid.
  const table t(fixed);
  const double a = deg_to_rad(7.0), m = 0.95;
  CHECK(t.coefficients(a, m).cl == Approx(cl(7.0, 0.95)).margin(2e-4));
  CHECK(t.coefficients(deg_to_rad(2.0), 0.35).cm == Approx(cm(2.0, 0.35)).margin(2e-4));
}

TEST_CASE("C81 round trip with separate grids and continuation lines") {
  std::mt19937 rng(99);
  // values within the plausible bounds (|CL| <= 5, 0 <= CD <= 3, |CM| <= 2)
  std::uniform_real_distribution<double> vl(-3.0, 3.0), vd(0.0, 2.5), vm(-1.5, 1.5);
  const auto grid = [&](std::size_t na, std::size_t nm, double a0, double da, auto& v) {
    coefficient_grid g;
    for (std::size_t i = 0; i < na; ++i) g.alpha.push_back(deg_to_rad(a0 + da * i));
    for (std::size_t j = 0; j < nm; ++j) g.mach.push_back(0.05 * j);
    for (std::size_t k = 0; k < na * nm; ++k) g.values.push_back(v(rng));
    return g;
  };
  table_data d;
  d.name = "a name longer than thirty characters, truncated";
  d.cl = grid(40, 19, -180.0, 9.0, vl);  // 19 Mach: two continuation lines per row
  d.cd = grid(7, 9, -30.0, 10.0, vd);    // exactly 9: no continuation
  d.cm = grid(3, 10, -2.5, 2.5, vm);     // 10: one value on the continuation line
  const fs::path p = scratch("grids.c81");
  write_c81(d, p);
  const table_data r = read_c81(p, c81_format::fixed);
  CHECK(r.name == d.name.substr(0, 30));
  check_grid_close(d.cl, r.cl, 5e-5 + 1e-12, 5e-3);
  check_grid_close(d.cd, r.cd, 5e-5 + 1e-12, 5e-3);
  check_grid_close(d.cm, r.cm, 5e-5 + 1e-12, 5e-4);
  CHECK(rad_to_deg(r.cl.alpha.front()) == -180.0);
}

TEST_CASE("c81_field: 7 columns, at most 4 decimals") {
  CHECK(c81_field(0.54321) == " 0.5432");
  CHECK(c81_field(-1.23456) == "-1.2346");
  CHECK(c81_field(12.5) == "12.5000");
  CHECK(c81_field(-20.0) == "-20.000");
  CHECK(c81_field(-180.0) == "-180.00");
  CHECK(c81_field(180.0) == "180.000");
  CHECK(c81_field(-0.00001) == " 0.0000");
  CHECK(c81_field(1234567.0) == "1234567");
  CHECK_THROWS_AS(c81_field(-1234567.0), parameter_error);
  // Values that collide at the written precision are refused rather than written unreadable.
  table_data d =
      make_table_data("x", {0.0, deg_to_rad(1e-5), 0.1}, {0.0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0});
  CHECK_THROWS_AS(write_c81(d, scratch("bad.c81")), parameter_error);
  // More than 99 angles do not fit the 2-digit counts.
  std::vector<double> a;
  for (int k = 0; k < 100; ++k) a.push_back(deg_to_rad(-50.0 + k));
  const std::vector<double> z(100, 0.0);
  CHECK_THROWS_AS(write_c81(make_table_data("x", a, {0.0}, z, z, z), scratch("big.c81")),
                  parameter_error);
  try {
    write_c81(make_table_data("x", {0.0, 0.1}, {0.0}, {0, 0}, {0, 0}, {0, 0}),
              "/nonexistent_dir_azimuth/x.c81");
    FAIL("no exception");
  } catch (const file_error& e) {
    CHECK(e.line() == 0);
  }
}

TEST_CASE("small valid files in every format agree") {
  const table_data c = read_cld(test_dir + "/valid_small.cld");
  const table_data f = read_c81(test_dir + "/valid_small.c81");
  const table_data w = read_c81(test_dir + "/valid_small_free.c81");
  CHECK(c.name == "test airfoil");
  CHECK(f.name == "TEST AIRFOIL");
  CHECK(w.name == "TEST AIRFOIL");
  CHECK(c.cl.values == f.cl.values);
  CHECK(f.cl.values == w.cl.values);
  CHECK(f.cd.values == w.cd.values);
  CHECK(f.cm.mach == std::vector<double>{0.2, 0.6});
  CHECK(f.cm.values == w.cm.values);
  CHECK(f.cl.alpha == w.cl.alpha);
}

TEST_CASE("malformed files: file_error with the file name and the 1-based line") {
  struct bad {
    const char* file;
    std::size_t line;
    const char* says;
  };
  const bad cases[] = {
      {"cld_counts_short.cld", 3, "expected two counts"},
      {"cld_mach_count.cld", 6, "expected 2 Mach numbers"},
      {"cld_mach_not_increasing.cld", 5, "strictly increasing"},
      {"cld_alpha_not_increasing.cld", 7, "strictly increasing"},
      {"cld_bad_number.cld", 10, "'O.01'"},
      {"cld_nan.cld", 14, "finite"},
      {"cld_short_line.cld", 11, "expected 3 numbers"},
      {"cld_missing_line.cld", 11, "in 'For Mach 0.5'"},
      {"cld_truncated.cld", 14, "unexpected end of file"},
      {"cld_bad_block_header.cld", 12, "expected 'For Mach 0.5'"},
      {"cld_extra_line.cld", 16, "expected the end of the file"},
      {"c81_bad_header.c81", 1, "six integers"},
      {"c81_count_too_small.c81", 1, "NAL >= 2"},
      {"c81_mach_not_increasing.c81", 6, "strictly increasing"},
      {"c81_alpha_not_increasing.c81", 4, "strictly increasing"},
      {"c81_bad_number.c81", 8, "' 0.0x00'"},
      {"c81_nan.c81", 12, "finite"},
      {"c81_short_line.c81", 9, "only 14 columns"},
      {"c81_truncated.c81", 12, "unexpected end of file"},
      {"c81_extra_value.c81", 3, "found more"},
      {"c81_blank_field.c81", 7, "found blanks"},
      {"c81_mach_row_not_blank.c81", 10, "columns 1-7 blank"},
      {"c81_free_bad_number.c81", 4, "'abc'"},
      {"c81_free_truncated.c81", 13, "unexpected end of file"},
      {"c81_free_alpha_not_increasing.c81", 9, "strictly increasing"},
      {"c81_free_extra.c81", 14, "expected the end of the file"},
      {"c81_alpha_beyond_180.c81", 3, "within +-180 deg"},
      {"c81_free_mach_negative.c81", 2, ">= 0"},
      {"cld_alpha_beyond_180.cld", 7, "within +-180 deg"},
      {"cld_mach_negative.cld", 5, ">= 0"},
      {"c81_damaged_header.c81", 1, "fixed format"},
      {"c81_shifted_header.c81", 3, "read as the free C81 format"},
      // issue 18: radians in a degree format, negative drag, absurd magnitudes
      {"cld_radians.cld", 7, "are the angles in radians?"},
      {"c81_radians.c81", 3, "are the angles in radians?"},
      {"c81_free_radians.c81", 3, "are the angles in radians?"},
      {"cld_negative_cd.cld", 10, "CD = -0.5 is negative"},
      {"c81_cl_absurd.c81", 4, "CL = 99999 is beyond the plausible range [-5, 5]"},
      {"c81_free_cm_absurd.c81", 13, "CM = 5 is beyond the plausible range [-2, 2]"},
  };
  for (const bad& b : cases) {
    const std::string path = test_dir + "/" + b.file;
    INFO(b.file);
    REQUIRE(fs::exists(path));
    const bool cld = std::string(b.file).ends_with(".cld");
    try {
      (void)(cld ? read_cld(path) : read_c81(path));
      FAIL("no exception");
    } catch (const file_error& e) {
      INFO(e.what());
      CHECK(e.file() == path);
      CHECK(e.line() == b.line);
      CHECK_THAT(e.what(), Catch::StartsWith(path + ":" + std::to_string(b.line) + ": "));
      CHECK_THAT(e.what(), Catch::Contains(b.says));
    }
  }
  for (const char* missing : {"no_such_file.cld", "no_such_file.c81"}) {
    const std::string path = test_dir + "/" + missing;
    try {
      (void)(std::string(missing).ends_with(".cld") ? read_cld(path) : read_c81(path));
      FAIL("no exception");
    } catch (const file_error& e) {
      CHECK(e.line() == 0);
      CHECK(e.file() == path);
      CHECK_THAT(e.what(), Catch::Contains("cannot open"));
    }
  }
}

TEST_CASE("C81 format detection: a damaged header says what either format expects", "[guards]") {
  auto error_of = [](const std::string& file) {
    try {
      (void)read_c81(test_dir + "/" + file);
    } catch (const file_error& e) {
      return std::make_pair(e.line(), std::string(e.what()));
    }
    return std::make_pair(std::size_t{0}, std::string("no error"));
  };
  {
    // the fixed header shifted by one column: neither layout fits line 1
    const auto [line, what] = error_of("c81_damaged_header.c81");
    INFO(what);
    CHECK(line == 1);
    CHECK_THAT(what, Catch::Contains("fixed format") && Catch::Contains("columns 31-42") &&
                         Catch::Contains("column 43 onward holds '3'"));
    CHECK_THAT(what, Catch::Contains("free format") && Catch::Contains("3 blank-separated fields"));
  }
  {
    // a header without counts
    const auto [line, what] = error_of("c81_bad_header.c81");
    INFO(what);
    CHECK(line == 1);
    CHECK_THAT(what, Catch::Contains("fixed format") && Catch::Contains("free format"));
  }
  {
    // spaced counts one column too far right: line 1 passes as a free header, the fixed rows
    // then fail; the error says why the file was read as the free format
    const auto [line, what] = error_of("c81_shifted_header.c81");
    INFO(what);
    CHECK(line == 3);
    CHECK_THAT(what, Catch::Contains("-10.00-1.0000-1.1000"));
    CHECK_THAT(what, Catch::Contains("read as the free C81 format: line 1 is not a fixed-format "
                                     "header, columns 31-32 hold '  '"));
  }
  // asked for explicitly, each format talks about itself only
  try {
    (void)read_c81(test_dir + "/c81_bad_header.c81", c81_format::free);
    FAIL("no exception");
  } catch (const file_error& e) {
    CHECK_THAT(e.what(), Catch::Contains("free format") && !Catch::Contains("fixed format"));
  }
  try {
    (void)read_c81(test_dir + "/c81_bad_header.c81", c81_format::fixed);
    FAIL("no exception");
  } catch (const file_error& e) {
    CHECK_THAT(e.what(), Catch::Contains("NML as a 2-digit integer"));
  }
}

TEST_CASE("readers also read streams, naming the stream in errors", "[io]") {
  std::ifstream f(test_dir + "/valid_small.c81");
  std::stringstream text;
  text << f.rdbuf();
  std::istringstream in(text.str());
  const auto d = read_c81(in, "memory.c81");
  const auto ref = read_c81(test_dir + "/valid_small.c81");
  CHECK(d.cl.values == ref.cl.values);
  std::istringstream bad("title\nNPSPAN NPANGL\n1 x\n");
  try {
    (void)read_cld(bad, "memory.cld");
    FAIL("no exception");
  } catch (const file_error& e) {
    CHECK(e.file() == "memory.cld");
    CHECK(e.line() == 3);
  }
}

// VTK output: the one PolyData writer (points, vertex and line cells, point and cell data), the
// one ParaView collection writer, the time series and the free wake's files, read back by a
// small independent XML reader.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "azimuth/io/vtk.hpp"
#include "azimuth/wake/free_wake_vtk.hpp"

using namespace azimuth;

namespace {

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The value of attribute `name` in the first element `tag` at or after `from`.
std::string attribute(const std::string& text, const std::string& tag, const std::string& name,
                      std::size_t from = 0) {
  const auto t = text.find("<" + tag, from);
  REQUIRE(t != std::string::npos);
  const auto end = text.find('>', t);
  const auto a = text.find(" " + name + "=\"", t);
  REQUIRE(a < end);
  const auto b = a + name.size() + 3;
  return text.substr(b, text.find('"', b) - b);
}

// The numbers of the DataArray named `name` inside the section <section> ... </section>.
std::vector<double> array(const std::string& text, const std::string& section,
                          const std::string& name) {
  const auto s = text.find("<" + section + ">");
  const auto e = text.find("</" + section + ">");
  REQUIRE(s != std::string::npos);
  REQUIRE(e != std::string::npos);
  const auto a = text.find("Name=\"" + name + "\"", s);
  REQUIRE(a < e);
  const auto open = text.find('>', a) + 1;
  const auto close = text.find("</DataArray>", open);
  std::istringstream in(text.substr(open, close - open));
  std::vector<double> v;
  double x;
  while (in >> x) v.push_back(x);
  return v;
}

struct pvd_set {
  double timestep;
  std::string part, file;
};
std::vector<pvd_set> read_pvd(const std::string& path) {
  const std::string text = slurp(path);
  REQUIRE_THAT(text, Catch::Contains("<VTKFile type=\"Collection\""));
  REQUIRE_THAT(text, Catch::Contains("</Collection>\n</VTKFile>"));
  std::vector<pvd_set> out;
  for (auto p = text.find("<DataSet"); p != std::string::npos; p = text.find("<DataSet", p + 1))
    out.push_back({std::stod(attribute(text, "DataSet", "timestep", p)),
                   attribute(text, "DataSet", "part", p), attribute(text, "DataSet", "file", p)});
  return out;
}

}  // namespace

TEST_CASE("VTK: PolyData with vertices, lines, point and cell data", "[io]") {
  io::polydata d;
  d.points = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(2, 0.5, 0), vec3(2, 1, 0.25)};
  d.vertices = true;
  d.lines = {{0, 1, 2}, {2, 3}};
  d.scalars = {{"s", {1.5, 2.5, 3.5, 4.5}}};
  d.vectors = {{"u", {vec3::Zero(), vec3(0, 0, 1), vec3(0, 0, 2), vec3(1e-12, -3, 1e9)}}};
  // 4 vertex cells, then the 2 lines
  d.cell_scalars = {{"id", {0, 1, 2, 3, 10, 11}}};
  d.cell_vectors = {
      {"f",
       {vec3::Zero(), vec3::Zero(), vec3::Zero(), vec3::Zero(), vec3(1, 2, 3), vec3(4, 5, 6)}}};
  REQUIRE(d.cell_count() == 6);
  const std::string path = "test_io_vtk.vtp";
  io::write_vtp(path, d);
  const std::string text = slurp(path);
  std::remove(path.c_str());
  REQUIRE_THAT(text, Catch::StartsWith("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\""));
  REQUIRE_THAT(text, Catch::EndsWith("</VTKFile>\n"));
  REQUIRE(attribute(text, "Piece", "NumberOfPoints") == "4");
  REQUIRE(attribute(text, "Piece", "NumberOfVerts") == "4");
  REQUIRE(attribute(text, "Piece", "NumberOfLines") == "2");
  REQUIRE(array(text, "Points", "points") ==
          std::vector<double>{0, 0, 0, 1, 0, 0, 2, 0.5, 0, 2, 1, 0.25});
  REQUIRE(array(text, "PointData", "s") == std::vector<double>{1.5, 2.5, 3.5, 4.5});
  REQUIRE(array(text, "PointData", "u") ==
          std::vector<double>{0, 0, 0, 0, 0, 1, 0, 0, 2, 1e-12, -3, 1e9});
  REQUIRE(array(text, "CellData", "id") == std::vector<double>{0, 1, 2, 3, 10, 11});
  REQUIRE(array(text, "CellData", "f").size() == 18);
  REQUIRE(array(text, "Verts", "connectivity") == std::vector<double>{0, 1, 2, 3});
  REQUIRE(array(text, "Verts", "offsets") == std::vector<double>{1, 2, 3, 4});
  REQUIRE(array(text, "Lines", "connectivity") == std::vector<double>{0, 1, 2, 2, 3});
  REQUIRE(array(text, "Lines", "offsets") == std::vector<double>{3, 5});
  REQUIRE_THAT(text, Catch::Contains("Name=\"u\" NumberOfComponents=\"3\""));

  // wrong lengths and indices are parameter errors naming the array
  auto bad = d;
  bad.cell_vectors[0].second.pop_back();
  REQUIRE_THROWS_WITH(io::write_vtp(path, bad),
                      Catch::Contains("polydata.cell_vectors") && Catch::Contains("'f'"));
  bad = d;
  bad.scalars[0].second.push_back(0);
  REQUIRE_THROWS_AS(io::write_vtp(path, bad), parameter_error);
  bad = d;
  bad.lines[1][1] = 4;
  REQUIRE_THROWS_WITH(io::write_vtp(path, bad), Catch::Contains("polydata.lines"));
  REQUIRE_THROWS_AS(io::write_vtp("/nonexistent-dir/x.vtp", d), file_error);
}

TEST_CASE("VTK: segments as line cells carry per-segment cell data", "[io]") {
  io::polydata d;
  d.points = {vec3(0, 0, 0), vec3(1, 0, 0), vec3(2, 0, 0)};
  d.add_segments();
  REQUIRE(d.lines == std::vector<std::vector<std::size_t>>{{0, 1}, {1, 2}});
  d.cell_vectors = {{"force", {vec3(1, 0, 0), vec3(2, 0, 0)}}};
  const std::string path = "test_io_vtk_segments.vtp";
  io::write_vtp(path, d);
  const std::string text = slurp(path);
  std::remove(path.c_str());
  REQUIRE(attribute(text, "Piece", "NumberOfVerts") == "0");
  REQUIRE(attribute(text, "Piece", "NumberOfLines") == "2");
  REQUIRE(array(text, "Lines", "offsets") == std::vector<double>{2, 4});
  REQUIRE(array(text, "CellData", "force") == std::vector<double>{1, 0, 0, 2, 0, 0});
}

TEST_CASE("VTK: ParaView collections and a series valid after every file", "[io]") {
  io::write_pvd("test_io_vtk.pvd", {{0.0, 0, "a_0.vtp"}, {0.5, 0, "a_1.vtp"}, {0.5, 1, "b.vtp"}});
  const auto sets = read_pvd("test_io_vtk.pvd");
  std::remove("test_io_vtk.pvd");
  REQUIRE(sets.size() == 3);
  REQUIRE(sets[1].timestep == 0.5);
  REQUIRE(sets[1].file == "a_1.vtp");
  REQUIRE(sets[2].part == "1");

  const std::string dir = "test_io_vtk_series";
  std::filesystem::remove_all(dir);
  io::vtk_series series(dir, "run");
  io::polydata p;
  p.points = {vec3(0, 0, 0)};
  p.vertices = true;
  series.write(0.0, "particles", p);
  REQUIRE(read_pvd(series.pvd_path()).size() == 1);  // valid after the first file
  series.write(0.0, "blades", p);
  series.write(0.125, "particles", p);
  series.write_as(0.25, "beam", "beam_7.vtp", p);
  const auto s = read_pvd(dir + "/run.pvd");
  REQUIRE(s.size() == 4);
  REQUIRE(s[0].file == "run_particles_0.vtp");
  REQUIRE(s[1].file == "run_blades_0.vtp");
  REQUIRE(s[1].part == "1");
  REQUIRE(s[2].file == "run_particles_1.vtp");
  REQUIRE(s[2].timestep == 0.125);
  REQUIRE(s[2].part == "0");
  REQUIRE(s[3].file == "beam_7.vtp");
  REQUIRE(s[3].part == "2");
  for (const auto& e : s) REQUIRE(std::filesystem::exists(dir + "/" + e.file));
  std::filesystem::remove_all(dir);
}

TEST_CASE("VTK: the free wake's particles and lifting lines", "[io]") {
  vpm::particle_field<double> field;
  field.add(vec3(1, 2, 3), vec3(0, 0, 2), 0.1, 0.5);
  field.add(vec3(-1, 0, 0.5), vec3(3, 4, 0), 0.2, 0.0);
  rotor_snapshot snap;
  blade_snapshot b;
  for (int k = 0; k < 2; ++k) {
    section_pose ps;
    ps.position = vec3(0.5 + k, 0, 0);
    ps.width = 1.0;
    ps.chord_length = 0.1;
    ps.radius = 0.5 + k;
    b.poses.push_back(ps);
    section_load l;
    l.gamma = 1.0 + k;
    b.loads.push_back(l);
  }
  snap.blades = {b};
  const std::string dir = "test_io_vtk_wake";
  std::filesystem::remove_all(dir);
  io::vtk_series series(dir, "wake");
  io::write_wake_vtk(series, 0.75, snap, field);
  const auto sets = read_pvd(dir + "/wake.pvd");
  REQUIRE(sets.size() == 2);
  const std::string pt = slurp(dir + "/" + sets[0].file);
  REQUIRE(attribute(pt, "Piece", "NumberOfVerts") == "2");
  REQUIRE(array(pt, "PointData", "strength") == std::vector<double>{2, 5});
  REQUIRE(array(pt, "PointData", "sigma") == std::vector<double>{0.1, 0.2});
  REQUIRE(array(pt, "PointData", "age") == std::vector<double>{0.5, 0.0});
  const std::string bl = slurp(dir + "/" + sets[1].file);
  REQUIRE(sets[1].timestep == 0.75);
  // two stations: three edge nodes of one polyline, gamma interpolated at the inner one
  REQUIRE(attribute(bl, "Piece", "NumberOfPoints") == "3");
  REQUIRE(attribute(bl, "Piece", "NumberOfLines") == "1");
  REQUIRE(array(bl, "PointData", "gamma") == std::vector<double>{1.0, 1.5, 2.0});
  std::filesystem::remove_all(dir);
}

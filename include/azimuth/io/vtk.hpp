// VTK output for ParaView: one XML PolyData (.vtp) writer (points, vertex and polyline cells,
// point and cell data) and one ParaView collection (.pvd) writer, with a time series that keeps
// its collection valid after every file.
#pragma once

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "azimuth/core/error.hpp"
#include "azimuth/core/types.hpp"

namespace azimuth::io {

/// Points, cells (vertices and/or polylines) and data of one .vtp file. Cells are numbered as
/// VTK does: the vertex cells first (one per point when `vertices`), then the polylines.
struct polydata {
  std::vector<vec3> points;                     ///< [m], the caller's frame
  std::vector<std::vector<std::size_t>> lines;  ///< polylines as point indices (2 or more)
  bool vertices = false;                        ///< one vertex cell per point
  std::vector<std::pair<std::string, std::vector<double>>> scalars;       ///< name, one per point
  std::vector<std::pair<std::string, std::vector<vec3>>> vectors;         ///< name, one per point
  std::vector<std::pair<std::string, std::vector<double>>> cell_scalars;  ///< one per cell
  std::vector<std::pair<std::string, std::vector<vec3>>> cell_vectors;    ///< one per cell

  /// Number of cells: the vertices (if any), then the polylines.
  std::size_t cell_count() const noexcept { return (vertices ? points.size() : 0) + lines.size(); }
  /// Joins consecutive points by straight line cells (point i to i + 1: one cell per segment, so
  /// that cell data are per segment, e.g. per beam element).
  void add_segments() {
    for (std::size_t i = 0; i + 1 < points.size(); ++i) lines.push_back({i, i + 1});
  }
};

namespace detail_vtk {

// %.9g: locale-independent, enough digits for a double's use in a picture
inline void put(std::ostream& out, double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  out << b;
}
inline void put(std::ostream& out, const vec3& v) {
  put(out, v[0]);
  out << ' ';
  put(out, v[1]);
  out << ' ';
  put(out, v[2]);
}
template <class T>
void data_array(std::ostream& out, const std::string& name, const std::vector<T>& v) {
  out << "<DataArray type=\"Float64\" Name=\"" << name << "\"";
  if constexpr (!std::is_same_v<T, double>) out << " NumberOfComponents=\"3\"";
  out << " format=\"ascii\">\n";
  for (const auto& x : v) {
    put(out, x);
    out << '\n';
  }
  out << "</DataArray>\n";
}

}  // namespace detail_vtk

/// Writes `d` as VTK XML PolyData (ASCII) to path. Throws file_error if the file cannot be
/// written, parameter_error if a point array does not have one value per point, a cell array
/// one value per cell, or a line refers to a point that does not exist.
inline void write_vtp(const std::string& path, const polydata& d) {
  const std::size_t n = d.points.size(), nc = d.cell_count();
  for (const auto& [name, v] : d.scalars)
    require(v.size() == n, "polydata.scalars", "array '", name, "' needs one value per point (", n,
            "), has ", v.size());
  for (const auto& [name, v] : d.vectors)
    require(v.size() == n, "polydata.vectors", "array '", name, "' needs one value per point (", n,
            "), has ", v.size());
  for (const auto& [name, v] : d.cell_scalars)
    require(v.size() == nc, "polydata.cell_scalars", "array '", name,
            "' needs one value per cell (", nc, "), has ", v.size());
  for (const auto& [name, v] : d.cell_vectors)
    require(v.size() == nc, "polydata.cell_vectors", "array '", name,
            "' needs one value per cell (", nc, "), has ", v.size());
  for (const auto& l : d.lines)
    for (std::size_t i : l)
      require(i < n, "polydata.lines", "point index ", i, " of a line, with ", n, " points");
  std::ofstream out(path);
  if (!out) throw file_error(path, 0, "cannot open for writing");
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" "
         "byte_order=\"LittleEndian\">\n<PolyData>\n<Piece NumberOfPoints=\""
      << n << "\" NumberOfVerts=\"" << (d.vertices ? n : 0) << "\" NumberOfLines=\""
      << d.lines.size() << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n";
  out << "<Points>\n";
  detail_vtk::data_array(out, "points", d.points);
  out << "</Points>\n<PointData>\n";
  for (const auto& [name, v] : d.scalars) detail_vtk::data_array(out, name, v);
  for (const auto& [name, v] : d.vectors) detail_vtk::data_array(out, name, v);
  out << "</PointData>\n<CellData>\n";
  for (const auto& [name, v] : d.cell_scalars) detail_vtk::data_array(out, name, v);
  for (const auto& [name, v] : d.cell_vectors) detail_vtk::data_array(out, name, v);
  out << "</CellData>\n";
  auto cells = [&](const char* tag, const auto& count, const auto& cell) {
    out << "<" << tag << ">\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
    for (std::size_t c = 0; c < count; ++c) {
      for (std::size_t i : cell(c)) out << i << ' ';
      out << '\n';
    }
    out << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
    std::size_t off = 0;
    for (std::size_t c = 0; c < count; ++c) out << (off += cell(c).size()) << '\n';
    out << "</DataArray>\n</" << tag << ">\n";
  };
  if (d.vertices) cells("Verts", n, [](std::size_t c) { return std::vector<std::size_t>{c}; });
  if (!d.lines.empty())
    cells(
        "Lines", d.lines.size(), [&](std::size_t c) -> const auto& { return d.lines[c]; });
  out << "</Piece>\n</PolyData>\n</VTKFile>\n";
  if (!out) throw file_error(path, 0, "write failed");
}

/// One data set of a ParaView collection: its time (or load factor, mode number: whatever the
/// series is ordered by), its part (several parts at one time: e.g. particles and blades) and
/// its file, relative to the .pvd.
struct pvd_entry {
  double timestep = 0;
  std::size_t part = 0;
  std::string file;
};

/// Writes a ParaView collection (.pvd) of `entries`. Throws file_error if it cannot.
inline void write_pvd(const std::string& path, const std::vector<pvd_entry>& entries) {
  std::ofstream out(path);
  if (!out) throw file_error(path, 0, "cannot open for writing");
  out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (const auto& e : entries) {
    char b[32];
    std::snprintf(b, sizeof b, "%.12g", e.timestep);
    out << "<DataSet timestep=\"" << b << "\" group=\"\" part=\"" << e.part << "\" file=\""
        << e.file << "\"/>\n";
  }
  out << "</Collection>\n</VTKFile>\n";
  if (!out) throw file_error(path, 0, "write failed");
}

/// A time series of .vtp files in a directory with a ParaView collection (<name>.pvd), rewritten
/// after every file so that a run that stops leaves a valid collection.
class vtk_series {
 public:
  /// Creates `dir` if needed; files are <dir>/<name>_<part>_<index>.vtp unless write() is given
  /// a file name.
  vtk_series(std::string dir, std::string name) : dir_(std::move(dir)), name_(std::move(name)) {
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    if (ec) throw file_error(dir_, 0, "cannot create the directory: " + ec.message());
  }
  /// Writes one part (e.g. "particles", "blades") at time t [s] as
  /// <dir>/<name>_<part>_<index>.vtp and records it in the collection.
  void write(double t, const std::string& part, const polydata& d) {
    write_as(t, part, name_ + "_" + part + "_" + std::to_string(counts_[part_index(part)]) + ".vtp",
             d);
  }
  /// Writes one part at time t as <dir>/<file> (a name of the caller's, e.g. a beam's
  /// <case>_<k>.vtp) and records it in the collection.
  void write_as(double t, const std::string& part, const std::string& file, const polydata& d) {
    const std::size_t p = part_index(part);
    write_vtp(dir_ + "/" + file, d);
    ++counts_[p];
    entries_.push_back({t, p, file});
    write_pvd(pvd_path(), entries_);
  }
  const std::string& directory() const noexcept { return dir_; }
  /// <dir>/<name>.pvd
  std::string pvd_path() const { return dir_ + "/" + name_ + ".pvd"; }
  const std::vector<pvd_entry>& entries() const noexcept { return entries_; }

 private:
  std::size_t part_index(const std::string& part) {
    for (std::size_t i = 0; i < parts_.size(); ++i)
      if (parts_[i] == part) return i;
    parts_.push_back(part);
    counts_.push_back(0);
    return parts_.size() - 1;
  }
  std::string dir_, name_;
  std::vector<std::string> parts_;
  std::vector<std::size_t> counts_;
  std::vector<pvd_entry> entries_;
};

}  // namespace azimuth::io

// beam: runs a Hodges-beam case file (static, modal or transient) and writes CSV and VTK output.
//
//   build/examples/beam CASE.toml [--csv FILE] [--vtk DIR] [--progress]
//
// The case format and every key are in docs/beam_cases.md; the shipped cases are in
// examples/beam/cases/.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>

#include "azimuth/io/beam_case.hpp"
#include "azimuth/io/output_path.hpp"
#include "azimuth/io/vtk.hpp"
#include "azimuth_examples/cli_exit.hpp"

namespace {

using namespace azimuth;
using azimuth::blade::hodges_beam;

/// The deformed beam of a state as VTK PolyData: one line cell per element; positions,
/// displacement, rotation vector, section axes and velocity at the nodes; internal force and
/// moment (deformed section axes) per element.
io::polydata beam_polydata(const hodges_beam& beam, const hodges_beam::state& s) {
  io::polydata d;
  std::vector<vec3> u, rot, a1, a2, a3, v, f, m;
  const auto rv = beam.rotation_vectors(s);
  for (int i = 0; i < beam.node_count(); ++i) {
    const auto p = beam.at(s, beam.node_s(i));
    d.points.push_back(p.position);
    u.push_back(p.displacement);
    rot.push_back(rv[i]);
    a1.push_back(p.axes.col(0));
    a2.push_back(p.axes.col(1));
    a3.push_back(p.axes.col(2));
    v.push_back(p.velocity);
  }
  d.add_segments();
  for (int e = 0; e < beam.element_count(); ++e) {
    const auto fm = beam.element_resultants(s, e);
    f.push_back(fm.head<3>());
    m.push_back(fm.tail<3>());
  }
  d.vectors = {{"displacement", u}, {"rotation_vector", rot}, {"axis_1", a1},
               {"axis_2", a2},      {"axis_3", a3},           {"velocity", v}};
  d.cell_vectors = {{"force", f}, {"moment", m}};
  return d;
}

void write_vtk(const std::string& dir, const io::beam_case& c, const hodges_beam& beam,
               const io::beam_case_result& r) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw file_error(dir, 0, "cannot create the directory: " + ec.message());
  const std::string stem = fs::path(c.path).stem().string();
  std::vector<io::pvd_entry> frames;
  using kind = io::beam_case::analysis_kind;
  if (c.analysis == kind::modal) {
    for (std::size_t k = 0; k < r.modes.size(); ++k) {
      io::polydata d = beam_polydata(beam, r.steady);
      std::vector<vec3> mu, mr;
      for (int i = 0; i < beam.node_count(); ++i) {
        mu.push_back(r.modes[k].displacement[i].real());
        mr.push_back(r.modes[k].rotation[i].real());
      }
      d.vectors.push_back({"mode_displacement", mu});
      d.vectors.push_back({"mode_rotation", mr});
      const std::string f = stem + "_mode" + std::to_string(k + 1) + ".vtp";
      io::write_vtp((fs::path(dir) / f).string(), d);
      frames.push_back({static_cast<double>(k + 1), 0, f});
    }
  } else {
    for (std::size_t k = 0; k < r.states.size(); ++k) {
      const std::string f = stem + "_" + std::to_string(k) + ".vtp";
      io::write_vtp((fs::path(dir) / f).string(), beam_polydata(beam, r.states[k]));
      frames.push_back(
          {c.analysis == kind::static_analysis ? r.factors[k] : r.state_times[k], 0, f});
    }
  }
  io::write_pvd((fs::path(dir) / (stem + ".pvd")).string(), frames);
}

void print_summary(const io::beam_case& c, const hodges_beam& beam, const io::beam_case_result& r) {
  using kind = io::beam_case::analysis_kind;
  std::printf("%s\n  %d elements, %d nodes, length %.6g, %d unknowns\n",
              c.title.empty() ? c.path.c_str() : c.title.c_str(), beam.element_count(),
              beam.node_count(), beam.length(), beam.unknown_count());
  const int tip = beam.node_count() - 1;
  if (c.analysis == kind::static_analysis) {
    std::printf("  %12s %14s %14s %14s %14s %14s %14s\n", "load_factor", "tip ux", "tip uy",
                "tip uz", "tip rx", "tip ry", "tip rz");
    for (std::size_t k = 0; k < r.states.size(); ++k) {
      const vec3 u = beam.displacement(r.states[k], tip);
      const vec3 rv = beam.rotation_vectors(r.states[k]).back();
      std::printf("  %12.6g %14.7g %14.7g %14.7g %14.7g %14.7g %14.7g\n", r.factors[k], u.x(),
                  u.y(), u.z(), rv.x(), rv.y(), rv.z());
    }
  } else if (c.analysis == kind::modal) {
    std::printf("  %4s %16s %16s %14s %8s %8s\n", "mode", "omega [rad/s]", "frequency [Hz]",
                "damping ratio", "kind", "dominant");
    for (std::size_t k = 0; k < r.modes.size(); ++k)
      std::printf("  %4zu %16.8g %16.8g %14.4g %8s %8s\n", k + 1, r.modes[k].frequency,
                  r.modes[k].frequency / (2 * pi), r.modes[k].damping_ratio,
                  blade::to_string(r.modes[k].kind), blade::to_string(r.modes[k].dominant));
  } else {
    const auto& h0 = r.history.front();
    const double e0 = h0.kinetic_energy + h0.strain_energy - h0.work;
    double drift = 0, scale = 0;
    for (const auto& h : r.history) {
      drift = std::max(drift, std::abs(h.kinetic_energy + h.strain_energy - h.work - e0));
      scale = std::max(scale, h.kinetic_energy + h.strain_energy);
    }
    const auto& hl = r.history.back();
    std::printf("  %d steps of %.6g s to t = %.6g s, %.2f Newton iterations per step\n", c.steps,
                c.dt, hl.t, double(r.newton_iterations) / c.steps);
    std::printf("  tip displacement at the end: %.7g %.7g %.7g\n", hl.tip_displacement.x(),
                hl.tip_displacement.y(), hl.tip_displacement.z());
    std::printf("  energy balance: max |KE + SE - W - E0| = %.4g (%.3g of max KE + SE)\n", drift,
                scale > 0 ? drift / scale : 0.0);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Runs a Hodges-beam case file (docs/beam_cases.md)"};
  std::string case_path, csv_path, vtk_dir;
  app.add_option("case", case_path, "case file (TOML)")->required();
  app.add_option("--csv", csv_path, "write the results as CSV to FILE");
  app.add_option("--vtk", vtk_dir, "write the deformed beam as VTK PolyData (.vtp, .pvd) to DIR");
  bool progress = false;
  app.add_flag("--progress", progress,
               "transient: a progress line on stderr every second (without it: every "
               "10 s once a run has lasted 10 s)");
  if (const auto rc = azimuth_examples::parse_command_line(app, argc, argv)) return *rc;
  try {
    io::require_distinct_output(csv_path, {case_path}, "--csv");
    io::require_distinct_output(vtk_dir, {case_path}, "--vtk");
    const auto c = io::read_beam_case(case_path);
    const auto beam = io::make_beam(c);
    io::beam_progress_printer printer =
        progress ? io::beam_progress_printer(1.0, 0.0) : io::beam_progress_printer(10.0, 10.0);
    const auto r = io::run_beam_case(c, beam, std::ref(printer));
    print_summary(c, beam, r);
    if (!csv_path.empty()) io::write_beam_csv(c, beam, r, csv_path);
    if (!vtk_dir.empty()) write_vtk(vtk_dir, c, beam, r);
  } catch (const azimuth::error& e) {
    std::fprintf(stderr, "beam: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "beam: %s\n", e.what());
    return 1;
  }
  return 0;
}

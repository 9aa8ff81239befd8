// rotor: runs any rotor from a case file (TOML, docs/rotor_cases.md) to its periodic, trimmed
// state; one CSV row per revolution, a summary on stdout whose last line is the result.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "azimuth/case/run.hpp"
#include "azimuth/io/csv.hpp"
#include "azimuth/io/output_path.hpp"
#include "azimuth/io/rotor_case_reader.hpp"
#include "azimuth_examples/cli_exit.hpp"
#include "azimuth_examples/data_dir.hpp"

using namespace azimuth;

namespace {

const std::vector<std::string> csv_columns{"revolution",
                                           "ct",
                                           "cq",
                                           "cp",
                                           "ct_over_sigma",
                                           "figure_of_merit",
                                           "collective_deg",
                                           "cyclic_cos_deg",
                                           "cyclic_sin_deg",
                                           "beta0_deg",
                                           "a1_deg",
                                           "b1_deg",
                                           "hub_fx",
                                           "hub_fy",
                                           "hub_fz",
                                           "hub_mx",
                                           "hub_my",
                                           "hub_mz",
                                           "converged"};

std::vector<std::string> csv_row(const trim_revolution& r) {
  const auto& s = r.summary;
  const auto flap = s.flap();
  return {std::to_string(s.revolution),
          io::field(s.ct, 9),
          io::field(s.cq, 9),
          io::field(s.cp, 9),
          io::field(s.ct_over_sigma, 9),
          io::field(s.figure_of_merit, 7),
          io::field(rad_to_deg(r.control.collective), 8),
          io::field(rad_to_deg(r.control.a1_cyclic), 8),
          io::field(rad_to_deg(r.control.b1_cyclic), 8),
          io::field(rad_to_deg(flap.beta0), 8),
          io::field(rad_to_deg(flap.a1), 8),
          io::field(rad_to_deg(flap.b1), 8),
          io::field(s.hub_force.x(), 8),
          io::field(s.hub_force.y(), 8),
          io::field(s.hub_force.z(), 8),
          io::field(s.hub_moment.x(), 8),
          io::field(s.hub_moment.y(), 8),
          io::field(s.hub_moment.z(), 8),
          r.converged ? "1" : "0"};
}

// --progress: one line per revolution on stderr with the step, time per step and an ETA bound
// for the periodic solve under way.
class progress_line {
 public:
  progress_line(int steps_per_revolution, int max_revolutions)
      : spr_(steps_per_revolution), max_(max_revolutions), t0_(clock::now()) {}
  void operator()(const trim_revolution& r) {
    if (r.solve != solve_) {
      solve_ = r.solve;
      in_solve_ = 0;
    }
    ++in_solve_;
    const long steps = static_cast<long>(r.summary.revolution) * spr_;
    const double el = std::chrono::duration<double>(clock::now() - t0_).count();
    const double per = el / static_cast<double>(steps);
    const double eta = per * spr_ * std::max(0, max_ - in_solve_);
    std::string phase = r.iteration == 0 ? "initial" : "iteration " + std::to_string(r.iteration);
    if (r.jacobian_column > 0) phase += ", Jacobian column " + std::to_string(r.jacobian_column);
    const auto f = r.summary.flap();
    std::fprintf(stderr,
                 "rev %4d  step %7ld  solve %d (%s)  %.3f ms/step  ETA <= %.1f s (this solve)  "
                 "CT/sigma %.5f  beta0 %.3f a1 %.3f b1 %.3f deg%s\n",
                 r.summary.revolution, steps, r.solve, phase.c_str(), 1e3 * per, eta,
                 r.summary.ct_over_sigma, rad_to_deg(f.beta0), rad_to_deg(f.a1), rad_to_deg(f.b1),
                 r.periodic ? "  periodic" : "");
  }

 private:
  using clock = std::chrono::steady_clock;
  int spr_, max_;
  clock::time_point t0_;
  int solve_ = 0, in_solve_ = 0;
};

}  // namespace

int main(int argc, char** argv) {
  std::string case_file, csv, restart_to, restart_from, data = azimuth_examples::default_data_dir();
  std::vector<std::string> sets;
  bool progress = false;
  CLI::App app{
      "rotor: runs any rotor from a case file (TOML; keys in docs/rotor_cases.md) to its "
      "periodic, trimmed state. The last stdout line is\n"
      "  CT <v> CQ <v> CT/sigma <v> FM <v> beta0 <v> a1 <v> b1 <v> converged <yes|no>\n"
      "(angles in deg). Exit status 0: converged, 3: not converged, 1: error, 2: usage."};
  app.add_option("case", case_file, "the case file (TOML)")->required();
  app.add_option("--set", sets,
                 "override a key of the case, KEY=VALUE with a TOML value (repeatable), e.g. "
                 "--set controls.collective_deg=9 --set wake.model=pitt_peters");
  app.add_option("--csv", csv,
                 "one row per revolution: revolution, ct, cq, cp, ct_over_sigma, "
                 "figure_of_merit, controls, flapping [deg], hub loads (H) [N, N m], converged");
  app.add_option("--restart", restart_to,
                 "write the whole state (blades, wake, trim, time) to FILE at the end, to resume "
                 "from with --from");
  app.add_option("--from", restart_from,
                 "start from the state of a restart file written by --restart of the same case "
                 "(time and revolution count continue; numerics.max_revolutions counts this "
                 "run's own revolutions)");
  app.add_flag("--progress", progress,
               "one line per revolution on stderr (step, time per step, ETA)");
  app.add_option("--data", data,
                 "directory searched for relative file names after the case file's own")
      ->capture_default_str();
  if (const auto rc = azimuth_examples::parse_command_line(app, argc, argv)) return *rc;

  try {
    io::rotor_case_options opt;
    opt.overrides = sets;
    if (!data.empty()) opt.data_dirs.emplace_back(data);
    const rotor_case c = io::read_rotor_case(case_file, opt);
    io::require_distinct_output(csv, {case_file, restart_from}, "--csv");
    io::require_distinct_output(restart_to, {case_file, csv}, "--restart");

    for (const auto& n : c.notes) std::fprintf(stderr, "rotor: note: %s\n", n.c_str());
    const int spr = c.settings.steps_per_revolution;
    std::printf("rotor: %s (%s)\n", c.title.c_str(), c.source.c_str());
    std::printf("  data directory: %s\n", data.empty() ? "(none)" : data.c_str());
    std::printf("  %d blades (%s), R = %g m, wake %s, trim %s, %d steps/rev%s\n", c.blades,
                std::string(to_string(c.blade.kind())).c_str(), c.blade.planform().radius,
                std::string(info(c.wake.kind).name).c_str(),
                std::string(to_string(c.trim.target)).c_str(), spr,
                restart_from.empty() ? "" : (", from " + restart_from).c_str());
    std::fflush(stdout);

    // the CSV is opened only once the case is known to be valid
    std::optional<io::csv_writer> out;
    if (!csv.empty()) out.emplace(csv, csv_columns);
    progress_line line(spr, c.trim.periodic.max_revolutions);
    const auto t0 = std::chrono::steady_clock::now();
    run_options ro;
    ro.on_revolution = [&](const trim_revolution& r) {
      if (out) out->write_row(csv_row(r));
      if (progress) line(r);
    };
    ro.restart_from = restart_from;
    ro.restart_to = restart_to;
    const auto res = run_rotor_case(c, ro);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    const auto& tr = res.trim;
    const auto& s = tr.last;
    std::printf(
        "  sigma = %.5f; %d revolutions in %d periodic solves, %d Newton iterations, "
        "%d finite-difference Jacobians, %.2f s\n",
        res.solidity, tr.revolutions, tr.periodic_solves, tr.iterations, tr.jacobians, wall);
    std::printf(
        "  controls: collective %.4f deg, cyclic_cos (A1) %.4f deg, cyclic_sin (B1) %.4f "
        "deg\n",
        rad_to_deg(tr.control.collective), rad_to_deg(tr.control.a1_cyclic),
        rad_to_deg(tr.control.b1_cyclic));
    std::printf("  hub force (H) %.6g %.6g %.6g N, hub moment (H) %.6g %.6g %.6g N m, CP %.6g\n",
                s.hub_force.x(), s.hub_force.y(), s.hub_force.z(), s.hub_moment.x(),
                s.hub_moment.y(), s.hub_moment.z(), s.cp);
    std::printf("  periodic %s, trimmed %s\n", tr.periodic ? "yes" : "no",
                tr.trimmed ? "yes" : "no");
    for (const auto& f : res.failed_checks)
      std::printf("  NOT a valid result: %s\n", f.what.c_str());
    if (!restart_to.empty()) std::printf("  state written to %s\n", restart_to.c_str());
    const auto f = s.flap();
    std::printf("CT %.6g CQ %.6g CT/sigma %.6g FM %.4f beta0 %.4f a1 %.4f b1 %.4f converged %s\n",
                s.ct, s.cq, s.ct_over_sigma, s.figure_of_merit, rad_to_deg(f.beta0),
                rad_to_deg(f.a1), rad_to_deg(f.b1), res.converged ? "yes" : "no");
    return res.converged ? 0 : 3;
  } catch (const azimuth::error& e) {
    std::fprintf(stderr, "rotor: error: %s\n", e.what());
    return 1;
  }
}

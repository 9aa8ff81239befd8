// harris: the Harris (1972) CH-47C articulated model rotor, 17 test points; runs the points and
// writes the results (tables on stdout, CSV files). Plots: scripts/plot_harris.py (scripts/demo).
#include <CLI/CLI.hpp>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <map>
#include <optional>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "azimuth/airfoil/airfoil.hpp"
#include "azimuth/case/rotor_view.hpp"
#include "azimuth/io/output_path.hpp"
#include "azimuth/io/vtk.hpp"
#include "azimuth/solver/observers.hpp"
#include "azimuth_examples/cli_exit.hpp"
#include "azimuth_examples/data_dir.hpp"
#include "azimuth_examples/harris_rotor.hpp"

using namespace azimuth;

namespace {

/// The command line of the harris driver: how the points are flown (harris::run_settings) and
/// what is written.
struct options {
  std::string wake = "drees";
  std::string trim = "thrust";
  std::string sweep = "all";
  std::vector<std::string> cases;  // SWEEP:N
  int revs = 80;
  int steps_per_rev = 36;
  int stations = 24;
  std::string csv, history, time_history;
  std::string data = azimuth_examples::default_data_dir();
  bool progress = false;
  bool tip_loss = false;
  int threads = 0;
  // free vortex particle wake (--wake vpm)
  double deg_per_step = 10;  // azimuth per time step [deg] (docs/free_wake.md, convergence)
  wake::vortex_particles_params vpm = harris::run_settings::default_particles();
  double removal_radii = 3;         // remove particles farther than this many radii from the hub
  double density_ramp_revs = 0;     // smooth start: density ramp [rev]
  double inboard_cutoff_radii = 0;  // no shedding inboard of this fraction of R ...
  double inboard_cutoff_revs = 0;   // ... during the first this many revolutions
  double tolerance_deg = 0;         // periodicity tolerance [deg]; 0: 0.002 (frozen) or 0.02 (vpm)
  int average_revs = 0;  // vpm: periodicity on means of windows of N revs; 0: 5 in hover, else 1
  std::string vtk;
  int vtk_every = 0;
  bool vpm_double = false;
  std::string evaluator = "direct";  // faster than the tree at <= 40k particles (free_wake.md)
  // blade model: rigid hinged (default) or elastic hinged (Hodges beam)
  std::string blade = "rigid";
  double beam_stiffness_scale = 1;  // factor on the elastic blade's assumed stiffnesses
  int beam_elements = 16;
};

using point = harris::point_result;

// How the points are flown (the case layer's settings) from the command line.
harris::run_settings settings_of(const options& o) {
  harris::run_settings rs;
  rs.stations = o.stations;
  rs.trim = o.trim == "thrust";
  rs.max_revolutions = o.revs;
  rs.progress = o.progress;
  if (o.tolerance_deg > 0) rs.harmonic_tolerance = deg_to_rad(o.tolerance_deg);
  rs.blade = o.blade == "beam" ? blade_kind::beam : blade_kind::rigid;
  rs.stiffness_scale = o.beam_stiffness_scale;
  rs.elements = o.beam_elements;
  rs.wake = *parse_wake_kind(o.wake);
  rs.tip_loss = o.tip_loss;
  if (o.wake == "vpm") {
    rs.steps_per_revolution = static_cast<int>(std::lround(360.0 / o.deg_per_step));
    rs.particles = o.vpm;
    rs.removal_radii = o.removal_radii;
    rs.inboard_cutoff_radii = o.inboard_cutoff_radii;
    rs.inboard_cutoff_revs = o.inboard_cutoff_revs;
    rs.double_precision = o.vpm_double;
    rs.tree = o.evaluator == "tree";
    rs.density_ramp_revs = o.density_ramp_revs;
    rs.averaging_revolutions = o.average_revs;
  } else {
    rs.steps_per_revolution = o.steps_per_rev;
  }
  return rs;
}

// One test point: its rotor case, then the runner, with the step observers of the command line
// (time history, VTK of the wake, the free wake's progress line).
point run_case(const harris::test_case& c, const options& o, const airfoil::table& foil) {
  const harris::run_settings rs = settings_of(o);
  const rotor_case k = harris::make_case(c, foil, rs);
  const std::string tag = c.sweep + "_" + std::to_string(c.index);
  const bool blade_beam = rs.blade == blade_kind::beam;
  std::optional<time_history_writer> th;
  if (!o.time_history.empty())
    th.emplace(o.time_history + "_" + tag + ".csv", harris::blades,
               blade_beam ? std::span<const observable_info>(blade::elastic_blade::observables)
                          : std::span<const observable_info>(blade::rigid_hinged::observables));
  std::optional<io::vtk_series> vtk;
  if (!o.vtk.empty()) vtk.emplace(o.vtk, "harris_" + tag);
  const int n = rs.steps_per_revolution;
  const long total = static_cast<long>(o.revs + 1) * n;
  const bool free_wake = rs.wake == wake_kind::vpm;
  const auto t0 = std::chrono::steady_clock::now();
  return harris::run_point(k, c, [&](const rotor_view& s) {
    if (th) (*th)(s);
    if (vtk && o.vtk_every > 0 && s.step_index() % o.vtk_every == 0) s.write_vtk(*vtk);
    if (free_wake && o.progress && s.step_index() % std::max(1, n / 4) == 0) {
      const double el =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double per = el / static_cast<double>(s.step_index());
      std::fprintf(stderr,
                   "%s:%d  rev %ld  step %ld  particles %zu  %.1f ms/step  ETA <= %.0f s  "
                   "(circulation: %.1f iterations per solve, %ld unconverged)\n",
                   c.sweep.c_str(), c.index, s.step_index() / n + 1, s.step_index(),
                   s.particle_count(), 1e3 * per, per * static_cast<double>(total - s.step_index()),
                   s.coupling().evaluations
                       ? double(s.coupling().iterations) / double(s.coupling().evaluations)
                       : 0.0,
                   s.coupling().unconverged);
    }
  });
}

std::vector<harris::test_case> select(const std::vector<harris::test_case>& all, const options& o) {
  std::vector<harris::test_case> out;
  std::vector<std::pair<std::string, int>> wanted;
  for (const auto& v : o.cases) {
    // SWEEP:N with N a whole positive number, nothing after it ("collective:1.5" and
    // "collective:1abc" are errors, not collective:1)
    const auto colon = v.find(':');
    int n = 0;
    bool whole = false;
    if (colon != std::string::npos) {
      const char* first = v.data() + colon + 1;
      const char* last = v.data() + v.size();
      const auto r = std::from_chars(first, last, n);
      whole = r.ec == std::errc{} && r.ptr == last && first != last;
    }
    if (colon == std::string::npos || !whole || n <= 0)
      throw CLI::ValidationError("--case",
                                 "takes SWEEP:N with N a whole number >= 1, got '" + v + "'");
    const std::string s = v.substr(0, colon);
    const bool found = std::any_of(all.begin(), all.end(),
                                   [&](const auto& c) { return c.sweep == s && c.index == n; });
    if (!found) throw CLI::ValidationError("--case", "no test point " + v);
    wanted.emplace_back(s, n);
  }
  for (const auto& c : all) {
    bool take = wanted.empty() && (o.sweep == "all" || o.sweep == c.sweep);
    for (const auto& [s, n] : wanted) take = take || (s == c.sweep && n == c.index);
    if (take) out.push_back(c);
  }
  return out;
}

/// The results file, one row per test point, written as each point finishes (a long sweep that
/// is stopped keeps the points it finished; rows follow the order of completion).
io::csv_writer open_results(const std::string& path) {
  return io::csv_writer(
      path, {"sweep",     "case",   "mu",      "shaft_deg",    "theta75_deg",  "ct_over_sigma",
             "beta0_deg", "a1_deg", "b1_deg",  "beta1c_deg",   "beta1s_deg",   "alpha_tpp_deg",
             "lag0_deg",  "ct",     "cq",      "flap_min_deg", "flap_max_deg", "revolutions",
             "converged", "wake",   "seconds", "blade"});
}

void write_result(io::csv_writer& w, const point& r, const options& o) {
  const auto f = r.flap();
  const auto& last = r.last();
  const auto* flap = last.find(observable_role::flapping);
  w.write_row({r.c.sweep,
               std::to_string(r.c.index),
               io::field(r.c.mu, 5),
               io::field(r.c.shaft_deg, 5),
               io::field(r.theta75_deg, 6),
               io::field(r.ct_over_sigma, 6),
               io::field(rad_to_deg(f.beta0), 6),
               io::field(rad_to_deg(f.a1), 6),
               io::field(rad_to_deg(f.b1), 6),
               io::field(rad_to_deg(f.beta1c()), 6),
               io::field(rad_to_deg(f.beta1s()), 6),
               io::field(r.c.shaft_deg + rad_to_deg(f.a1), 6),
               io::field(rad_to_deg(last.lag().beta0), 6),
               io::field(last.ct, 6),
               io::field(last.cq, 6),
               io::field(rad_to_deg(flap ? flap->min : 0.0), 6),
               io::field(rad_to_deg(flap ? flap->max : 0.0), 6),
               std::to_string(r.run.trim.revolutions),
               r.run.converged ? "1" : "0",
               o.wake,
               io::field(r.seconds, 4),
               o.blade});
}

void print_tables(const std::vector<point>& results, const options& o) {
  std::printf(
      "Harris (1972) CH-47C model rotor, %s, wake %s, trim %s\n",
      o.blade == "beam"
          ? ("elastic hinged blades (stiffness x " + std::to_string(o.beam_stiffness_scale) + ")")
                .c_str()
          : "rigid hinged blades",
      o.wake.c_str(), o.trim == "thrust" ? "to measured thrust" : "none (measured collective)");
  std::printf("%-10s %2s %6s %7s %8s %8s %7s %7s %7s %8s %5s %s\n", "sweep", "#", "mu", "shaft",
              "theta75", "CT/sig", "beta0", "a1", "b1", "a_tpp", "revs", "conv");
  for (const auto& r : results) {
    const auto f = r.flap();
    std::printf("%-10s %2d %6.4f %7.3f %8.3f %8.5f %7.3f %7.3f %7.3f %8.3f %5d %s\n",
                r.c.sweep.c_str(), r.c.index, r.c.mu, r.c.shaft_deg, r.theta75_deg, r.ct_over_sigma,
                rad_to_deg(f.beta0), rad_to_deg(f.a1), rad_to_deg(f.b1),
                r.c.shaft_deg + rad_to_deg(f.a1), r.run.trim.revolutions,
                r.run.converged ? "yes" : "NO");
  }
  for (const auto& r : results) {
    for (const auto& fc : r.run.failed_checks)
      std::printf("%s:%d: not converged: %s\n", r.c.sweep.c_str(), r.c.index, fc.what.c_str());
    if (r.run.averaged_revolutions > 1) {
      // the standard deviations of the flap angle's mean and harmonics (those of a1 and b1 are
      // those of its cos and sin coefficients)
      const auto* sd = r.run.scatter.find(observable_role::flapping);
      const analysis::harmonics h = sd ? sd->h : analysis::harmonics{};
      std::printf(
          "%s:%d: means of the last %d revolutions; scatter (1 sd) beta0 %.3f a1 %.3f "
          "b1 %.3f deg, CT/sigma %.5f\n",
          r.c.sweep.c_str(), r.c.index, r.run.averaged_revolutions, rad_to_deg(h.mean),
          rad_to_deg(h.cos), rad_to_deg(h.sin), r.ct_over_sigma_scatter);
    }
  }
  const auto cmp = harris::compare_collective(results, o.data);
  if (cmp.rows.empty()) return;
  std::printf("\nCollective sweep vs Harris (measured) and SMARTROTOR (thesis), deg\n");
  std::printf("%8s | %7s %7s %7s | %7s %7s %7s | %7s %7s %7s\n", "theta75", "beta0", "a1", "b1",
              "H.beta0", "H.a1", "H.b1", "S.beta0", "S.a1", "S.b1");
  for (const auto& row : cmp.rows)
    std::printf("%8.3f | %7.3f %7.3f %7.3f | %7.3f %7.3f %7.3f | %7.3f %7.3f %7.3f\n",
                row.theta75_deg, row.model.beta0, row.model.a1, row.model.b1, row.harris.beta0,
                row.harris.a1, row.harris.b1, row.smartrotor.beta0, row.smartrotor.a1,
                row.smartrotor.b1);
  std::printf("RMS error vs Harris   azimuth (%s): beta0 %.2f  a1 %.2f  b1 %.2f deg\n",
              o.wake.c_str(), cmp.model.beta0, cmp.model.a1, cmp.model.b1);
  std::printf("RMS error vs Harris   SMARTROTOR:    beta0 %.2f  a1 %.2f  b1 %.2f deg\n",
              cmp.smartrotor.beta0, cmp.smartrotor.a1, cmp.smartrotor.b1);
}

}  // namespace

int main(int argc, char** argv) {
  options o;
  CLI::App app{
      "harris: the Harris (1972) CH-47C model rotor, 17 test points (rigid hinged "
      "blades), trimmed to the measured thrust and run to a periodic state"};
  // a number > 0 and finite, said plainly (CLI::PositiveNumber prints its 309-digit range)
  const CLI::Validator positive_finite(
      [](std::string& v) -> std::string {
        double x = 0;
        const auto r = std::from_chars(v.data(), v.data() + v.size(), x);
        if (r.ec != std::errc{} || r.ptr != v.data() + v.size()) return "not a number: " + v;
        if (!(std::isfinite(x) && x > 0)) return "must be a finite number > 0, got " + v;
        return {};
      },
      "NUMBER > 0");
  std::vector<std::string> wakes;
  for (const auto& w : wake_kinds) wakes.emplace_back(w.name);
  app.add_option("--wake", o.wake, "inflow model")
      ->check(CLI::IsMember(wakes))
      ->capture_default_str();
  app.add_option("--trim", o.trim,
                 "thrust: trim collective to the measured CT/sigma; none: fly "
                 "the measured collective")
      ->check(CLI::IsMember({"thrust", "none"}))
      ->capture_default_str();
  app.add_option("--sweep", o.sweep, "which sweep to run")
      ->check(CLI::IsMember({"collective", "advance", "shaft", "all"}))
      ->capture_default_str();
  app.add_option("--case", o.cases, "one test point SWEEP:N (repeatable), e.g. collective:4");
  app.add_option("--revs", o.revs, "maximum revolutions per point")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_option("--steps-per-rev", o.steps_per_rev, "time steps per revolution")
      ->check(CLI::Range(8, 100000))
      ->capture_default_str();
  app.add_option("--stations", o.stations, "aerodynamic stations per blade")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app.add_option("--csv", o.csv, "results, one row per test point");
  app.add_option("--history", o.history, "flap angle of blade 1 over one more revolution");
  app.add_option("--time-history", o.time_history,
                 "per point, every step: PREFIX_<sweep>_<case>.csv");
  app.add_option("--data", o.data, "directory of the Harris data and airfoil table")
      ->check(CLI::ExistingDirectory)
      ->capture_default_str();
  app.add_flag("--tip-loss", o.tip_loss, "Prandtl tip loss on the frozen inflow");
  app.add_option("--blade", o.blade,
                 "rigid: rigid hinged blades (RK4); beam: elastic hinged blades on the Hodges "
                 "beam (generalized-alpha; any --wake), assumed "
                 "stiffness in docs/elastic_blade.md")
      ->check(CLI::IsMember({"rigid", "beam"}))
      ->capture_default_str();
  app.add_option("--beam-stiffness-scale", o.beam_stiffness_scale,
                 "factor on every stiffness of the elastic blade (--blade beam)")
      ->check(positive_finite)
      ->capture_default_str();
  app.add_option("--beam-elements", o.beam_elements, "beam elements per blade (--blade beam)")
      ->check(CLI::Range(2, 1000))
      ->capture_default_str();
  app.add_flag("--progress", o.progress, "one line per revolution on stderr");
  app.add_option("--threads", o.threads, "test points run in parallel (0: all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  auto* fw = app.add_option_group("free wake", "options of --wake vpm");
  fw->add_option("--deg-per-step", o.deg_per_step, "azimuth per time step [deg] (360/D integer)")
      ->check(CLI::Range(0.5, 45.0))
      ->capture_default_str();
  fw->add_option("--particles-per-step", o.vpm.particles_per_step,
                 "particles shed per trailing-edge node and step")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  fw->add_option("--overlap", o.vpm.overlap, "particle core over particle spacing")
      ->check(CLI::Range(1.0, 10.0))
      ->capture_default_str();
  fw->add_option("--removal-radii", o.removal_radii,
                 "remove particles farther than this many radii from the hub (0: never)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  fw->add_option("--wake-start-step", o.vpm.start_step,
                 "smooth start: no wake (and no induced velocity) before this step")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  fw->add_option("--density-ramp-revs", o.density_ramp_revs,
                 "smooth start: air density ramped from 0 over this many revolutions")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  fw->add_option("--inboard-cutoff", o.inboard_cutoff_radii,
                 "start-up: no shedding inboard of this fraction of the radius ...")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  fw->add_option("--inboard-cutoff-revs", o.inboard_cutoff_revs,
                 "... during the first this many revolutions")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  fw->add_option("--relaxation", o.vpm.dynamics.relaxation,
                 "Pedrizzetti relaxation factor per step")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  fw->add_option("--tolerance-deg", o.tolerance_deg,
                 "periodicity tolerance on the harmonics [deg] (0: 0.002 frozen, 0.02 vpm)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  fw->add_option("--average-revs", o.average_revs,
                 "periodicity on the means of windows of N revolutions, the tolerances widened to "
                 "the flow's own scatter (trim_options::averaging_revolutions; 0: 5 in hover, "
                 "where the free wake never repeats exactly, 1 in forward flight)")
      ->check(CLI::Range(0, 40))
      ->capture_default_str();
  fw->add_flag("--vpm-double", o.vpm_double, "particles in double precision (default float)");
  fw->add_option("--evaluator", o.evaluator,
                 "particle sums: tree (treecode above its crossover, direct below) or direct")
      ->check(CLI::IsMember({"tree", "direct"}))
      ->capture_default_str();
  std::map<std::string, vpm::time_scheme> schemes{{"euler", vpm::time_scheme::euler},
                                                  {"rk3", vpm::time_scheme::rk3},
                                                  {"ab2", vpm::time_scheme::ab2}};
  // the default shown by name (CLI11 would print the enum's number)
  const auto name_of = [](const auto& names, auto value) {
    for (const auto& [k, v] : names)
      if (v == value) return k;
    return std::string("?");
  };
  fw->add_option("--particle-integrator", o.vpm.dynamics.integrator, "time scheme of the particles")
      ->transform(CLI::CheckedTransformer(schemes, CLI::ignore_case))
      ->default_str(name_of(schemes, o.vpm.dynamics.integrator));
  std::map<std::string, vpm::stretching_scheme> stretch{
      {"none", vpm::stretching_scheme::none},
      {"classic", vpm::stretching_scheme::classic},
      {"transposed", vpm::stretching_scheme::transposed}};
  fw->add_option("--stretching", o.vpm.dynamics.stretching, "vortex stretching of the particles")
      ->transform(CLI::CheckedTransformer(stretch, CLI::ignore_case))
      ->default_str(name_of(stretch, o.vpm.dynamics.stretching));
  fw->add_option("--vtk", o.vtk, "write the wake for ParaView into DIR (.vtp files and a .pvd)");
  fw->add_option("--vtk-every", o.vtk_every, "VTK output every N steps (with --vtk)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  if (const auto rc = azimuth_examples::parse_command_line(app, argc, argv)) return *rc;

  try {
    if (o.wake == "vpm") {
      const double n = 360.0 / o.deg_per_step;
      if (!(std::abs(n - std::round(n)) <= 1e-9))
        throw CLI::ValidationError("--deg-per-step", "360 / D must be an integer, got D = " +
                                                         std::to_string(o.deg_per_step));
      if (!o.vtk.empty() && o.vtk_every == 0) o.vtk_every = static_cast<int>(std::round(n));
    }
    for (const auto& [out, option] : {std::pair{o.csv, "--csv"}, std::pair{o.history, "--history"}})
      io::require_distinct_output(out, {o.data + "/harris_conditions.csv", o.data + "/23573.cld"},
                                  option);
    const auto all = harris::read_conditions(o.data + "/harris_conditions.csv");
    const auto cases = select(all, o);
    const airfoil::table foil(airfoil::read_cld(o.data + "/23573.cld"));

    std::vector<point> results(cases.size());
    std::vector<std::exception_ptr> errors(cases.size());
    std::optional<io::csv_writer> csv, history;
    if (!o.csv.empty()) csv.emplace(open_results(o.csv));
    if (!o.history.empty())
      history.emplace(o.history, std::vector<std::string>{"sweep", "case", "psi_deg", "beta_deg"});
    const auto t0 = std::chrono::steady_clock::now();
    int nthreads = 1;
#ifdef _OPENMP
    nthreads = o.threads > 0 ? o.threads : omp_get_max_threads();
    omp_set_max_active_levels(1);  // a point's own parallel regions run serially inside
#endif
    nthreads = std::min<int>(nthreads, static_cast<int>(std::max<std::size_t>(cases.size(), 1)));
#pragma omp parallel for schedule(dynamic, 1) num_threads(nthreads)
    for (std::size_t i = 0; i < cases.size(); ++i) {
      try {
        results[i] = run_case(cases[i], o, foil);
#pragma omp critical(harris_output)
        {
          const auto& r = results[i];
          if (csv) write_result(*csv, r, o);
          if (history)
            for (const auto& [psi, beta] : r.history)
              history->write_row(
                  {r.c.sweep, std::to_string(r.c.index), io::field(psi, 6), io::field(beta, 7)});
          if (o.progress || csv)
            std::fprintf(stderr, "[%zu/%zu] %s:%d  %d revs  %s  %.3f s\n", i + 1, cases.size(),
                         cases[i].sweep.c_str(), cases[i].index, r.run.trim.revolutions,
                         r.run.converged ? "converged" : "NOT converged", r.seconds);
        }
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
    for (auto& e : errors)
      if (e) std::rethrow_exception(e);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

    print_tables(results, o);
    double cpu = 0;
    for (const auto& r : results) cpu += r.seconds;
    std::printf("\n%zu points in %.3f s wall (%d threads), %.3f s summed over points\n",
                results.size(), wall, nthreads, cpu);
    const bool all_converged =
        std::all_of(results.begin(), results.end(), [](const auto& r) { return r.run.converged; });
    return all_converged ? 0 : 3;
  } catch (const CLI::Error& e) {
    return azimuth_examples::cli_exit(app, e);
  } catch (const azimuth::error& e) {
    std::fprintf(stderr, "harris: error: %s\n", e.what());
    return 1;
  }
}

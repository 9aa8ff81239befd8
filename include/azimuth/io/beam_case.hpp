// Beam case files (TOML): reader, runner and CSV writer of the `beam` driver (docs/beam_cases.md).
#pragma once

#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "azimuth/blade/hodges_beam/hodges_beam.hpp"
#include "azimuth/blade/hodges_beam/modal.hpp"
#include "azimuth/core/error.hpp"

namespace azimuth::io {

/// A beam case: the model and what to run (the keys of docs/beam_cases.md).
struct beam_case {
  enum class analysis_kind { static_analysis, modal, transient };
  std::string path;  ///< file it was read from (for messages)
  std::string title;
  analysis_kind analysis = analysis_kind::static_analysis;
  blade::hodges_beam_params params;
  std::vector<double> load_factors{1.0};  ///< [static] load_factors
  int modes = 8;                          ///< [modal] modes
  blade::modal_method modal_method = blade::modal_method::automatic;
  double dt = 0;                        ///< [transient] dt [s]
  int steps = 0;                        ///< [transient] steps
  bool released = false;                ///< [transient] initial = "released"
  int output_every = 1;                 ///< [transient] output_every (VTK files)
  blade::newton_settings newton;        ///< [solver]
  blade::transient_settings transient;  ///< [transient] rho_inf, [solver]
  /// 1-based line of every key read ("section.EA", "segment[1].end", ...) and of every table.
  std::map<std::string, std::size_t> lines;
  /// TOML key of each entry of params.sections ("section", "segment[2].section").
  std::vector<std::string> section_keys;

  /// Line of a parameter path, or of its closest parent found (1 if none).
  std::size_t line_of(const std::string& key) const {
    std::string k = key;
    for (;;) {
      if (auto it = lines.find(k); it != lines.end()) return it->second;
      const auto dot = k.find_last_of(".[");
      if (dot == std::string::npos || dot == 0) return 1;
      k = k.substr(0, dot);
    }
  }
  /// Rethrows a parameter_error of the model as a file_error at the parameter's line (the
  /// analyses' own parameters, e.g. "dt", at their key's: "transient.dt").
  [[noreturn]] void rethrow(const parameter_error& e) const {
    std::string p = e.parameter();
    if (const auto comma = p.find(','); comma != std::string::npos) p = p.substr(0, comma);
    if (p == "dt" || p == "rho_inf") p = "transient." + p;
    if (p == "load_factor") p = "static.load_factors";
    if (p.rfind("section[", 0) == 0) {  // the model numbers sections; the file names them
      const auto close = p.find(']');
      const std::size_t k = std::stoul(p.substr(8, close - 8));
      if (k < section_keys.size()) p = section_keys[k] + p.substr(close + 1);
    }
    // "file:line: key: why", the reader's style (the model's "invalid parameter 'name': " off)
    std::string why = e.what();
    const std::string prefix = "invalid parameter '" + e.parameter() + "': ";
    if (why.rfind(prefix, 0) == 0) why = why.substr(prefix.size());
    throw file_error(path, line_of(p), p + ": " + why);
  }
};

/// Parses a case from TOML text; `path` names it in messages. Throws file_error (file, line,
/// key) for a syntax error, an unknown key, a wrong type, a missing section or a bad value.
AZIMUTH_BEAM_DECL beam_case parse_beam_case(std::string_view text, const std::string& path);

/// Reads a case file (file_error if it cannot be read or is malformed).
AZIMUTH_BEAM_DECL beam_case read_beam_case(const std::string& path);

/// The beam of a case; a model error (zero-length segment, ...) becomes a file_error at the
/// offending key's line.
AZIMUTH_BEAM_DECL blade::hodges_beam make_beam(const beam_case& c);

/// One output sample of a transient run: the tip and the energies.
struct beam_sample {
  double t = 0;
  vec3 tip_displacement = vec3::Zero(), tip_rotation = vec3::Zero();
  double kinetic_energy = 0, strain_energy = 0, work = 0;
};

/// What a case run produced.
struct beam_case_result {
  std::vector<double> factors;                    ///< static: the factors solved
  std::vector<blade::hodges_beam::state> states;  ///< static: per factor; transient: VTK frames
  std::vector<double> state_times;                ///< transient: time of each stored state
  blade::hodges_beam::state steady;               ///< modal / transient: the starting state
  std::vector<blade::beam_mode> modes;            ///< modal
  std::vector<beam_sample> history;               ///< transient: every step, t = 0 first
  int newton_iterations = 0;                      ///< total, all solves and steps
};

/// Where a transient run is, for progress reports: after `step` of `steps` steps, at time
/// `time` [s], `elapsed` [s] of wall-clock time since the first step began.
struct beam_progress {
  long step = 0, steps = 0;
  double time = 0;
  double elapsed = 0;
};
/// Called after every transient step (cheap: the printer decides how often to print).
using beam_progress_fn = std::function<void(const beam_progress&)>;

/// "step 1200 / 100000 (1.2 %), t = 0.012 s, 0.13 ms per step, ETA 12.9 s" for a progress line.
inline std::string format_progress(const beam_progress& p) {
  const auto seconds = [](double s) {
    char b[32];
    if (s < 120)
      std::snprintf(b, sizeof b, "%.3g s", s);
    else if (s < 7200)
      std::snprintf(b, sizeof b, "%.1f min", s / 60);
    else
      std::snprintf(b, sizeof b, "%.1f h", s / 3600);
    return std::string(b);
  };
  const double per_step = p.step > 0 ? p.elapsed / static_cast<double>(p.step) : 0.0;
  char b[160];
  std::snprintf(
      b, sizeof b, "step %ld / %ld (%.1f %%), t = %.6g s, %.3g ms per step, ETA ", p.step, p.steps,
      p.steps > 0 ? 100.0 * static_cast<double>(p.step) / static_cast<double>(p.steps) : 100.0,
      p.time, 1e3 * per_step);
  return b + seconds(per_step * static_cast<double>(p.steps - p.step));
}

/// Prints progress lines (format_progress, prefixed "beam: ") to `out`: every `interval` seconds
/// of wall-clock time once the run has lasted `first_after` seconds, and at the last step if it
/// printed any. The driver's default (10 s, 10 s) keeps short runs silent and shows long ones;
/// `--progress` is (1 s, 0 s).
class beam_progress_printer {
 public:
  explicit beam_progress_printer(double interval = 10, double first_after = 10,
                                 std::FILE* out = stderr)
      : interval_(interval), next_(first_after), out_(out) {}
  void operator()(const beam_progress& p) {
    const bool last = p.step == p.steps && printed_;
    if (p.elapsed < next_ && !last) return;
    std::fprintf(out_, "beam: %s\n", format_progress(p).c_str());
    std::fflush(out_);
    printed_ = true;
    next_ = p.elapsed + interval_;
  }

 private:
  double interval_, next_;
  std::FILE* out_;
  bool printed_ = false;
};

/// Runs a case as the driver does: static at each load factor; modal about the steady state
/// under the loads; transient from rest (loads on at t = 0) or released (from the loaded steady
/// state, loads off at t = 0), calling `progress` (if set) after every step. A model error is a
/// file_error at the key's line; a solve that fails is a divergence_error naming the case, the
/// load factor or the step, and what to try.
AZIMUTH_BEAM_DECL beam_case_result run_beam_case(const beam_case& c, const blade::hodges_beam& beam,
                                                 const beam_progress_fn& progress);
/// run_beam_case without progress reports.
inline beam_case_result run_beam_case(const beam_case& c, const blade::hodges_beam& beam) {
  return run_beam_case(c, beam, beam_progress_fn{});
}

/// Writes the CSV of a case run (columns in docs/beam_cases.md): static one row per node per
/// load factor, modal one row per mode (rigid ones first, with kind and dominant motion),
/// transient one row per step (the tip).
AZIMUTH_BEAM_DECL void write_beam_csv(const beam_case& c, const blade::hodges_beam& beam,
                                      const beam_case_result& r, const std::string& path);

}  // namespace azimuth::io

#if !defined(AZIMUTH_BEAM_SEPARATE_COMPILATION)
#include "azimuth/io/detail/beam_case.hxx"
#endif

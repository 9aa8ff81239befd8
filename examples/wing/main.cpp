// wing: a fixed wing in steady translation through the free vortex particle wake (thin-airfoil
// sections, 2 pi), impulsively started; prints CL and CDi at the end.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>
#include <string>

#include "azimuth/io/csv.hpp"
#include "azimuth_examples/cli_exit.hpp"
#include "azimuth_examples/wing.hpp"

using namespace azimuth;

int main(int argc, char** argv) {
  wing::wing_case w;
  std::string csv;
  CLI::App app{
      "wing: a fixed wing in steady translation through the free vortex particle wake; "
      "last line: CL <value> CDi <value>"};
  app.add_option("--planform", w.planform, "planform")
      ->check(CLI::IsMember({"rectangular", "elliptic"}))
      ->capture_default_str();
  app.add_option("--aspect-ratio", w.aspect_ratio, "b^2 / S")
      ->check(CLI::Range(1.0, 100.0))
      ->capture_default_str();
  app.add_option("--alpha-deg", w.alpha_deg, "angle of attack [deg]")
      ->check(CLI::Range(-20.0, 20.0))
      ->capture_default_str();
  app.add_option("--stations", w.stations, "lifting-line strips (cosine spacing)")
      ->check(CLI::Range(4, 2000))
      ->capture_default_str();
  app.add_option("--chords", w.chords, "distance flown [mean chords]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--steps-per-chord", w.steps_per_chord, "time steps per mean chord of travel")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--overlap", w.wake.overlap, "particle core / spacing")
      ->check(CLI::Range(1.0, 10.0))
      ->capture_default_str();
  app.add_option("--particles-per-step", w.wake.particles_per_step, "sub-rows shed per step")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--csv", csv, "one row per step: step,distance_chords,cl,cdi,particles");
  if (const auto rc = azimuth_examples::parse_command_line(app, argc, argv)) return *rc;
  try {
    std::optional<io::csv_writer> out;
    if (!csv.empty())
      out.emplace(csv,
                  std::vector<std::string>{"step", "distance_chords", "cl", "cdi", "particles"});
    const auto r = wing::run_wing(w, [&](const wing::wing_sample& s, const auto&, const auto&) {
      if (out)
        out->write_row({std::to_string(s.step), io::field(s.distance_chords, 6), io::field(s.cl, 8),
                        io::field(s.cdi, 8), std::to_string(s.particles)});
    });
    std::printf(
        "%s wing, AR %g, alpha %g deg, %d stations, %g chords at %d steps per chord, %zu "
        "particles\n",
        w.planform.c_str(), w.aspect_ratio, w.alpha_deg, w.stations, w.chords, w.steps_per_chord,
        r.particles);
    std::printf("CL %.6f CDi %.7f\n", r.cl, r.cdi);
    return 0;
  } catch (const azimuth::error& e) {
    std::fprintf(stderr, "wing: error: %s\n", e.what());
    return 1;
  }
}

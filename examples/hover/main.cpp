// hover: the Harris rotor in hover (test point advance:1) with the free vortex particle wake:
// thrust, power and figure of merit against momentum theory and the frozen (uniform) inflow; the
// radial inflow against blade-element momentum theory; the tip-vortex trajectory against
// Landgrebe's generalized wake. Plots: scripts/plot_hover.py.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "azimuth/airfoil/airfoil.hpp"
#include "azimuth/case/run.hpp"
#include "azimuth/io/csv.hpp"
#include "azimuth/wake/momentum.hpp"
#include "azimuth_examples/data_dir.hpp"
#include "azimuth_examples/harris_rotor.hpp"
#include "azimuth_examples/hover.hpp"

#include "azimuth_examples/cli_exit.hpp"  // exit status 2 on a command-line error

using namespace azimuth;

int main(int argc, char** argv) {
  double deg_per_step = 10, removal_radii = 4;
  int revs = 12, stations = 24;
  std::string trim = "thrust", csv, inflow_csv, vortex_csv, vtk;
  std::string data = azimuth_examples::default_data_dir();
  bool progress = false;
  wake::vortex_particles_params wp;
  wp.particles_per_step = 2;
  CLI::App app{
      "hover: the Harris rotor in hover with the free vortex particle wake, against "
      "momentum theory, blade-element momentum theory and Landgrebe's wake"};
  app.add_option("--deg-per-step", deg_per_step, "azimuth per time step [deg]")
      ->check(CLI::Range(0.5, 45.0))
      ->capture_default_str();
  app.add_option("--particles-per-step", wp.particles_per_step, "sub-rows shed per step")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  app.add_option("--overlap", wp.overlap, "particle core over spacing")
      ->check(CLI::Range(1.0, 10.0))
      ->capture_default_str();
  app.add_option("--relaxation", wp.dynamics.relaxation, "Pedrizzetti relaxation per step")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--removal-radii", removal_radii, "remove particles beyond this many radii")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  app.add_option("--revs", revs, "revolutions of the free-wake run")
      ->check(CLI::Range(1, 10000))
      ->capture_default_str();
  app.add_option("--stations", stations, "aerodynamic stations per blade")
      ->check(CLI::Range(4, 1000))
      ->capture_default_str();
  app.add_option("--trim", trim, "thrust: trim to Harris's CT/sigma of the point; none")
      ->check(CLI::IsMember({"thrust", "none"}))
      ->capture_default_str();
  app.add_option("--csv", csv,
                 "per revolution: revolution,ct,cq,ct_over_sigma,figure_of_merit,"
                 "collective_deg,particles");
  app.add_option("--inflow", inflow_csv,
                 "radial inflow: r_over_r,lambda_vpm,lambda_bemt,"
                 "lambda_bemt_tip_loss,lambda_uniform");
  app.add_option("--tip-vortex", vortex_csv,
                 "tip vortex of blade 1: wake_age_deg,r_over_r,"
                 "z_over_r,landgrebe_r_over_r,landgrebe_z_over_r");
  app.add_option("--vtk", vtk, "write the final wake for ParaView into DIR");
  app.add_option("--data", data, "data directory")->check(CLI::ExistingDirectory);
  app.add_flag("--progress", progress, "progress on stderr");
  if (const auto rc = azimuth_examples::parse_command_line(app, argc, argv)) return *rc;
  try {
    const double n = 360.0 / deg_per_step;
    if (std::abs(n - std::round(n)) > 1e-9)
      throw CLI::ValidationError("--deg-per-step", "360 / D must be an integer");
    const airfoil::table foil(airfoil::read_cld(data + "/23573.cld"));
    const auto all = harris::read_conditions(data + "/harris_conditions.csv");
    const auto c = *std::find_if(
        all.begin(), all.end(), [](const auto& x) { return x.sweep == "advance" && x.index == 1; });
    harris::run_settings rs;
    rs.stations = stations;
    rs.steps_per_revolution = static_cast<int>(std::lround(n));
    rs.trim = trim == "thrust";

    // frozen uniform inflow (momentum theory), trimmed to the same target
    harris::run_settings rf = rs;
    rf.wake = wake_kind::uniform;
    const auto fr = harris::run_point(harris::make_case(c, foil, rf), c);

    // the free wake: a fixed-length run (the wake of hover develops for long), revolution
    // against revolution
    rs.wake = wake_kind::vpm;
    rs.particles = wp;
    rs.removal_radii = removal_radii;
    rs.averaging_revolutions = 1;
    rs.max_revolutions = revs;
    rs.harmonic_tolerance = deg_to_rad(0.02);
    rotor_case k = harris::make_case(c, foil, rs);
    k.trim.periodic.min_revolutions = revs;
    std::optional<io::csv_writer> out;
    if (!csv.empty())
      out.emplace(csv, std::vector<std::string>{"revolution", "ct", "cq", "ct_over_sigma",
                                                "figure_of_merit", "collective_deg", "particles"});
    const auto t0 = std::chrono::steady_clock::now();
    hover::inflow_average avg(stations);
    const long last_step = static_cast<long>(revs) * rs.steps_per_revolution;
    std::size_t particles = 0;
    std::vector<wake::tip_particle> tip;
    std::optional<io::vtk_series> series;
    if (!vtk.empty()) series.emplace(vtk, "hover");
    run_options ro;
    ro.on_step = [&](const rotor_view& s) {
      particles = s.particle_count();
      if (s.step_index() > static_cast<long>(revs - 1) * rs.steps_per_revolution)
        avg.add(s.snapshot(), s.control().rotor_speed(s.time()) * harris::radius);
      if (s.step_index() == last_step) {
        tip = s.tip_vortex(0);
        if (series) s.write_vtk(*series);
      }
      if (progress && s.step_index() % rs.steps_per_revolution == 0) {
        const double el =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::fprintf(stderr, "hover: rev %ld  step %ld  particles %zu  %.1f ms/step  ETA %.0f s\n",
                     s.step_index() / rs.steps_per_revolution, s.step_index(), particles,
                     1e3 * el / s.step_index(),
                     el / s.step_index() * (revs * rs.steps_per_revolution - s.step_index()));
      }
    };
    ro.on_revolution = [&](const trim_revolution& t) {
      const auto& r = t.summary;
      if (out)
        out->write_row({std::to_string(r.revolution), io::field(r.ct, 7), io::field(r.cq, 7),
                        io::field(r.ct_over_sigma, 7), io::field(r.figure_of_merit, 6),
                        io::field(rad_to_deg(r.collective), 6), std::to_string(particles)});
    };
    const auto res = run_rotor_case(k, ro);
    const auto& last = res.trim.last;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const auto& planform = k.blade.planform();
    const double sigma = geometry::solidity(planform, harris::blades);
    const double lambda_h = std::sqrt(last.ct / 2);
    std::printf(
        "Harris rotor in hover (advance:1), free vortex particle wake: %d revolutions, %.0f "
        "deg per step, %d particles per step, %zu particles, %.0f s\n",
        res.trim.revolutions, deg_per_step, wp.particles_per_step, particles, wall);
    std::printf("%-26s %10s %10s %10s %8s %10s\n", "", "CT", "CQ=CP", "CT/sigma", "FM", "theta75");
    std::printf("%-26s %10.6f %10.7f %10.5f %8.4f %10.3f\n", "free wake", last.ct, last.cq,
                last.ct_over_sigma, last.figure_of_merit, rad_to_deg(last.collective));
    std::printf("%-26s %10.6f %10.7f %10.5f %8.4f %10.3f\n", "uniform inflow (momentum)",
                fr.last().ct, fr.last().cq, fr.last().ct_over_sigma, fr.last().figure_of_merit,
                fr.theta75_deg);
    std::printf(
        "momentum theory at the free wake's CT: lambda_h = sqrt(CT/2) = %.5f, ideal "
        "induced CP = CT^1.5/sqrt2 = %.7f (sigma %.4f)\n",
        lambda_h, std::pow(last.ct, 1.5) / std::sqrt(2.0), sigma);

    // radial inflow: free wake, BEMT at the free wake's collective (with and without tip loss),
    // and the frozen uniform inflow
    const auto lam = avg.mean();
    const auto st = planform.make_stations();
    const double theta0 = res.trim.control.theta0(planform);
    const double mean_vpm = hover::area_mean(st, lam, harris::radius);
    std::printf(
        "\nradial inflow lambda_i (free wake: mean over the last revolution and the blades)\n");
    std::printf("%7s %10s %10s %12s %10s\n", "r/R", "free wake", "BEMT", "BEMT+tiploss", "uniform");
    std::optional<io::csv_writer> iw;
    if (!inflow_csv.empty())
      iw.emplace(inflow_csv, std::vector<std::string>{"r_over_r", "lambda_vpm", "lambda_bemt",
                                                      "lambda_bemt_tip_loss", "lambda_uniform"});
    std::vector<double> bemt(st.size()), bemt_f(st.size());
    for (std::size_t i = 0; i < st.size(); ++i) {
      const double x = st[i].r / harris::radius;
      const double pitch = theta0 + st[i].twist;
      bemt[i] = hover::bemt_inflow(foil, harris::blades, st[i].chord / harris::radius, x, pitch,
                                   false, harris::omega * harris::radius / harris::speed_of_sound);
      bemt_f[i] = hover::bemt_inflow(foil, harris::blades, st[i].chord / harris::radius, x, pitch,
                                     true, harris::omega * harris::radius / harris::speed_of_sound);
      const double uni = wake::momentum_inflow(fr.last().ct, 0, 0);  // uniform: momentum
      std::printf("%7.3f %10.5f %10.5f %12.5f %10.5f\n", x, lam[i], bemt[i], bemt_f[i], uni);
      if (iw)
        iw->write_row({io::field(x, 6), io::field(lam[i], 7), io::field(bemt[i], 7),
                       io::field(bemt_f[i], 7), io::field(uni, 7)});
    }
    std::printf(
        "disc-area mean: free wake %.5f, BEMT %.5f, BEMT+tip loss %.5f, momentum "
        "sqrt(CT/2) %.5f\n",
        mean_vpm, hover::area_mean(st, bemt, harris::radius),
        hover::area_mean(st, bemt_f, harris::radius), lambda_h);

    // tip vortex of blade 1 against Landgrebe
    std::optional<io::csv_writer> vw;
    if (!vortex_csv.empty())
      vw.emplace(vortex_csv, std::vector<std::string>{"wake_age_deg", "r_over_r", "z_over_r",
                                                      "landgrebe_r_over_r", "landgrebe_z_over_r"});
    const hover::landgrebe lg{last.ct, last.ct_over_sigma, harris::twist_total_deg, harris::blades};
    std::printf("\ntip vortex of blade 1 (wake age [deg], r/R, z/R; Landgrebe)\n");
    double err_r = 0, err_z = 0;
    int nerr = 0;
    for (const auto& p : tip) {
      const double age = rad_to_deg(p.age * harris::omega);
      const double r = std::hypot(p.position.x(), p.position.y()) / harris::radius;
      const double z = p.position.z() / harris::radius;
      const auto [lr, lz] = lg.at(deg_to_rad(age));
      if (vw)
        vw->write_row({io::field(age, 6), io::field(r, 6), io::field(z, 6), io::field(lr, 6),
                       io::field(lz, 6)});
      if (age <= 720) {
        err_r += sq(r - lr);
        err_z += sq(z - lz);
        ++nerr;
      }
      if (std::fmod(age + 0.5 * deg_per_step, 90.0) < deg_per_step && age <= 720)
        std::printf("%7.1f %8.4f %8.4f   %8.4f %8.4f\n", age, r, z, lr, lz);
    }
    if (nerr)
      std::printf(
          "RMS difference from Landgrebe over the first two revolutions of wake age: r/R "
          "%.4f, z/R %.4f\n",
          std::sqrt(err_r / nerr), std::sqrt(err_z / nerr));
    return 0;
  } catch (const CLI::Error& e) {
    return azimuth_examples::cli_exit(app, e);
  } catch (const azimuth::error& e) {
    std::fprintf(stderr, "hover: error: %s\n", e.what());
    return 1;
  }
}

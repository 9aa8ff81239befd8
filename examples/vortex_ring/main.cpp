// Thin-cored vortex ring of one circle of particles: translation speed vs the kernel's formula.
//
// The ring (circulation Gamma, radius R, core sigma) is discretized by N particles on one circle
// in the plane z = 0, alpha_k = Gamma (2 pi R / N) e_theta, so it travels along +z. Such a ring
// moves at the velocity its particles induce on each other, U = Gamma / (4 pi R) [ln(8 R/sigma)
// + C], where C depends only on the regularization (docs/vortex_particles.md derives it from the
// continuous line integral: C = I_g - ln 2 with I_g = lim (int_0^T g(t)/t dt - ln T)):
//   Rosenhead-Moore      C = -1
//   Winckelmans-Leonard  C = -1/2
//   Gaussian (erf)       C = gamma_E/2 - 1 - ln(2)/2 = -1.0580
// The singular kernel has no such limit (the speed grows like ln N) and is not offered.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numbers>
#include <optional>
#include <string>
#include <type_traits>

#include "azimuth/core/error.hpp"
#include "azimuth/wake/vortex_particles/dynamics.hpp"
#include "azimuth/wake/vortex_particles/kernels.hpp"
#include "azimuth/wake/vortex_particles/particle_field.hpp"
#include "azimuth_examples/cli_exit.hpp"

namespace {

using azimuth::vec3;
namespace vpm = azimuth::vpm;

struct options {
  std::string kernel = "winckelmans_leonard";
  std::string evaluator = "simd";
  double theta = 0.5;
  int order = 6;
  std::size_t tree_from = 8192;
  std::string integrator = "rk3";
  std::string stretching = "transposed";
  int particles = 100;
  double gamma = 1.0;     // circulation [m^2/s]
  double radius = 1.0;    // ring radius R [m]
  double sigma = 0.15;    // core size [m]
  double distance = 2.0;  // travel distance in units of R
  double viscosity = 0.0;
  std::optional<double> dt;
  std::optional<int> steps;
  int threads = 0;
  std::string csv;
};

// The command line (CLI11): every option with its default in --help. Cross-option checks that
// CLI11 cannot express throw CLI::ValidationError.
options parse(CLI::App& app, int argc, char** argv) {
  options o;
  double dt = 0;
  int steps = 100;
  app.add_option("--kernel", o.kernel,
                 "regularization: winckelmans_leonard (wl) | gaussian | rosenhead_moore (rm)")
      ->check(CLI::IsMember(
          {"winckelmans_leonard", "wl", "gaussian", "rosenhead_moore", "rm", "singular"}))
      ->capture_default_str();
  app.add_option("--particles", o.particles, "particles on the circle")
      ->check(CLI::Range(8, 100000000))
      ->capture_default_str();
  app.add_option("--sigma", o.sigma, "core size [m] (< R/2)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--radius", o.radius, "ring radius R [m]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--gamma", o.gamma, "circulation [m^2/s] (non-zero)")->capture_default_str();
  app.add_option("--distance", o.distance, "travel distance in ring radii")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  auto* odt = app.add_option("--dt", dt, "time step [s] (default: from --steps)")
                  ->check(CLI::PositiveNumber);
  auto* osteps = app.add_option("--steps", steps, "number of steps over the travel distance")
                     ->check(CLI::Range(1, 1000000000))
                     ->capture_default_str();
  odt->excludes(osteps);
  app.add_option("--integrator", o.integrator, "time scheme: rk3 | euler | ab2")
      ->check(CLI::IsMember({"rk3", "euler", "ab2"}))
      ->capture_default_str();
  app.add_option("--stretching", o.stretching, "vortex stretching: transposed | classic | none")
      ->check(CLI::IsMember({"transposed", "classic", "none"}))
      ->capture_default_str();
  app.add_option("--viscosity", o.viscosity,
                 "core spreading with kinematic viscosity NU [m^2/s] (0: inviscid)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--evaluator", o.evaluator,
                 "induction: simd | reference | tree (the treecode from --tree-from particles on, "
                 "the direct sum below)")
      ->check(CLI::IsMember({"simd", "reference", "tree"}))
      ->capture_default_str();
  app.add_option("--theta", o.theta, "treecode opening angle")
      ->check(CLI::Range(0.0, 0.999))
      ->capture_default_str();
  app.add_option("--order", o.order, "treecode expansion order")
      ->check(CLI::Range(2, 10))
      ->capture_default_str();
  app.add_option("--tree-from", o.tree_from, "particles from which --evaluator tree uses the tree")
      ->capture_default_str();
  app.add_option("--threads", o.threads, "OpenMP threads of the induction (0: all)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  app.add_option("--csv", o.csv, "write t,z_centroid,speed,theory_speed per step");
  app.parse(argc, argv);

  if (odt->count() > 0) o.dt = dt;
  if (odt->count() == 0) o.steps = steps;
  if (o.kernel == "wl") o.kernel = "winckelmans_leonard";
  if (o.kernel == "rm") o.kernel = "rosenhead_moore";
  if (o.kernel == "singular")
    throw CLI::ValidationError(
        "--kernel",
        "singular: a single circle of singular particles has no kernel-consistent "
        "speed formula (it grows like ln N); use a regularized kernel");
  if (!(o.gamma != 0) || !std::isfinite(o.gamma))
    throw CLI::ValidationError("--gamma", "must be non-zero and finite");
  if (!(o.sigma < 0.5 * o.radius))
    throw CLI::ValidationError("--sigma",
                               "must be < R/2: the speed formula is a thin-core asymptote");
  return o;
}

/// Kernel constant C of U = Gamma/(4 pi R) [ln(8R/sigma) + C] for one circle of particles.
template <class Kernel>
constexpr double ring_constant() {
  if constexpr (std::is_same_v<Kernel, vpm::rosenhead_moore>)
    return -1.0;
  else if constexpr (std::is_same_v<Kernel, vpm::winckelmans_leonard>)
    return -0.5;
  else if constexpr (std::is_same_v<Kernel, vpm::gaussian>)
    return 0.5 * std::numbers::egamma - 1.0 - 0.5 * std::numbers::ln2;
  else
    static_assert(!sizeof(Kernel), "no ring constant for this kernel");
}

double mean_z(const vpm::particle_field<double>& f) {
  double s = 0;
  for (std::size_t i = 0; i < f.size(); ++i) s += f.z()[i];
  return s / double(f.size());
}

double mean_sigma(const vpm::particle_field<double>& f) {
  double s = 0;
  for (std::size_t i = 0; i < f.size(); ++i) s += f.sigma()[i];
  return s / double(f.size());
}

template <class Kernel, class Evaluator>
int run(const options& o) {
  const double pi = std::numbers::pi;
  const double c_kernel = ring_constant<Kernel>();
  auto theory = [&](double sigma) {
    return o.gamma / (4 * pi * o.radius) * (std::log(8 * o.radius / sigma) + c_kernel);
  };

  vpm::particle_field<double> field;
  const double h = 2 * pi * o.radius / o.particles;
  for (int k = 0; k < o.particles; ++k) {
    const double th = 2 * pi * k / o.particles;
    field.add(vec3(o.radius * std::cos(th), o.radius * std::sin(th), 0),
              o.gamma * h * vec3(-std::sin(th), std::cos(th), 0), o.sigma);
  }

  vpm::field_dynamics_params p;
  p.integrator = o.integrator == "euler" ? vpm::time_scheme::euler
                 : o.integrator == "ab2" ? vpm::time_scheme::ab2
                                         : vpm::time_scheme::rk3;
  p.stretching = o.stretching == "classic" ? vpm::stretching_scheme::classic
                 : o.stretching == "none"  ? vpm::stretching_scheme::none
                                           : vpm::stretching_scheme::transposed;
  if (o.viscosity > 0) {
    p.diffusion = vpm::diffusion_scheme::core_spreading;
    p.viscosity = o.viscosity;
  }
  p.induction.threads = o.threads;
  Evaluator ev{};
  if constexpr (std::is_same_v<Evaluator, vpm::tree_evaluator>) {
    ev.tree.theta = o.theta;
    ev.tree.order = o.order;
    ev.tree.validate();
    ev.crossover = o.tree_from;
    ev.crossover_targets = 0;
  }
  vpm::field_integrator<Kernel, double, Evaluator> integ(p, ev);

  const double u0 = theory(o.sigma);
  const double t_end = o.distance * o.radius / std::abs(u0);
  const int steps = o.steps ? *o.steps : o.dt ? int(std::ceil(t_end / *o.dt)) : 100;
  const double dt = o.dt ? *o.dt : t_end / steps;

  std::ofstream csv;
  if (!o.csv.empty()) {
    csv.open(o.csv);
    if (!csv) {
      std::cerr << "vortex_ring: cannot open '" << o.csv << "' for writing\n";
      return 1;
    }
    csv.precision(12);
    csv << "t,z_centroid,speed,theory_speed\n";
  }

  std::cout << "vortex ring: kernel " << Kernel::name << ", " << o.particles << " particles, Gamma "
            << o.gamma << ", R " << o.radius << ", sigma " << o.sigma
            << " (sigma/h = " << o.sigma / h << "), " << o.integrator << ", " << o.stretching
            << " stretching, dt " << dt << ", " << steps << " steps\n";
  std::cout << "  theory U = Gamma/(4 pi R) [ln(8R/sigma) + C], C = " << c_kernel << ": U = " << u0
            << " m/s\n";

  const auto d0 = vpm::diagnose(field);
  double strength_sum = 0;
  for (std::size_t i = 0; i < field.size(); ++i) strength_sum += field.alpha(i).norm();
  const double z0 = mean_z(field);
  double z = z0;
  double theory_integral = 0;
  if (csv) csv << 0.0 << ',' << z0 << ',' << u0 << ',' << u0 << '\n';

  using clock = std::chrono::steady_clock;
  const auto start = clock::now();
  auto last_report = start;
  for (int s = 1; s <= steps; ++s) {
    const double sigma_before = mean_sigma(field);
    integ.step(field, dt);
    const double z_new = mean_z(field);
    const double speed = (z_new - z) / dt;
    // theory at mid-step (sigma changes only with core spreading)
    const double th = theory(
        std::sqrt(0.5 * (sigma_before * sigma_before + mean_sigma(field) * mean_sigma(field))));
    theory_integral += th * dt;
    z = z_new;
    if (csv) csv << integ.time() << ',' << z << ',' << speed << ',' << th << '\n';
    const auto now = clock::now();
    if (now - last_report > std::chrono::seconds(2) ||
        (s == steps && now - start > std::chrono::seconds(2))) {
      const double per_step = std::chrono::duration<double>(now - start).count() / s;
      std::fprintf(stderr, "step %d/%d, %zu particles, %.3g ms/step, ETA %.1f s\n", s, steps,
                   field.size(), 1e3 * per_step, per_step * (steps - s));
      last_report = now;
    }
  }

  const auto d1 = vpm::diagnose(field);
  const double t = integ.time();
  const double mean_speed = (z - z0) / t;
  const double ratio = mean_speed / (theory_integral / t);
  const double vort_drift = (d1.total_vorticity - d0.total_vorticity).norm() / strength_sum;
  const double imp_drift =
      (d1.linear_impulse - d0.linear_impulse).norm() / d0.linear_impulse.norm();
  std::cout << "  travelled " << (z - z0) / o.radius << " R in t = " << t << " s\n";
  std::cout << "  mean speed " << mean_speed << " m/s, speed/theory = " << ratio << "\n";
  std::cout << "  total vorticity |sum alpha(t) - sum alpha(0)| / sum |alpha| = " << vort_drift
            << "\n";
  std::cout << "  linear impulse  |I(t) - I(0)| / |I(0)| = " << imp_drift
            << "  (I(0) = " << d0.linear_impulse.transpose()
            << ", pi R^2 Gamma = " << pi * o.radius * o.radius * o.gamma << ")\n";
  if (imp_drift > 1e-3)
    std::cerr << "vortex_ring: warning: the linear impulse drifted by " << imp_drift
              << "; dt is probably above the stability limit of " << o.integrator
              << " (about 0.18 s for RK3, 0.04 s for Euler/AB2 at the defaults); "
                 "use more --steps\n";
  return 0;
}

template <class Kernel>
int dispatch_evaluator(const options& o) {
  if (o.evaluator == "reference") return run<Kernel, vpm::reference_evaluator>(o);
  if (o.evaluator == "simd") return run<Kernel, vpm::simd_evaluator>(o);
  if (o.evaluator == "tree") return run<Kernel, vpm::tree_evaluator>(o);
  throw CLI::ValidationError("--evaluator", "unknown evaluator '" + o.evaluator + "'");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "vortex_ring: a thin-cored vortex ring of one circle of particles, its translation speed "
      "against U = Gamma/(4 pi R) [ln(8R/sigma) + C] with the kernel's constant C"};
  try {
    const options o = parse(app, argc, argv);
    if (o.kernel == "winckelmans_leonard") return dispatch_evaluator<vpm::winckelmans_leonard>(o);
    if (o.kernel == "gaussian") return dispatch_evaluator<vpm::gaussian>(o);
    return dispatch_evaluator<vpm::rosenhead_moore>(o);
  } catch (const CLI::Error& e) {
    return azimuth_examples::cli_exit(app, e);
  } catch (const azimuth::error& e) {
    std::cerr << "vortex_ring: " << e.what() << "\n";
    return 1;
  }
}

// Consumer of the azimuth package: composes a rotor solver and checks a hover case against
// momentum theory (the induced inflow of the frozen wake must be sqrt(CT/2)).
// CONSUMER_UMBRELLA: the whole library through its umbrella header (every installed header must
// compile from the install: the find_package consumer); otherwise only the headers the program
// uses, as a research code would (the README and add_subdirectory consumers, which check the
// install and the vendoring, not the header set: the umbrella's case layer is most of a
// consumer's compile time).
#if defined(CONSUMER_UMBRELLA)
#include <azimuth/azimuth.hpp>
#else
#include <azimuth/airfoil/thin_airfoil.hpp>
#include <azimuth/blade/rigid_hinged.hpp>
#include <azimuth/control/trim.hpp>
#include <azimuth/integrate/odeint.hpp>
#include <azimuth/solver/rotor_solver.hpp>
#include <azimuth/wake/frozen.hpp>
#endif

// azimuth::azimuth is serial: linking it must not compile the consumer with -fopenmp
#ifdef _OPENMP
#error "azimuth::azimuth imposed OpenMP (-fopenmp) on its consumer"
#endif

#include <cmath>
#include <cstdio>

int main() {
  using namespace azimuth;
  blade::rigid_hinged_params p;
  p.planform.radius = 1.0;
  p.planform.root_cutout = 0.15;
  p.planform.chord = geometry::radial_function::constant(0.06);
  p.hub.flap_hinge_offset = p.hub.lag_hinge_offset = 0.03;
  p.mass_per_length = geometry::radial_function::constant(0.3);
  p.lag.damper = 1.0;  // about 25% of critical damping of the lag mode (nu_z = 0.21)
  controls c;
  c.collective = deg_to_rad(8);
  c.omega = 100;
  flight_condition f;
  f.density = 1.2;
  airfoil::thin_airfoil foil;
  foil.lift_slope = 5.7;
  rotor_solver solver(blade::rigid_hinged(p), wake::frozen<wake::uniform>(), foil, integrate::rk4{},
                      4, c, f);
  const auto r = run_to_periodic(solver, trim_options{});
  const double lambda = solver.wake_state().lambda_0;
  std::printf("consumer: CT = %.6f, lambda_i = %.6f, sqrt(CT/2) = %.6f, %d revolutions\n",
              r.last.ct, lambda, std::sqrt(r.last.ct / 2), r.revolutions);
  const bool ok =
      r.converged && r.last.ct > 0 && std::abs(lambda - std::sqrt(r.last.ct / 2)) < 1e-3;
  return ok ? 0 : 1;
}

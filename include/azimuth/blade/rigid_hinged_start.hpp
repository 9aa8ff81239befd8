// Quasi-static start of a rotor of hinged blades: every blade at the hinge equilibrium of the
// mean hinge moments, with the collective corrected toward a thrust target on the way.
#pragma once

#include <array>
#include <vector>

#include "azimuth/analysis/revolution.hpp"
#include "azimuth/control/trim.hpp"
#include "azimuth/core/stage_types.hpp"
#include "azimuth/geometry/planform.hpp"

namespace azimuth::blade {

/// Blade models with a small-angle hinge equilibrium (the rigid hinged blade): what
/// `quasi_static_start` needs besides the blade_model concept.
template <class B>
concept hinge_equilibrium_model = requires(const B& b, const typename B::state& s,
                                           const blade_drive& d,
                                           const std::vector<section_load>& loads,
                                           const std::array<double, 2>& q) {
  { b.generalized_forces(s, d, loads) } -> std::convertible_to<std::array<double, 2>>;
  { b.static_equilibrium(q, 1.0, 1.0) } -> std::same_as<typename B::state>;
};

/// Quasi-static start for blade models with a hinge equilibrium (hinge_equilibrium_model): sets
/// every blade at the equilibrium of the mean hinge moments of the N_b blades, re-initializes the
/// wake, and, when a target CT/sigma is given, corrects the collective by the same Newton step
/// as the time march (trim_options: target, lift slope, gain, step bound). A start near the
/// periodic state spares the revolutions a slow lag mode would need.
template <class Solver>
requires hinge_equilibrium_model<typename Solver::blade_type>
void quasi_static_start(Solver& solver, const trim_options& opt, int passes = 8) {
  const auto& blade = solver.blade();
  const int nb = solver.number_of_blades();
  const auto& planform = blade.planform();
  const double sigma = geometry::solidity(planform, nb);
  const double omega = solver.control().omega;
  const double mu = solver.flight().advance_ratio(omega, planform.radius);
  for (int pass = 0; pass < passes; ++pass) {
    std::array<double, 2> q{0, 0};
    for (int k = 0; k < nb; ++k) {
      const auto g = blade.generalized_forces(solver.state(k), solver.drive_of(k, solver.time()),
                                              solver.snapshot().blades[k].loads);
      q[0] += g[0] / nb;
      q[1] += g[1] / nb;
    }
    solver.set_states(blade.static_equilibrium(q, omega, solver.flight().gravity));
    if (opt.target_ct_over_sigma) {
      const double ct = analysis::thrust_coefficient(solver.loads().thrust, solver.flight().density,
                                                     omega, planform.radius);
      const double err = *opt.target_ct_over_sigma - ct / sigma;
      const double step = azimuth::detail::collective_step(opt, err, sigma, mu, ct);
      auto c = solver.control();
      c.collective += step;
      solver.set_controls(c);
    }
    solver.reset(solver.time());
  }
}

}  // namespace azimuth::blade

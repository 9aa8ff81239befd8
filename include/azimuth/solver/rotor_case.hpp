// A rotor case (model, operating point, trim and numerics of one run, as library types), the
// table of wake models a case can name, and running a case: compose, start, trim, report.
#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "azimuth/airfoil/radial.hpp"
#include "azimuth/analysis/revolution.hpp"
#include "azimuth/blade/rigid_hinged.hpp"
#include "azimuth/control/controls.hpp"
#include "azimuth/control/full_trim.hpp"
#include "azimuth/control/trim.hpp"
#include "azimuth/core/error.hpp"
#include "azimuth/integrate/odeint.hpp"
#include "azimuth/solver/rotor_solver.hpp"
#include "azimuth/wake/free_wake.hpp"
#include "azimuth/wake/frozen.hpp"
#include "azimuth/wake/inflow_laws.hpp"
#include "azimuth/wake/vortex_particles/kernels.hpp"

namespace azimuth {

/// The wake models a case can name. Adding one: a value here, a row of `wake_kinds`, a case of
/// `with_wake`, and its keys in the case reader (io/rotor_case_reader.hpp).
enum class wake_kind { uniform, drees, pitt_peters, coleman, payne, white_blake, howlett, vpm };

/// One row of the wake table: the kind, its name in case files, what it is.
struct wake_kind_info {
  wake_kind kind;
  std::string_view name;
  bool frozen;  ///< a frozen inflow law (wake::frozen<Law>, parameters in wake::frozen_params)
  bool starts_empty;  ///< nothing to converge at t = 0 (no start-up passes of initialize)
  std::string_view description;
};

/// Every wake model a case can name.
inline constexpr std::array<wake_kind_info, 8> wake_kinds{{
    {wake_kind::uniform, "uniform", true, false, "Glauert momentum, uniform inflow"},
    {wake_kind::drees, "drees", true, false, "linear inflow, Drees (1949)"},
    {wake_kind::pitt_peters, "pitt_peters", true, false, "linear inflow, Pitt & Peters (1981)"},
    {wake_kind::coleman, "coleman", true, false, "linear inflow, Coleman et al. (1945)"},
    {wake_kind::payne, "payne", true, false, "linear inflow, Payne (1959)"},
    {wake_kind::white_blake, "white_blake", true, false, "linear inflow, White & Blake (1979)"},
    {wake_kind::howlett, "howlett", true, false, "linear inflow, Howlett (1981)"},
    {wake_kind::vpm, "vpm", false, true,
     "free vortex particle wake (wake::vortex_particles, Winckelmans-Leonard kernel)"},
}};

/// The row of a kind.
inline const wake_kind_info& info(wake_kind k) {
  for (const auto& w : wake_kinds)
    if (w.kind == k) return w;
  throw parameter_error("wake.model", "unknown wake kind");
}
/// The kind of that name, or empty.
inline std::optional<wake_kind> parse_wake_kind(std::string_view name) {
  for (const auto& w : wake_kinds)
    if (w.name == name) return w.kind;
  return std::nullopt;
}

/// The wake of a case: its kind and the parameters of that kind.
struct wake_spec {
  wake_kind kind = wake_kind::drees;
  wake::frozen_params frozen{};               ///< the frozen inflow kinds
  wake::vortex_particles_params particles{};  ///< vpm
  bool double_precision = false;              ///< vpm: particles in double (default float)
};

/// Calls f(wake) with the wake object of the spec's kind (one instantiation of f per kind) and
/// returns what f returns.
template <class F>
decltype(auto) with_wake(const wake_spec& w, F&& f) {
  switch (w.kind) {
    case wake_kind::uniform:
      return f(wake::frozen<wake::uniform>(w.frozen));
    case wake_kind::drees:
      return f(wake::frozen<wake::drees>(w.frozen));
    case wake_kind::pitt_peters:
      return f(wake::frozen<wake::pitt_peters>(w.frozen));
    case wake_kind::coleman:
      return f(wake::frozen<wake::coleman>(w.frozen));
    case wake_kind::payne:
      return f(wake::frozen<wake::payne>(w.frozen));
    case wake_kind::white_blake:
      return f(wake::frozen<wake::white_blake>(w.frozen));
    case wake_kind::howlett:
      return f(wake::frozen<wake::howlett>(w.frozen));
    case wake_kind::vpm:
      break;
  }
  if (w.double_precision)
    return f(wake::vortex_particles<vpm::winckelmans_leonard, double>(w.particles));
  return f(wake::vortex_particles<vpm::winckelmans_leonard, float>(w.particles));
}

/// One rotor run: N_b rigid hinged blades (hinges free, sprung or locked) with airfoils along the
/// span, a wake, controls and flight condition, solver settings, and the trim targets with their
/// tolerances. Plain data: read it from a case file (io/rotor_case_reader.hpp) or fill it in code.
struct rotor_case {
  std::string title;
  std::string source;  ///< where it was read from (for messages), or empty
  int blades = 4;
  blade::rigid_hinged_params blade;
  airfoil::radial_distribution<> airfoil;
  controls control;  ///< the initial (or, with trim target none, the flown) controls
  flight_condition flight;
  solver_settings settings;
  wake_spec wake;
  full_trim_options trim;          ///< target, tolerances, and each periodic solve's options
  std::vector<std::string> notes;  ///< what the reader ignored, and why (file:line: key: why)
};

/// Lift-curve slope [1/rad] of the sections at 0.75 R, at that station's Mach number in hover,
/// by central differences over +-2 deg (the start's Newton estimate of d(CT/sigma)/d(theta)).
template <airfoil::section_airfoil_model A>
double lift_slope_at_75(const A& foil, const geometry::planform& p, double omega,
                        double speed_of_sound) {
  const double r = 0.75 * p.radius, mach = omega * r / speed_of_sound, d = deg_to_rad(2.0);
  const double up = airfoil::section_coefficients(foil, d, mach, r).cl;
  const double down = airfoil::section_coefficients(foil, -d, mach, r).cl;
  const double a = (up - down) / (2 * d);
  return std::isfinite(a) && a > 0.5 ? a : 2 * pi;
}

/// What `run_rotor_case` reports: the trim result and the model's solidity.
struct rotor_case_result {
  full_trim_result trim;
  double solidity = 0;  ///< N_b c(0.75 R) / (pi R)
};

namespace detail {

/// run_rotor_case's body for any observer types.
template <class OnRevolution, class OnStep>
rotor_case_result run_rotor_case_impl(const rotor_case& c, OnRevolution&& on_revolution,
                                      OnStep&& on_step) {
  c.trim.validate();
  const blade::rigid_hinged blade(c.blade);
  rotor_case_result out;
  out.solidity = geometry::solidity(blade.planform(), c.blades);
  out.trim = with_wake(c.wake, [&](auto w) {
    rotor_solver solver(blade, std::move(w), c.airfoil, integrate::rk4{}, c.blades, c.control,
                        c.flight, c.settings);
    trim_options start;
    if (c.trim.target != trim_target::none)
      start.target_ct_over_sigma =
          c.trim.ct_over_sigma ? *c.trim.ct_over_sigma : *c.trim.ct / out.solidity;
    start.lift_slope =
        lift_slope_at_75(c.airfoil, blade.planform(), c.control.omega, c.flight.speed_of_sound);
    quasi_static_start(solver, start);
    return full_trim(solver, c.trim, on_revolution, on_step);
  });
  return out;
}

/// The same without a step observer, the revolution observer behind a std::function: one
/// instantiation of the nine wakes' solvers per program, whatever the caller's observer type.
inline rotor_case_result run_rotor_case_erased(
    const rotor_case& c, const std::function<void(const trim_revolution&)>& on_revolution) {
  return run_rotor_case_impl(c, on_revolution, no_observer{});
}

}  // namespace detail

/// Runs a case: composes rotor_solver<rigid_hinged, wake of c.wake, radial airfoils, RK4>,
/// starts quasi-statically (hinge equilibrium; for a thrust target the collective is corrected
/// toward it on the way), then `full_trim` with c.trim. `on_revolution(const trim_revolution&)`
/// and `on_step(solver)` as for full_trim (on_step gets the solver of the case's wake type:
/// take it as `const auto&`). Throws parameter_error for invalid parameters, divergence_error
/// when the run blows up. Without a step observer the solvers are compiled once per program
/// (the revolution observer is called through a std::function, once per revolution).
template <class OnRevolution = no_observer, class OnStep = no_observer>
rotor_case_result run_rotor_case(const rotor_case& c, OnRevolution&& on_revolution = {},
                                 OnStep&& on_step = {}) {
  if constexpr (std::is_same_v<std::remove_cvref_t<OnStep>, no_observer>) {
    return detail::run_rotor_case_erased(
        c, std::function<void(const trim_revolution&)>(
               [&on_revolution](const trim_revolution& r) { on_revolution(r); }));
  } else {
    return detail::run_rotor_case_impl(c, on_revolution, on_step);
  }
}

}  // namespace azimuth

// A rotor case: the model (blade, airfoils, wake), operating point, trim and numerics of one run
// as library values, and its composition into a solver (one stack per blade and wake type).
#pragma once

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "azimuth/airfoil/radial.hpp"
#include "azimuth/blade/elastic_blade.hpp"
#include "azimuth/blade/rigid_hinged.hpp"
#include "azimuth/control/controls.hpp"
#include "azimuth/control/full_trim.hpp"
#include "azimuth/core/error.hpp"
#include "azimuth/integrate/generalized_alpha.hpp"
#include "azimuth/integrate/odeint.hpp"
#include "azimuth/solver/rotor_solver.hpp"
#include "azimuth/wake/free_wake.hpp"
#include "azimuth/wake/frozen.hpp"
#include "azimuth/wake/inflow_laws.hpp"
#include "azimuth/wake/vortex_particles/kernels.hpp"

namespace azimuth {

// --- the blade --------------------------------------------------------------------------------

/// The blade models a case can name (`[blade] model`).
enum class blade_kind { rigid, beam };

/// Name of a blade kind in case files ("rigid", "beam").
inline std::string_view to_string(blade_kind k) {
  return k == blade_kind::rigid ? "rigid" : "beam";
}

/// The blade of a case: the rigid hinged blade (blade::rigid_hinged, advanced by RK4) or the
/// elastic blade on the Hodges beam (blade::elastic_blade, advanced by generalized-alpha with
/// `beam_integrator`'s settings), each with its parameters.
struct blade_spec {
  std::variant<blade::rigid_hinged_params, blade::elastic_blade_params> params =
      blade::rigid_hinged_params{};
  /// The beam's time scheme (rho_inf, Newton tolerance and iterations); unused by a rigid blade.
  integrate::generalized_alpha beam_integrator{};

  blade_kind kind() const noexcept {
    return params.index() == 0 ? blade_kind::rigid : blade_kind::beam;
  }
  /// The aerodynamic geometry (either model's).
  const geometry::planform& planform() const {
    return std::visit([](const auto& p) -> const geometry::planform& { return p.planform; },
                      params);
  }
  geometry::planform& planform() {
    return std::visit([](auto& p) -> geometry::planform& { return p.planform; }, params);
  }
  /// The rigid blade's parameters, or nullptr.
  const blade::rigid_hinged_params* rigid() const noexcept {
    return std::get_if<blade::rigid_hinged_params>(&params);
  }
  blade::rigid_hinged_params* rigid() noexcept {
    return std::get_if<blade::rigid_hinged_params>(&params);
  }
  /// The elastic blade's parameters, or nullptr.
  const blade::elastic_blade_params* beam() const noexcept {
    return std::get_if<blade::elastic_blade_params>(&params);
  }
  blade::elastic_blade_params* beam() noexcept {
    return std::get_if<blade::elastic_blade_params>(&params);
  }
};

// --- the wake ---------------------------------------------------------------------------------

/// The wake models a case can name (`[wake] model`). Adding one: a value here, a row of
/// `wake_kinds`, its construction in `with_wake` and its keys in the case reader
/// (io/rotor_case_reader.hpp). The seven frozen laws are one wake type
/// (wake::frozen<wake::any_inflow_law>): they differ by a value.
enum class wake_kind { uniform, drees, pitt_peters, coleman, payne, white_blake, howlett, vpm };

/// One row of the wake table: the kind, its name in case files, what it is.
struct wake_kind_info {
  wake_kind kind;
  std::string_view name;
  bool frozen;  ///< a frozen inflow law (wake::frozen, parameters in wake::frozen_params)
  std::string_view description;
};

/// Every wake model a case can name.
inline constexpr std::array<wake_kind_info, 8> wake_kinds{{
    {wake_kind::uniform, "uniform", true, "Glauert momentum, uniform inflow"},
    {wake_kind::drees, "drees", true, "linear inflow, Drees (1949)"},
    {wake_kind::pitt_peters, "pitt_peters", true, "linear inflow, Pitt & Peters (1981)"},
    {wake_kind::coleman, "coleman", true, "linear inflow, Coleman et al. (1945)"},
    {wake_kind::payne, "payne", true, "linear inflow, Payne (1959)"},
    {wake_kind::white_blake, "white_blake", true, "linear inflow, White & Blake (1979)"},
    {wake_kind::howlett, "howlett", true, "linear inflow, Howlett (1981)"},
    {wake_kind::vpm, "vpm", false,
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
  /// vpm: the particle sums: the treecode above its crossover (the default), or with crossover
  /// vpm::tree_evaluator::never_tree the direct SIMD sum.
  vpm::tree_evaluator evaluator{};

  /// The frozen law of a frozen kind (throws parameter_error for vpm).
  wake::any_inflow_law law() const {
    const auto l = wake::any_inflow_law::from_name(info(kind).name);
    if (!l) throw parameter_error("wake.model", "'vpm' is not a frozen inflow law");
    return *l;
  }
};

// --- the case ---------------------------------------------------------------------------------

/// How the thrust is trimmed when `trim.target` is "thrust" (`[trim] method`).
enum class trim_method {
  newton,  ///< full_trim: Newton on the periodic solution (every target)
  /// run_to_periodic: the collective corrected once per revolution (or window) during the march,
  /// by a damped Newton step with the blade-element slope (thrust target only; the Harris
  /// driver's method)
  march
};

/// One rotor run: N_b blades of one model with airfoils along the span, a wake, controls and
/// flight condition, solver settings, and the trim targets with their tolerances. Plain data:
/// read it from a case file (io/rotor_case_reader.hpp) or fill it in code.
struct rotor_case {
  std::string title;
  std::string source;  ///< where it was read from (for messages), or empty
  int blades = 4;
  blade_spec blade;
  airfoil::radial_distribution<> airfoil;
  controls control;  ///< the initial (or, with trim target none, the flown) controls
  flight_condition flight;
  solver_settings settings;
  wake_spec wake;
  full_trim_options trim;  ///< target, tolerances, and each periodic solve's options
  trim_method method = trim_method::newton;
  /// The section lift slope [1/rad] of the Newton slope estimate of the collective (the start
  /// and the march method); empty: measured on the airfoils at 0.75 R (lift_slope_at_75).
  std::optional<double> lift_slope;
  std::vector<std::string> notes;  ///< what the reader ignored, and why (file:line: key: why)
  /// The model's keys and values as the case file gives them (io/rotor_case_reader.hpp fills
  /// it; everything but the run-control keys): a restart file records them and is refused by a
  /// case whose keys differ.
  std::vector<std::pair<std::string, std::string>> model_keys;

  /// Throws parameter_error naming the parameter of whatever cannot run: every model's own
  /// validation (blade, controls, flight, settings, wake, trim) and the checks across them.
  void validate() const;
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

/// The thrust target of a case as CT/sigma (sigma of the planform), or empty without one.
inline std::optional<double> target_ct_over_sigma(const rotor_case& c) {
  if (c.trim.target == trim_target::none) return std::nullopt;
  if (c.trim.ct_over_sigma) return *c.trim.ct_over_sigma;
  return *c.trim.ct / geometry::solidity(c.blade.planform(), c.blades);
}

/// The options of the quasi-static start and of the march trim: the thrust target, the lift
/// slope, and c.trim.periodic's periodicity settings.
inline trim_options march_options(const rotor_case& c) {
  trim_options to = c.trim.periodic;
  to.target_ct_over_sigma = target_ct_over_sigma(c);
  to.ct_tolerance = c.trim.ct_tolerance;
  to.lift_slope = c.lift_slope ? *c.lift_slope
                               : lift_slope_at_75(c.airfoil, c.blade.planform(), c.control.omega,
                                                  c.flight.speed_of_sound);
  return to;
}

inline void rotor_case::validate() const {
  require(blades >= 1 && blades <= 64, "rotor.blades", "must be in [1, 64], got ", blades);
  std::visit(
      [](const auto& p) {
        using P = std::remove_cvref_t<decltype(p)>;
        if constexpr (std::is_same_v<P, blade::rigid_hinged_params>)
          blade::rigid_hinged check(p);
        else
          blade::elastic_blade check(p);
      },
      blade.params);
  if (blade.kind() == blade_kind::beam) blade.beam_integrator.validate();
  const auto& pf = blade.planform();
  const double sigma = geometry::solidity(pf, blades);
  require(sigma <= 1, "planform.chord", "the solidity N_b c(0.75 R) / (pi R) = ", sigma,
          " exceeds 1 (the blades would overlap): is the chord in metres?");
  control.validate();
  flight.validate();
  settings.validate();
  // every station within its airfoil's Mach range on the advancing side (Omega r plus the
  // in-plane free stream): beyond it a table clamps to its last Mach number, the thin airfoil's
  // linear theory does not hold
  const double v_inplane = flight.speed * std::cos(flight.shaft_tilt);
  const auto stations = pf.make_stations();
  for (std::size_t i = 0; i < stations.size(); ++i) {
    const double r = stations[i].r;
    const double mach = (control.omega * r + v_inplane) / flight.speed_of_sound;
    const auto range = airfoil::section_mach_range(airfoil, r);
    require(mach <= range.max, "controls.omega", "station ", i + 1, " (r = ", r,
            " m) reaches Mach ", mach,
            " on the advancing side (Omega r + V = ", control.omega * r + v_inplane,
            " m/s at a speed of sound of ", flight.speed_of_sound,
            " m/s), beyond its airfoil's Mach range [", range.min, ", ", range.max,
            "]: is omega in rad/s (not rpm), the speed of sound in m/s?");
  }
  if (info(wake.kind).frozen)
    wake.frozen.validate();
  else
    wake.particles.validate();
  trim.validate();
  if (trim.target == trim_target::thrust_and_hub_moments) {
    // the mean hub moments come from the flapping through the hinge offset and the spring
    // ((N_b / 2)(e S_beta Omega^2 + k_beta) per radian of tilt): without either, the cyclic
    // cannot move them
    double offset = 0, spring = 0;
    bool flap_free = false;
    if (const auto* r = blade.rigid()) {
      offset = r->hub.flap_hinge_offset;
      spring = r->flap.spring;
      flap_free = !r->flap.locked;
    } else {
      const auto& b = *blade.beam();
      offset = b.root_offset;
      spring = b.flap.spring;
      flap_free = b.root == blade::blade_root::hinged && !b.flap.locked;
    }
    require(
        !flap_free || offset > 0 || spring > 0, "trim.target",
        "'thrust_and_hub_moments': a rotor with a free flap hinge at the axis (no hinge offset, "
        "no flap spring) has no hub-moment authority: its mean hub moments do not depend on "
        "the cyclic; trim to flapping instead (thrust_and_flapping)");
  }
  require(method == trim_method::newton || trim.target == trim_target::none ||
              trim.target == trim_target::thrust,
          "trim.method", "'march' trims the thrust only, not '", to_string(trim.target), "'");
  if (lift_slope) require_positive(*lift_slope, "trim.lift_slope");
}

namespace detail {
inline vpm::tree_evaluator checked_evaluator(const vpm::tree_evaluator& e) {
  e.tree.validate();
  return e;
}
}  // namespace detail

/// Calls f(wake) with the wake object of the spec (one instantiation of f per wake type: the
/// frozen laws are one type, the particle wake one per precision) and returns what f returns.
template <class F>
decltype(auto) with_wake(const wake_spec& w, F&& f) {
  if (info(w.kind).frozen) return f(wake::frozen<wake::any_inflow_law>(w.frozen, w.law()));
  const auto ev = detail::checked_evaluator(w.evaluator);
  if (w.double_precision)
    return f(wake::vortex_particles<vpm::winckelmans_leonard, double>(w.particles, ev));
  return f(wake::vortex_particles<vpm::winckelmans_leonard, float>(w.particles, ev));
}

/// Calls f(blade, integrator) with the blade model of the spec and its time scheme (RK4 for the
/// rigid blade, generalized-alpha for the beam) and returns what f returns.
template <class F>
decltype(auto) with_blade(const blade_spec& b, F&& f) {
  if (const auto* r = b.rigid()) return f(blade::rigid_hinged(*r), integrate::rk4{});
  return f(blade::elastic_blade(*b.beam()), b.beam_integrator);
}

/// Composes the case's solver and calls f(solver) (a `rotor_solver` of the case's blade and
/// wake types: take it as `auto&`), returning what f returns. One instantiation of f per blade
/// and wake type (six); the case is validated first (parameter_error).
template <class F>
decltype(auto) with_solver(const rotor_case& c, F&& f) {
  c.validate();
  return with_blade(c.blade, [&](auto blade, auto integrator) -> decltype(auto) {
    return with_wake(c.wake, [&](auto wake) -> decltype(auto) {
      rotor_solver solver(std::move(blade), std::move(wake), c.airfoil, std::move(integrator),
                          c.blades, c.control, c.flight, c.settings);
      return f(solver);
    });
  });
}

}  // namespace azimuth

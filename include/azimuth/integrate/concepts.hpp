// Integrator concepts: what a time-integration policy must offer, by the kind a blade model needs.
#pragma once

#include <array>
#include <concepts>
#include <vector>

namespace azimuth::integrate {

/// Kind tag of blade models whose state is a first-order ODE x' = f(x, t) advanced by a one-step
/// explicit scheme (Runge-Kutta): `blade::rigid_hinged`.
struct explicit_ode_kind {};

/// Kind tag of blade models whose state is advanced by an implicit, second-order accurate one-step
/// scheme with a Newton solve per step (the Hodges beam's generalized-alpha):
/// `blade::elastic_blade`.
struct implicit_second_order_kind {};

namespace detail {
/// An Odeint system on a fixed-size state (the shape of one blade).
struct probe_system {
  void operator()(const std::array<double, 4>&, std::array<double, 4>&, double) const {}
};
/// An Odeint system on a dynamic state (the shape of a rotor: all blades stacked).
struct probe_vector_system {
  void operator()(const std::vector<double>&, std::vector<double>&, double) const {}
};
}  // namespace detail

/// An explicit one-step ODE integrator: `i.do_step(system, x, t, dt)` advances x from t to t + dt,
/// where `system(const State& x, State& dxdt, double t)` is an Odeint system (Odeint's own shape),
/// for fixed-size (`std::array`) and dynamic (`std::vector<double>`) states.
template <class I>
concept ode_integrator = requires(I& i, detail::probe_system sys, std::array<double, 4>& x,
                                  detail::probe_vector_system vsys, std::vector<double>& v) {
  i.do_step(sys, x, 0.0, 1.0);
  i.do_step(vsys, v, 0.0, 1.0);
};

/// An implicit second-order scheme's settings, as a value the blade model applies to its own
/// Newton solve: spectral radius at infinite frequency `rho_inf` in [0, 1] (1: no numerical
/// damping), Newton `tolerance` (on the scaled increment) and `max_iterations`, and whether the
/// factorized Jacobian may be reused across iterates and steps (`reuse_jacobian`).
template <class I>
concept implicit_second_order_integrator = requires(const I& i) {
  { i.rho_inf } -> std::convertible_to<double>;
  { i.tolerance } -> std::convertible_to<double>;
  { i.max_iterations } -> std::convertible_to<int>;
  { i.reuse_jacobian } -> std::convertible_to<bool>;
};

/// True when integrator I suits a blade model of kind Kind (the `integrator_kind` a blade model
/// declares). A wrong pair fails at compile time on this concept, naming both types.
/// The two halves of integrator_of_kind, named so that a compiler's error on a wrong pair says
/// what the blade needs: a blade of explicit_ode_kind (blade::rigid_hinged) takes an
/// ode_integrator (integrate::rk4, dopri5, euler) ...
template <class I, class Kind>
concept explicit_blade_takes_an_ode_integrator_such_as_rk4 =
    std::same_as<Kind, explicit_ode_kind> && ode_integrator<I>;
/// ... and a blade of implicit_second_order_kind (blade::elastic_blade) an implicit scheme's
/// settings (integrate::generalized_alpha).
template <class I, class Kind>
concept elastic_blade_takes_an_implicit_scheme_such_as_generalized_alpha =
    std::same_as<Kind, implicit_second_order_kind> && implicit_second_order_integrator<I>;

template <class I, class Kind>
concept integrator_of_kind = explicit_blade_takes_an_ode_integrator_such_as_rk4<I, Kind> ||
    elastic_blade_takes_an_implicit_scheme_such_as_generalized_alpha<I, Kind>;

}  // namespace azimuth::integrate

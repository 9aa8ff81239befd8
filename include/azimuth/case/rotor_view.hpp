// A read-only view of a running rotor, the same type for every blade and wake model: what the
// case layer's step observers (progress, time histories, VTK) see.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "azimuth/core/stage_types.hpp"
#include "azimuth/io/vtk.hpp"
#include "azimuth/solver/rotor_solver.hpp"
#include "azimuth/wake/free_wake.hpp"
#include "azimuth/wake/free_wake_vtk.hpp"
#include "azimuth/wake/vortex_particles/particle_field.hpp"

namespace azimuth {

/// The running rotor as an observer sees it after a step (rotor_solver's read-only members, for
/// any blade and wake): time, blades' azimuths and observables, the snapshot of poses and loads,
/// the rotor loads, the circulation solve's statistics, and the wake's particles if it has any.
/// The case runner passes one to its step observer, so an observer is compiled once, not once
/// per solver type. Valid during the call only.
class rotor_view {
 public:
  virtual ~rotor_view() = default;
  virtual double time() const = 0;                ///< [s]
  virtual long step_index() const = 0;            ///< steps since the start
  virtual int number_of_blades() const = 0;       ///< N_b
  virtual int steps_per_revolution() const = 0;   ///< of the time step
  virtual double blade_azimuth(int k) const = 0;  ///< of blade k [rad], in [0, 2 pi)
  virtual std::span<const observable_info> observables() const = 0;  ///< of the blade model
  virtual std::vector<double> observe(int k) const = 0;  ///< blade k's observables [rad, R]
  virtual const rotor_snapshot& snapshot() const = 0;    ///< poses and loads now (H)
  virtual const rotor_loads& loads() const = 0;          ///< integrated rotor loads now (H)
  virtual const coupling_report& coupling() const = 0;   ///< circulation solve so far
  virtual const controls& control() const = 0;           ///< the controls flown
  virtual std::size_t particle_count() const = 0;        ///< particles of the wake (0: none)
  /// Blade k's tip-vortex particles still in the wake, oldest first (empty without particles).
  virtual std::vector<wake::tip_particle> tip_vortex(int k) const = 0;
  /// Writes the wake (particles, if any, and the blades' lifting lines) at the current time.
  virtual void write_vtk(io::vtk_series& series) const = 0;
  /// True in the revolutions run after the trim ended (run_options::extra_revolutions).
  virtual bool after_trim() const = 0;
};

namespace detail {

/// The view of a rotor_solver.
template <class Solver>
class rotor_view_of final : public rotor_view {
 public:
  explicit rotor_view_of(const Solver& s) : s_(s) {}
  double time() const override { return s_.time(); }
  long step_index() const override { return s_.step_index(); }
  int number_of_blades() const override { return s_.number_of_blades(); }
  int steps_per_revolution() const override { return s_.settings().steps_per_revolution; }
  double blade_azimuth(int k) const override { return s_.blade_azimuth(k); }
  std::span<const observable_info> observables() const override {
    return Solver::blade_type::observables;
  }
  std::vector<double> observe(int k) const override {
    const auto v = s_.observe(k);
    return {v.begin(), v.end()};
  }
  const rotor_snapshot& snapshot() const override { return s_.snapshot(); }
  const rotor_loads& loads() const override { return s_.loads(); }
  const coupling_report& coupling() const override { return s_.coupling(); }
  const controls& control() const override { return s_.control(); }
  std::size_t particle_count() const override {
    if constexpr (requires { s_.wake_state().field; })
      return s_.wake_state().field.size();
    else
      return 0;
  }
  std::vector<wake::tip_particle> tip_vortex(int k) const override {
    if constexpr (requires { s_.wake_state().field; })
      return Solver::wake_type::tip_vortex(s_.wake_state(), k);
    else
      return {};
  }
  void write_vtk(io::vtk_series& series) const override {
    if constexpr (requires { s_.wake_state().field; })
      io::write_wake_vtk(series, s_.time(), s_.snapshot(), s_.wake_state().field);
    else
      io::write_wake_vtk(series, s_.time(), s_.snapshot(), vpm::particle_field<float>{});
  }
  bool after_trim() const override { return after_trim_; }
  void set_after_trim(bool v) noexcept { after_trim_ = v; }

 private:
  const Solver& s_;
  bool after_trim_ = false;
};

}  // namespace detail
}  // namespace azimuth

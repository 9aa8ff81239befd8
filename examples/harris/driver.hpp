// The harris driver's options and the free-wake runners (examples/harris/run_vpm.cpp, a
// translation unit of its own so that it compiles beside main.cpp).
#pragma once

#include <string>
#include <vector>

#include "azimuth/airfoil/table.hpp"
#include "azimuth/wake/free_wake.hpp"
#include "azimuth_examples/data_dir.hpp"
#include "azimuth_examples/harris_rotor.hpp"

namespace harris_driver {

using namespace azimuth;

/// The command line of the harris driver.
struct options {
  std::string wake = "drees";
  std::string trim = "thrust";
  std::string sweep = "all";
  std::vector<std::string> cases;  // SWEEP:N
  int revs = 80;
  int steps_per_rev = 36;
  int stations = 24;
  std::string csv, history, time_history;
  std::string data = azimuth_examples::default_data_dir();
  bool progress = false;
  bool tip_loss = false;
  int threads = 0;
  // free vortex particle wake (--wake vpm)
  double deg_per_step = 10;  // azimuth per time step [deg] (docs/free_wake.md, convergence)
  wake::vortex_particles_params vpm = vpm_defaults();
  double removal_radii = 3;         // remove particles farther than this many radii from the hub
  double density_ramp_revs = 0;     // smooth start: density ramp [rev]
  double inboard_cutoff_radii = 0;  // no shedding inboard of this fraction of R ...
  double inboard_cutoff_revs = 0;   // ... during the first this many revolutions
  double tolerance_deg = 0;         // periodicity tolerance [deg]; 0: 0.002 (frozen) or 0.02 (vpm)
  int average_revs = 0;  // vpm: periodicity on means of windows of N revs; 0: 5 in hover, else 1
  std::string vtk;
  int vtk_every = 0;
  bool vpm_double = false;
  std::string evaluator = "direct";  // 1.8x faster than the tree at <= 40k particles (free_wake.md)
  // blade model: rigid hinged (default) or elastic hinged (Hodges beam)
  std::string blade = "rigid";
  double beam_stiffness_scale = 1;  // factor on the elastic blade's assumed stiffnesses
  int beam_elements = 16;

  static wake::vortex_particles_params vpm_defaults() {
    wake::vortex_particles_params p;
    p.particles_per_step = 2;
    return p;
  }
};

using point = harris::point_result;

/// Runs one test point.
using runner = point (*)(const harris::test_case&, const options&, const airfoil::table&);

/// The runner of the free vortex particle wake (--wake vpm) for o.blade ("rigid": float or double
/// particles; "beam": float particles only, o.vpm_double must be false) and o.evaluator ("tree"
/// or "direct").
runner free_wake_runner(const options& o);

}  // namespace harris_driver

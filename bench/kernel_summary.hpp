// Which code runs the particle kernels of a benchmark binary: the precompiled variant chosen at
// run time (azimuth::compiled) or the header's code compiled for the binary's target.
#pragma once

#include <string>

#include "azimuth/wake/vortex_particles/detail/simd_isa.hpp"
#include "azimuth/wake/vortex_particles/dispatch.hpp"

namespace azimuth_bench {

/// One line for stderr and the JSON context.
inline std::string kernel_summary() {
  namespace vpm = azimuth::vpm;
  std::string s = "particle kernels: ";
  if constexpr (vpm::kernels_dispatched)
    s += "precompiled (azimuth::compiled), run-time choice " +
         std::string(vpm::instruction_set_name(vpm::active_instruction_set())) + " (" +
         std::string(vpm::active_architecture()) + ")";
  else
    s += "compiled in this binary";
  return s + "; this binary's own target: " + vpm::simd_arch::name();
}

}  // namespace azimuth_bench

// Definitions of the modal analysis (shift-invert, dense or Arnoldi). Compiled in every
// translation unit (header-only), or once (AZIMUTH_BEAM_SEPARATE_COMPILATION, detail/config.hpp).
#pragma once

#include "azimuth/detail/intrinsics.hpp"  // before Eigen: GCC 12's AVX-512 warnings off

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <complex>
#include <vector>

#include "azimuth/blade/hodges_beam/detail/modal_access.hpp"
#include "azimuth/blade/hodges_beam/modal.hpp"

namespace azimuth::blade {

AZIMUTH_BEAM_DECL std::vector<beam_mode> beam_modes(const hodges_beam& beam,
                                                    const hodges_beam::state& s,
                                                    hodges_beam::workspace& ws, int count,
                                                    modal_method method) {
  return azimuth::detail::beam::beam_access::modes(beam, s, ws, count, method);
}
}  // namespace azimuth::blade

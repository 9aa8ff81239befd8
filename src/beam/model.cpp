// Separately compiled Hodges beam (AZIMUTH_BEAM_SEPARATE_COMPILATION), unit 1 of 4: the model,
// its reference line and the element kernels. The beam's 11 parts are compiled in 4 units, not
// one each: parsing the beam's headers (Eigen's sparse LU and eigensolvers) is most of a unit's
// cost (docs/building.md: the compile-time budget).
#include "azimuth/blade/hodges_beam/detail/model.hxx"
#include "azimuth/blade/hodges_beam/detail/hodges_beam_line.hxx"
#include "azimuth/blade/hodges_beam/detail/hodges_beam_model.hxx"
#include "azimuth/blade/hodges_beam/detail/kernels.hxx"

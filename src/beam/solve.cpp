// Separately compiled Hodges beam (AZIMUTH_BEAM_SEPARATE_COMPILATION), unit 2 of 4: the system's
// assembly, its sparse LU and the Newton and time-step solves.
#include "azimuth/blade/hodges_beam/detail/hodges_beam_assembly.hxx"
#include "azimuth/blade/hodges_beam/detail/hodges_beam_lu.hxx"
#include "azimuth/blade/hodges_beam/detail/hodges_beam_solve.hxx"
#include "azimuth/blade/hodges_beam/detail/system.hxx"

// Separately compiled Hodges beam (AZIMUTH_BEAM_SEPARATE_COMPILATION), unit 3 of 4: the modal
// analysis (its entry, the dense and the Arnoldi eigensolvers).
#include "azimuth/blade/hodges_beam/detail/modal.hxx"
#include "azimuth/blade/hodges_beam/detail/modal_arnoldi.hxx"
#include "azimuth/blade/hodges_beam/detail/modal_dense.hxx"

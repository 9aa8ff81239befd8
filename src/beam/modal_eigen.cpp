// Separately compiled Hodges beam (AZIMUTH_BEAM_SEPARATE_COMPILATION), unit 4 of 4: Eigen's dense
// EigenSolver of the modal analysis, alone (its compiler memory: CMakeLists.txt).
#include "azimuth/blade/hodges_beam/detail/modal_eigen.hxx"

// Definition of the modal analysis's dense eigendecomposition (Eigen's EigenSolver), shared by the
// dense and Arnoldi eigensolvers. Compiled in every translation unit (header-only), or once
// (AZIMUTH_BEAM_SEPARATE_COMPILATION, config.hpp).
#pragma once

#include "azimuth/detail/intrinsics.hpp"  // before Eigen: GCC 12's AVX-512 warnings off

#include <Eigen/Eigenvalues>
#include <string>

#include "azimuth/blade/hodges_beam/detail/modal_access.hpp"

namespace azimuth::detail::beam {

AZIMUTH_BEAM_DECL void beam_access::dense_eigen(const matx& a, Eigen::VectorXcd& values,
                                                Eigen::MatrixXcd& vectors, const char* who) {
  Eigen::EigenSolver<matx> es(a, true);
  if (es.info() != Eigen::Success)
    throw divergence_error(std::string("hodges_beam modes: ") + who + " failed");
  values = es.eigenvalues();
  vectors = es.eigenvectors();
}

}  // namespace azimuth::detail::beam

// Natural frequencies and mode shapes of a Hodges beam linearized about a steady state.
#pragma once

#include <complex>
#include <vector>

#include "azimuth/blade/hodges_beam/hodges_beam.hpp"

namespace azimuth::blade {

/// How the modal eigenproblem is solved.
enum class modal_method {
  automatic,  ///< dense below 240 differential unknowns, Arnoldi above
  dense,      ///< Eigen's dense EigenSolver on the shift-inverted operator (O(n^3))
  arnoldi     ///< Krylov (Arnoldi) on the shift-inverted operator, sparse LU solves (O(n m^2))
};

}  // namespace azimuth::blade

namespace azimuth::blade {

/// The `count` lowest modes of the motion of `beam` linearized about the steady state `s`
/// (a solution of solve_static; gyroscopic, Coriolis and centrifugal terms included), lowest
/// damped frequency first (docs/theory_beam.md §7). The generalized eigenproblem
/// (K + lambda M) x = 0, M singular (the internal forces and reactions have no rates), is solved
/// by shift-invert: the eigenvalues mu of (K + sigma M)^-1 M, lambda = sigma - 1/mu. Small
/// systems use Eigen's dense EigenSolver on the differential unknowns (a few hundred: well
/// within its reach), larger ones Arnoldi with the sparse LU. A zero eigenvalue (a free rigid
/// motion, e.g. the lag of a blade hinged at the rotation axis; K is then singular and a real
/// shift is used) is reported first as a mode of kind rigid with frequency exactly 0, once per
/// rigid motion; then the `count` lowest elastic modes. Modes with a real eigenvalue
/// (overdamped, or a divergence) are elastic with frequency 0. Each mode says which motion
/// dominates it (beam_mode::dominant, by its kinetic-energy share). Mode shapes are normalized
/// to a largest displacement component of 1 (rotation parameters when the mode has no
/// displacement). Throws divergence_error when the linearized system or the eigensolver fails.
AZIMUTH_BEAM_DECL std::vector<beam_mode> beam_modes(const hodges_beam& beam,
                                                    const hodges_beam::state& s,
                                                    hodges_beam::workspace& ws, int count,
                                                    modal_method method = modal_method::automatic);

}  // namespace azimuth::blade

#if !defined(AZIMUTH_BEAM_SEPARATE_COMPILATION)
#include "azimuth/blade/hodges_beam/detail/modal.hxx"
#include "azimuth/blade/hodges_beam/detail/modal_arnoldi.hxx"
#include "azimuth/blade/hodges_beam/detail/modal_dense.hxx"
#include "azimuth/blade/hodges_beam/detail/modal_eigen.hxx"
#endif

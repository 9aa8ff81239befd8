// Parameters and statistics of the treecode: plain data, the same for every instruction set.
#pragma once

#include <cstddef>

#include "azimuth/core/error.hpp"

namespace azimuth::vpm {

// Outside the instruction set's inline namespace (detail/simd_isa.hpp): nothing here depends on
// the compile target, and the precompiled kernels of azimuth::compiled take and return these types
// whatever instruction set runs them (detail/dispatch_table.hpp).

/// Parameters of the treecode (docs/treecode.md: theory, error, the choice of the defaults).
struct tree_params {
  /// Opening angle: a source cell B acts on a target cell A through its multipole expansion
  /// when R_A + R_B < theta |c_A - c_B| (R: radius of the cell's points about its centre c).
  /// 0: every interaction is direct (the result is the direct sum). In [0, 1).
  double theta = 0.5;
  /// Order p of the Cartesian multipole expansions (moments of degree <= p of the vector
  /// strengths; local expansions of degree p + 2). 2 (quadrupole) .. 10.
  int order = 6;
  /// Points per leaf of the (binary Morton) tree.
  std::size_t leaf_size = 48;
  /// The far field uses the singular kernel; a cell pair is far only if its closest possible
  /// points are at least rho_c s apart (s: the largest core of the pair), where rho_c is the
  /// distance / core ratio at which the estimated relative RMS error of using the singular
  /// kernel for all pairs beyond rho_c s (random uniform field) is this tolerance, for the
  /// velocity and for its gradient (detail::far_field_rho; Winckelmans-Leonard 5e-5: rho_c = 7.7,
  /// Gaussian: 4.6, Rosenhead-Moore: 38, singular: 0).
  double regularization_tolerance = 5e-5;

  /// Throws parameter_error naming the first invalid member.
  void validate() const {
    require_finite(theta, "tree_params.theta");
    require(theta >= 0 && theta < 1, "tree_params.theta", "must be in [0, 1), got ", theta);
    require(order >= 2 && order <= 10, "tree_params.order", "must be in 2 .. 10, got ", order);
    require(leaf_size >= 1 && leaf_size <= 4096, "tree_params.leaf_size",
            "must be in 1 .. 4096, got ", leaf_size);
    require_positive(regularization_tolerance, "tree_params.regularization_tolerance");
    require(regularization_tolerance < 1, "tree_params.regularization_tolerance", "must be < 1");
  }
};

/// What the last tree evaluation did: counts and wall-clock times of its phases [s]
/// (tree_workspace::stats, tree_evaluator::stats).
struct tree_stats {
  std::size_t source_nodes = 0, target_nodes = 0, source_leaves = 0, target_leaves = 0;
  std::size_t m2l = 0;         ///< M2L operations (cell pairs through expansions)
  double near_pairs = 0;       ///< pair interactions of the near field
  double near_lane_pairs = 0;  ///< the same counted over whole register blocks (padding included)
  double build_s = 0;          ///< trees and packing
  double upward_s = 0;         ///< P2M and M2M
  double descent_s = 0;        ///< the descent: M2L, L2L, near field, L2P
};

}  // namespace azimuth::vpm

// Element and node residuals of the mixed Hodges beam and their analytic Jacobians.
#pragma once

#include <array>

#include "azimuth/blade/hodges_beam/detail/rotation.hpp"
#include "azimuth/blade/hodges_beam/model.hpp"
#include "azimuth/detail/config.hpp"

/// Notation (docs/theory_beam.md): a = the rotating frame every vector is written in, b = the
/// undeformed section axes (C0 = C^ab at the element midpoint), B = the deformed ones
/// (C^aB = R(c) C0). Nodal unknowns u, c, V, Omega (a components; V, Omega inertial), element
/// unknowns F, M (internal force and moment, B components).
namespace azimuth::detail::beam {

using blade::mat6;
using blade::vec6;

/// Immutable per-element data.
struct element_data {
  double length = 0;
  vec3 chord = vec3::Zero();
  mat3 cab = mat3::Identity();
  mat6 compliance = mat6::Zero();
  mat6 mass = mat6::Zero();  ///< per unit length, section axes
};

/// Physical kinematic values at one node (a components).
struct node_values {
  vec3 u, c, v, w;    ///< displacement, WM parameters, velocity, angular velocity
  vec3 v_dot, w_dot;  ///< rates of V and Omega
};

/// Distributed loads of one element lumped at its two nodes (consistent shares of the linear
/// shape functions): dead in a components, follower as given in the undeformed orientation.
struct element_loads {
  vec3 f1 = vec3::Zero(), m1 = vec3::Zero(), f2 = vec3::Zero(), m2 = vec3::Zero();
  vec3 ff1 = vec3::Zero(), mf1 = vec3::Zero(), ff2 = vec3::Zero(), mf2 = vec3::Zero();
};

/// Element rows: 0-2 compatibility of u, 3-5 of c, 6-11 equilibrium of node 1 (force, moment),
/// 12-17 of node 2. Columns: node 1 (u 0, c 3, V 6, Omega 9), node 2 (12, 15, 18, 21), F 24, M 27
/// (the V, Omega columns stay zero: the element carries no inertia).
struct element_eval {
  Eigen::Matrix<double, 18, 1> r;
  Eigen::Matrix<double, 18, 30> k;  ///< d r / d (values); the element has no rates
};

/// d(mu_a z)/dc for mu_a = A mu A^T, A = diag(Ce, Ce), Ce = R(c) C0 (6x3).
AZIMUTH_BEAM_DECL Eigen::Matrix<double, 6, 3> d_mass_a(const vec3& cb, const mat3& c0,
                                                       const mat3& ce, const mat6& mu,
                                                       const vec6& z);

/// Residual (and, when `jacobian`, its derivatives) of one element: compatibility and the
/// internal force and moment it applies to its nodes, with its distributed loads (the nodes
/// carry the inertia, node_residual).
AZIMUTH_BEAM_DECL void element_residual(const element_data& ed, const node_values& n1,
                                        const node_values& n2, const vec3& f, const vec3& mo,
                                        const element_loads& ld, bool jacobian, element_eval& out);

/// Kinetic energy of a node's lumped mass: (1/2) y^T mu_a y, mu_a = A M A^T, A = diag(R(c), R(c)).
inline double node_kinetic_energy(const mat6& mass, const node_values& nv) {
  const mat3 r = wm::rotation(nv.c);
  vec6 yb;
  yb << r.transpose() * nv.v, r.transpose() * nv.w;
  return 0.5 * yb.dot(mass * yb);
}

/// Strain energy of one element: (L/2) [F; M]^T S [F; M].
inline double element_strain_energy(const element_data& ed, const vec3& f, const vec3& mo) {
  vec6 fm;
  fm << f, mo;
  return 0.5 * ed.length * fm.dot(ed.compliance * fm);
}

/// How a node's six "slot" unknowns map to its kinematics and reactions (boundary conditions).
/// Slot k is a displacement / rotation-parameter component along the condition's axes when free,
/// the reaction force / moment component when prescribed.
struct node_condition {
  bool interior = true;
  std::array<bool, 6> prescribed{};
  mat6 kin = mat6::Identity();   ///< d(u, c)/d(slots)
  mat6 reaction = mat6::Zero();  ///< (F, M) reaction = reaction * slots
  mat6 fixed = mat6::Zero();     ///< (u, c) prescribed part = fixed * values
  mat3 taxes = mat3::Identity(), raxes = mat3::Identity();
};

inline node_condition make_node_condition(const blade::end_condition& ec) {
  node_condition nc;
  nc.interior = false;
  nc.prescribed = ec.prescribed;
  nc.taxes = ec.translation_axes;
  nc.raxes = ec.rotation_axes;
  nc.kin.setZero();
  for (int k = 0; k < 3; ++k) {
    const auto tcol = ec.translation_axes.col(k);
    const auto rcol = ec.rotation_axes.col(k);
    if (ec.prescribed[k]) {
      nc.reaction.block<3, 1>(0, k) = tcol;
      nc.fixed.block<3, 1>(0, k) = tcol;
    } else {
      nc.kin.block<3, 1>(0, k) = tcol;
    }
    if (ec.prescribed[3 + k]) {
      nc.reaction.block<3, 1>(3, 3 + k) = rcol;
      nc.fixed.block<3, 1>(3, 3 + k) = rcol;
    } else {
      nc.kin.block<3, 1>(3, 3 + k) = rcol;
    }
  }
  return nc;
}

/// Node rows: 0-5 equilibrium (force, moment), 6-11 kinematics (velocity, angular velocity).
/// Columns: slots 0-5, V 6-8, Omega 9-11.
struct node_eval {
  Eigen::Matrix<double, 12, 1> r;
  Eigen::Matrix<double, 12, 12> k;
  Eigen::Matrix<double, 12, 12> m;
};

/// Point loads at a node: dead (a components) and follower (undeformed orientation).
struct node_loads {
  vec3 f = vec3::Zero(), m = vec3::Zero(), ff = vec3::Zero(), mf = vec3::Zero();
};

/// Residual of one node: its lumped mass (inertia and weight), reactions and point loads in its
/// equilibrium rows (the elements add their internal forces), and its kinematic rows
/// u_dot - V + omega x (x + u), c_dot - H(c) (Omega - omega). The lumped mass is a rigid body of
/// 6x6 mass matrix `mass` (about the node, rotating-frame axes of the undeformed beam) turned by
/// R(c) and moving with (V, Omega): inertial force dP/dt + omega x P, moment
/// dH/dt + omega x H + V x P (P, H: momenta; rates of their a components).
AZIMUTH_BEAM_DECL void node_residual(const node_condition& nc, const vec3& x, const vec6& slots,
                                     const node_values& nv, const vec3& u_dot, const vec3& c_dot,
                                     const vec3& omega, const vec3& gravity, const mat6& mass,
                                     bool has_mass, const node_loads& ld, bool jacobian,
                                     node_eval& out);

}  // namespace azimuth::detail::beam

#if !defined(AZIMUTH_BEAM_SEPARATE_COMPILATION)
#include "azimuth/blade/hodges_beam/detail/kernels.hxx"
#endif

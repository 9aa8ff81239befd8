// Definition of the modal analysis's dense eigensolver (Eigen's EigenSolver on the shift-inverted
// operator). Compiled in every translation unit (header-only), or once (config.hpp).
#pragma once

#include "azimuth/detail/intrinsics.hpp"  // before Eigen: GCC 12's AVX-512 warnings off

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <complex>
#include <vector>

#include "azimuth/blade/hodges_beam/detail/modal_access.hpp"

namespace azimuth::detail::beam {

AZIMUTH_BEAM_DECL beam_access::eigenpairs beam_access::dense(const hodges_beam& beam,
                                                             hodges_beam::workspace& ws,
                                                             const sparse& m) {
  const auto& sys = beam.sys_;
  const int n = sys.size();
  std::vector<int> d;  // differential unknowns: non-zero columns of M
  for (int j = 0; j < n; ++j) {
    bool nz = false;
    for (int q = m.outerIndexPtr()[j]; q < m.outerIndexPtr()[j + 1]; ++q)
      nz = nz || m.valuePtr()[q] != 0;
    if (nz) d.push_back(j);
  }
  const int nd = static_cast<int>(d.size());
  matx rhs = matx::Zero(n, nd);
  for (int c = 0; c < nd; ++c)
    for (int q = m.outerIndexPtr()[d[c]]; q < m.outerIndexPtr()[d[c] + 1]; ++q)
      rhs(m.innerIndexPtr()[q], c) = m.valuePtr()[q];
  const matx xs = ws.lu_->solve(rhs);
  matx a(nd, nd);
  for (int r = 0; r < nd; ++r) a.row(r) = xs.row(d[r]);
  Eigen::VectorXcd lam;
  Eigen::MatrixXcd ev;
  dense_eigen(a, lam, ev, "the dense eigensolver");
  eigenpairs out;
  std::vector<int> idx(nd);
  for (int i = 0; i < nd; ++i) idx[i] = i;
  std::sort(idx.begin(), idx.end(),
            [&](int x, int y) { return std::abs(lam[x]) > std::abs(lam[y]); });
  out.vectors = Eigen::MatrixXcd::Zero(n, nd);
  for (int k = 0; k < nd; ++k) {
    out.mu.push_back(lam[idx[k]]);
    for (int r = 0; r < nd; ++r) out.vectors(d[r], k) = ev(r, idx[k]);
  }
  return out;
}

}  // namespace azimuth::detail::beam

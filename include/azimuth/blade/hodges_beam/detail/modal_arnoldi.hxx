// Definition of the modal analysis's Arnoldi eigensolver (Krylov on the shift-inverted operator,
// sparse LU solves). Compiled in every translation unit (header-only), or once (config.hpp).
#pragma once

#include "azimuth/detail/intrinsics.hpp"  // before Eigen: GCC 12's AVX-512 warnings off

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <complex>
#include <vector>

#include "azimuth/blade/hodges_beam/detail/modal_access.hpp"

namespace azimuth::detail::beam {

AZIMUTH_BEAM_DECL beam_access::eigenpairs beam_access::arnoldi(const hodges_beam& beam,
                                                               hodges_beam::workspace& ws,
                                                               const sparse& m, int wanted) {
  const int n = beam.sys_.size();
  auto op = [&](const vecx& y, vecx& out) {
    out = m * y;
    out = ws.lu_->solve(out);
  };
  vecx r0(n), w(n);
  unsigned long long seed = 0x9e3779b97f4a7c15ULL;
  for (int i = 0; i < n; ++i) {
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    r0[i] = static_cast<double>(seed >> 11) / 9007199254740992.0 - 0.5;
  }
  int dim = std::min(n, std::max(2 * wanted + 20, 40));
  for (;;) {
    matx v = matx::Zero(n, dim + 1), h = matx::Zero(dim + 1, dim);
    op(r0, w);  // start in the range of A (purges the algebraic, infinite-eigenvalue part)
    v.col(0) = w / w.norm();
    int mdim = dim;
    for (int j = 0; j < dim; ++j) {
      op(v.col(j), w);
      for (int pass = 0; pass < 2; ++pass) {  // Gram-Schmidt with re-orthogonalization
        const vecx c = v.leftCols(j + 1).transpose() * w;
        w -= v.leftCols(j + 1) * c;
        h.col(j).head(j + 1) += c;
      }
      h(j + 1, j) = w.norm();
      if (h(j + 1, j) <= 1e-14 * h.col(j).head(j + 1).norm()) {  // invariant subspace
        mdim = j + 1;
        break;
      }
      v.col(j + 1) = w / h(j + 1, j);
    }
    Eigen::VectorXcd lam;
    Eigen::MatrixXcd ev;
    dense_eigen(h.topLeftCorner(mdim, mdim), lam, ev, "the Arnoldi eigensolver");
    std::vector<int> idx(mdim);
    for (int i = 0; i < mdim; ++i) idx[i] = i;
    std::sort(idx.begin(), idx.end(),
              [&](int x, int y) { return std::abs(lam[x]) > std::abs(lam[y]); });
    const int check = std::min(mdim, 2 * wanted + 4);
    const double beta = mdim < dim ? 0.0 : h(mdim, mdim - 1);
    bool ok = true;
    for (int k = 0; k < check && ok; ++k) {
      const auto y = ev.col(idx[k]);
      const double res = std::abs(beta) * std::abs(y[mdim - 1]) / y.norm();
      ok = res <= 1e-10 * std::abs(lam[idx[k]]);
    }
    if (ok || dim >= n) {
      eigenpairs out;
      out.vectors.resize(n, check);
      for (int k = 0; k < check; ++k) {
        out.mu.push_back(lam[idx[k]]);
        out.vectors.col(k) = v.leftCols(mdim).cast<std::complex<double>>() * ev.col(idx[k]);
      }
      return out;
    }
    dim = std::min(n, 2 * dim);
  }
}

}  // namespace azimuth::detail::beam

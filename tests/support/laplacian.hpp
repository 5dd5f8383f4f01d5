#pragma once
// The 7-point Laplacian of an n³ grid with a diagonal shift: SPD for shift > 0, and its Cholesky factor fills like
// a 3D mesh's (n⁴ entries), the test matrix of the linear solvers.
#include <vector>

#include <Eigen/SparseCore>

namespace framesim::testing {

inline Eigen::SparseMatrix<double> laplacian(int n, double shift) {
  std::vector<Eigen::Triplet<double>> t;
  const auto id = [n](int i, int j, int k) { return i + n * (j + n * k); };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        t.emplace_back(id(i, j, k), id(i, j, k), 6.0 + shift);
        if (i + 1 < n) {
          t.emplace_back(id(i, j, k), id(i + 1, j, k), -1.0);
          t.emplace_back(id(i + 1, j, k), id(i, j, k), -1.0);
        }
        if (j + 1 < n) {
          t.emplace_back(id(i, j, k), id(i, j + 1, k), -1.0);
          t.emplace_back(id(i, j + 1, k), id(i, j, k), -1.0);
        }
        if (k + 1 < n) {
          t.emplace_back(id(i, j, k), id(i, j, k + 1), -1.0);
          t.emplace_back(id(i, j, k + 1), id(i, j, k), -1.0);
        }
      }
  Eigen::SparseMatrix<double> A(n * n * n, n * n * n);
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

} // namespace framesim::testing

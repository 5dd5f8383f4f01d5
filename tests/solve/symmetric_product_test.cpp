// solve::symmetric_times: the column-parallel product of the lagged factorisation's conjugate gradients.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include <Eigen/SparseCore>
#include <tbb/global_control.h>

#include "framesim/core/error.hpp"
#include "framesim/solve/symmetric_product.hpp"

namespace framesim::solve {
namespace {

/// A random symmetric n×n matrix with about `per_column` entries per column, both triangles stored.
Eigen::SparseMatrix<double> random_symmetric(int n, int per_column, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> row(0, n - 1);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> entries;
  for (int j = 0; j < n; ++j) {
    entries.emplace_back(j, j, 4.0 + value(rng));
    for (int e = 0; e < per_column / 2; ++e) {
      const int i = row(rng);
      const double v = value(rng);
      entries.emplace_back(i, j, v);
      entries.emplace_back(j, i, v);
    }
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  A.makeCompressed();
  return A;
}

TEST(SymmetricTimes, EqualsTheProductSmallAndLarge) {
  for (const int n : {7, 3000}) { // below and above the serial threshold
    const Eigen::SparseMatrix<double> A = random_symmetric(n, 20, 3);
    ASSERT_EQ((A - Eigen::SparseMatrix<double>(A.transpose())).norm(), 0.0);
    const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
    Eigen::VectorXd y;
    symmetric_times(A, x, y);
    const Eigen::VectorXd expected = A * x;
    ASSERT_EQ(y.size(), n);
    EXPECT_LT((y - expected).cwiseAbs().maxCoeff(), 1e-13 * expected.cwiseAbs().maxCoeff()) << n;
  }
}

TEST(SymmetricTimes, SameBitsOnOneAndTwoThreads) {
  const Eigen::SparseMatrix<double> A = random_symmetric(5000, 30, 11);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(A.cols(), 0.5, -3.0);
  Eigen::VectorXd one, two;
  {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    symmetric_times(A, x, one);
  }
  {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    symmetric_times(A, x, two);
  }
  EXPECT_EQ(one, two);
}

TEST(SymmetricTimes, RejectsMismatchedSizes) {
  const Eigen::SparseMatrix<double> A = random_symmetric(10, 4, 1);
  Eigen::VectorXd y;
  EXPECT_THROW(symmetric_times(A, Eigen::VectorXd::Ones(9), y), InternalError);
}

} // namespace
} // namespace framesim::solve

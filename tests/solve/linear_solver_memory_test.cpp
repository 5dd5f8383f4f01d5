// The sparse Cholesky factor's memory is checked after the symbolic analysis, from CHOLMOD's own plan: a factor
// past --max-memory is refused before it is allocated, with its size; discard_factorization() makes the next
// factorize() compute afresh, the same bits as a new solver.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <Eigen/SparseCore>

#include "framesim/core/error.hpp"
#include "framesim/core/memory.hpp"
#include "framesim/solve/linear_solver.hpp"

namespace framesim {
namespace {

/// The 7-point Laplacian of an n³ grid plus the identity: SPD, and its factor fills like a 3D mesh's (n^4 entries).
Eigen::SparseMatrix<double> laplacian(int n) {
  std::vector<Eigen::Triplet<double>> t;
  const auto id = [n](int i, int j, int k) { return i + n * (j + n * k); };
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        t.emplace_back(id(i, j, k), id(i, j, k), 7.0);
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

struct LimitGuard {
  ~LimitGuard() { set_memory_limit(0); }
};

TEST(LinearSolverMemory, AFactorPastTheLimitIsRefusedBeforeItIsAllocated) {
  const LimitGuard guard;
  const Eigen::SparseMatrix<double> A = laplacian(30); // 27,000 unknowns: a factor of tens of MB
  set_memory_limit(resident_memory() + (1ULL << 20));
  solve::LinearSolver solver(solve::LinearSolverKind::SUPERNODAL_LLT);
  try {
    (void)solver.factorize(A);
    ADD_FAILURE() << "a factor past --max-memory was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("the sparse Cholesky factor of 27000 unknowns needs about"), std::string::npos) << what;
    EXPECT_NE(what.find("MB"), std::string::npos) << what;
    EXPECT_NE(what.find("two_level_cg"), std::string::npos) << what;
  }
  set_memory_limit(resident_memory() + (2ULL << 30));
  solve::LinearSolver roomy(solve::LinearSolverKind::SUPERNODAL_LLT);
  ASSERT_TRUE(roomy.factorize(A));
}

TEST(LinearSolverMemory, ADiscardedFactorisationIsComputedAfreshWithTheSameBits) {
  const Eigen::SparseMatrix<double> A = laplacian(12);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(A.rows(), -1.0, 2.0);
  solve::LinearSolver fresh(solve::LinearSolverKind::SUPERNODAL_LLT);
  ASSERT_TRUE(fresh.factorize(A));
  Eigen::VectorXd x_fresh;
  ASSERT_TRUE(fresh.solve(b, x_fresh));

  solve::LinearSolver reused(solve::LinearSolverKind::SUPERNODAL_LLT);
  ASSERT_TRUE(reused.factorize(A));
  ASSERT_TRUE(reused.factorize(A)); // the same matrix: kept
  EXPECT_EQ(reused.numeric_factorizations(), 1);
  reused.discard_factorization();
  ASSERT_TRUE(reused.factorize(A)); // discarded: factorised again, on the kept symbolic analysis
  EXPECT_EQ(reused.numeric_factorizations(), 2);
  Eigen::VectorXd x;
  ASSERT_TRUE(reused.solve(b, x));
  EXPECT_TRUE(x == x_fresh) << "max difference " << (x - x_fresh).cwiseAbs().maxCoeff();
}

} // namespace
} // namespace framesim

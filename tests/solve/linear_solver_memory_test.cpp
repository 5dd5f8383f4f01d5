// The sparse Cholesky factor's memory is checked after the symbolic analysis, from CHOLMOD's own plan: a factor
// past --max-memory is refused before it is allocated, with its size; discard_factorization() makes the next
// factorize() compute afresh, the same bits as a new solver.
#include <gtest/gtest.h>

#include <string>

#include "framesim/core/error.hpp"
#include "framesim/core/memory.hpp"
#include "framesim/solve/linear_solver.hpp"
#include "support/laplacian.hpp"

namespace framesim {
namespace {

/// The 7-point Laplacian of an n³ grid plus the identity: SPD, its factor filling like a 3D mesh's.
Eigen::SparseMatrix<double> laplacian(int n) {
  return testing::laplacian(n, 1.0);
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

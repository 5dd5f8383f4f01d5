#include <gtest/gtest.h>

#include <random>
#include <set>
#include <string_view>

#include <Eigen/Dense>

#include "framesim/solve/linear_solver.hpp"
#include "support/laplacian.hpp"

namespace framesim {
namespace {

// A 3D 7-point Laplacian plus a diagonal shift: sparse, SPD, 12³ = 1728 unknowns.
using testing::laplacian;

class LinearSolverKinds : public ::testing::TestWithParam<solve::LinearSolverKind> {};

TEST_P(LinearSolverKinds, SolvesSpdSystemsAndCachesTheSymbolicFactorisation) {
  const auto A = laplacian(12, 0.1);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  Eigen::VectorXd b(A.rows());
  for (auto& x : b)
    x = normal(rng);
  solve::LinearSolver solver(GetParam());
  for (int round = 0; round < 3; ++round) {
    const Eigen::SparseMatrix<double> M = A * (1.0 + round); // same pattern, new values
    ASSERT_TRUE(solver.factorize(M));
    Eigen::VectorXd x;
    ASSERT_TRUE(solver.solve(b, x));
    EXPECT_LT((M * x - b).norm() / b.norm(), 1e-10);
  }
  if (GetParam() != solve::LinearSolverKind::DENSE_LDLT) {
    EXPECT_EQ(solver.symbolic_factorizations(), 1);
  }
}

TEST_P(LinearSolverKinds, ReportsIndefiniteMatricesInsteadOfThrowing) {
  Eigen::SparseMatrix<double> A = laplacian(5, 0.0);
  A.coeffRef(7, 7) = -50.0;
  solve::LinearSolver solver(GetParam());
  EXPECT_FALSE(solver.factorize(A));
  Eigen::VectorXd x;
  EXPECT_FALSE(solver.solve(Eigen::VectorXd::Ones(A.rows()), x));
}

INSTANTIATE_TEST_SUITE_P(Kinds, LinearSolverKinds,
                         ::testing::Values(solve::LinearSolverKind::SIMPLICIAL_LDLT,
                                           solve::LinearSolverKind::SUPERNODAL_LLT,
                                           solve::LinearSolverKind::DENSE_LDLT));

TEST(LinearSolver, NewPatternTriggersNewAnalysisAndAutoPicksBySize) {
  solve::LinearSolver solver(solve::LinearSolverKind::SUPERNODAL_LLT);
  ASSERT_TRUE(solver.factorize(laplacian(6, 0.1)));
  ASSERT_TRUE(solver.factorize(laplacian(7, 0.1)));
  EXPECT_EQ(solver.symbolic_factorizations(), 2);
  solve::LinearSolver small;
  ASSERT_TRUE(small.factorize(laplacian(3, 0.1)));
  EXPECT_EQ(small.kind(), solve::LinearSolverKind::DENSE_LDLT);
  solve::LinearSolver large;
  ASSERT_TRUE(large.factorize(laplacian(8, 0.1)));
  EXPECT_EQ(large.kind(), solve::LinearSolverKind::SUPERNODAL_LLT);
}

TEST(LinearSolver, EveryKindHasItsOwnName) {
  // The scene reader finds a kind by its to_string() name, so the names must differ.
  std::set<std::string_view> names;
  for (const solve::LinearSolverKind kind :
       {solve::LinearSolverKind::AUTO, solve::LinearSolverKind::SIMPLICIAL_LDLT,
        solve::LinearSolverKind::SUPERNODAL_LLT, solve::LinearSolverKind::DENSE_LDLT,
        solve::LinearSolverKind::TWO_LEVEL_CG}) {
    EXPECT_NE(solve::to_string(kind), "?");
    EXPECT_TRUE(names.insert(solve::to_string(kind)).second) << solve::to_string(kind);
  }
  EXPECT_EQ(solve::to_string(solve::LinearSolverKind::SUPERNODAL_LLT), "cholmod");
}

} // namespace
} // namespace framesim

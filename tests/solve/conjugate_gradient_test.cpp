// Preconditioned conjugate gradients (solve/conjugate_gradient.hpp) and LinearSolverKind::CONJUGATE_GRADIENT:
// the answer of a direct solve to the tolerance, the failure paths (indefinite matrix, iteration cap).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>

#include "framesim/solve/conjugate_gradient.hpp"
#include "framesim/solve/linear_solver.hpp"

namespace solve = framesim::solve;

namespace {

/// The 3-component Laplacian of an n×n×n grid graph with Dirichlet ends, plus a coupling between the components of
/// a node: symmetric positive definite, 3n³ unknowns, both triangles stored.
Eigen::SparseMatrix<double> grid_matrix(int n, double coupling, double shift) {
  const auto id = [n](int i, int j, int k) { return (i + n * (j + n * k)); };
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const int a = id(i, j, k);
        for (int c = 0; c < 3; ++c) {
          t.emplace_back(3 * a + c, 3 * a + c, 6.0 + shift);
          for (int d = 0; d < 3; ++d)
            if (d != c)
              t.emplace_back(3 * a + c, 3 * a + d, coupling);
        }
        const int next[3] = {i + 1 < n ? id(i + 1, j, k) : -1, j + 1 < n ? id(i, j + 1, k) : -1,
                             k + 1 < n ? id(i, j, k + 1) : -1};
        for (const int b : next)
          if (b >= 0)
            for (int c = 0; c < 3; ++c) {
              t.emplace_back(3 * a + c, 3 * b + c, -1.0);
              t.emplace_back(3 * b + c, 3 * a + c, -1.0);
            }
      }
  Eigen::SparseMatrix<double> A(3 * n * n * n, 3 * n * n * n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

Eigen::VectorXd right_hand_side(Eigen::Index size) {
  Eigen::VectorXd b(size);
  for (Eigen::Index i = 0; i < size; ++i)
    b[i] = std::sin(0.37 * static_cast<double>(i)) + 0.1;
  return b;
}

class ConjugateGradientPreconditioners : public ::testing::TestWithParam<solve::Preconditioner> {};

} // namespace

TEST_P(ConjugateGradientPreconditioners, ReachesTheToleranceAndTheDirectSolution) {
  const Eigen::SparseMatrix<double> A = grid_matrix(6, 0.5, 0.01);
  const Eigen::VectorXd b = right_hand_side(A.rows());
  solve::LinearSolver direct(solve::LinearSolverKind::SUPERNODAL_LLT);
  ASSERT_TRUE(direct.factorize(A));
  Eigen::VectorXd x_direct;
  ASSERT_TRUE(direct.solve(b, x_direct));

  solve::ConjugateGradientOptions options;
  options.tolerance = 1e-10;
  options.preconditioner = GetParam();
  solve::ConjugateGradient cg(options);
  ASSERT_TRUE(cg.compute(A));
  Eigen::VectorXd x;
  ASSERT_TRUE(cg.solve(b, x));
  EXPECT_GT(cg.iterations(), 1);
  // The true residual meets the tolerance, and the error is bounded by cond(A) times it.
  EXPECT_LE((b - A * x).norm(), options.tolerance * b.norm());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Eigen::MatrixXd(A), Eigen::EigenvaluesOnly);
  const double condition = eig.eigenvalues().maxCoeff() / eig.eigenvalues().minCoeff();
  EXPECT_LE((x - x_direct).norm(), condition * options.tolerance * x_direct.norm());
}

INSTANTIATE_TEST_SUITE_P(Both, ConjugateGradientPreconditioners,
                         ::testing::Values(solve::Preconditioner::INCOMPLETE_CHOLESKY,
                                           solve::Preconditioner::BLOCK_JACOBI),
                         [](const auto& info) { return std::string(solve::to_string(info.param)); });

TEST(ConjugateGradient, AsALinearSolverKindItSolvesWithoutAFactor) {
  const Eigen::SparseMatrix<double> A = grid_matrix(8, 0.3, 0.0);
  const Eigen::VectorXd b = right_hand_side(A.rows());
  solve::LinearSolver solver(solve::LinearSolverKind::CONJUGATE_GRADIENT);
  solve::ConjugateGradientOptions options;
  options.tolerance = 1e-12;
  solver.set_conjugate_gradient_options(options);
  ASSERT_TRUE(solver.factorize(A));
  EXPECT_EQ(solver.kind(), solve::LinearSolverKind::CONJUGATE_GRADIENT);
  EXPECT_EQ(solver.symbolic_factorizations(), 0);
  Eigen::VectorXd x;
  ASSERT_TRUE(solver.solve(b, x));
  EXPECT_LE((b - A * x).norm(), 1e-12 * b.norm());
  EXPECT_GT(solver.conjugate_gradient_iterations(), 0);
  solve::LinearSolverKind parsed{};
  ASSERT_TRUE(solve::parse_linear_solver_kind("cg", parsed));
  EXPECT_EQ(parsed, solve::LinearSolverKind::CONJUGATE_GRADIENT);
}

TEST(ConjugateGradient, IterationCapIsAFailureNotAnAnswer) {
  const Eigen::SparseMatrix<double> A = grid_matrix(10, 0.5, 0.0);
  solve::ConjugateGradientOptions options;
  options.max_iterations = 2;
  options.preconditioner = solve::Preconditioner::BLOCK_JACOBI;
  solve::ConjugateGradient cg(options);
  ASSERT_TRUE(cg.compute(A));
  Eigen::VectorXd x;
  EXPECT_FALSE(cg.solve(right_hand_side(A.rows()), x));
  EXPECT_EQ(cg.iterations(), 2);
  EXPECT_GT(cg.relative_residual(), options.tolerance);
  EXPECT_FALSE(cg.negative_curvature());
}

TEST(ConjugateGradient, IndefiniteMatrixIsReported) {
  // Positive diagonal blocks (so block Jacobi builds) but strong negative couplings: indefinite.
  Eigen::SparseMatrix<double> A = grid_matrix(4, 0.0, -5.5);
  for (Eigen::Index c = 0; c < A.cols(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it)
      if (it.row() == c)
        it.valueRef() = 0.5;
  solve::ConjugateGradientOptions options;
  options.preconditioner = solve::Preconditioner::BLOCK_JACOBI;
  solve::ConjugateGradient cg(options);
  ASSERT_TRUE(cg.compute(A));
  Eigen::VectorXd x;
  EXPECT_FALSE(cg.solve(right_hand_side(A.rows()), x));
  EXPECT_TRUE(cg.negative_curvature());
}

TEST(ConjugateGradient, NonPositiveDiagonalBlockFailsTheBlockJacobiPreconditioner) {
  Eigen::SparseMatrix<double> A = grid_matrix(3, 0.0, 0.0);
  A.coeffRef(4, 4) = -1.0;
  solve::ConjugateGradientOptions options;
  options.preconditioner = solve::Preconditioner::BLOCK_JACOBI;
  solve::ConjugateGradient cg(options);
  EXPECT_FALSE(cg.compute(A));
  solve::LinearSolver solver(solve::LinearSolverKind::CONJUGATE_GRADIENT);
  solver.set_conjugate_gradient_options(options);
  EXPECT_FALSE(solver.factorize(A));
  Eigen::VectorXd x;
  EXPECT_FALSE(solver.solve(Eigen::VectorXd::Ones(A.rows()), x));
}

TEST(ConjugateGradient, ZeroRightHandSideGivesZero) {
  const Eigen::SparseMatrix<double> A = grid_matrix(3, 0.2, 0.0);
  solve::ConjugateGradient cg;
  ASSERT_TRUE(cg.compute(A));
  Eigen::VectorXd x = Eigen::VectorXd::Ones(A.rows());
  EXPECT_TRUE(cg.solve(Eigen::VectorXd::Zero(A.rows()), x));
  EXPECT_EQ(x.norm(), 0.0);
  EXPECT_EQ(cg.iterations(), 0);
}

TEST(ConjugateGradient, PreconditionerNamesRoundTrip) {
  for (const solve::Preconditioner p :
       {solve::Preconditioner::INCOMPLETE_CHOLESKY, solve::Preconditioner::BLOCK_JACOBI}) {
    solve::Preconditioner parsed{};
    ASSERT_TRUE(solve::parse_preconditioner(solve::to_string(p), parsed));
    EXPECT_EQ(parsed, p);
  }
  solve::Preconditioner parsed{};
  EXPECT_FALSE(solve::parse_preconditioner("ilu", parsed));
}

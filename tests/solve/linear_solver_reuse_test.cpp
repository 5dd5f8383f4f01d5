// LinearSolver keeps its last factorisation when factorize() gets the same matrix (pattern and values, bit for bit),
// refactorises on any change, never reuses a failed one; lagged factorisation solves by preconditioned CG.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "framesim/solve/linear_solver.hpp"
#include "framesim/solve/sparse_patterns.hpp"

namespace framesim {
namespace {

using solve::LinearSolverKind;

/// A random symmetric sparse matrix, n × n, about 2·`per_row` off-diagonal entries per row in [−1, 1], with a
/// diagonal of 1 + the row's absolute sum: strictly diagonally dominant, so SPD.
Eigen::SparseMatrix<double> random_spd(int n, std::uint64_t seed, int per_row = 4) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> index(0, n - 1);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  std::vector<double> row_sum(static_cast<std::size_t>(n), 0.0);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < per_row; ++k) {
      const int j = index(rng);
      if (j == i)
        continue;
      const double v = value(rng);
      t.emplace_back(i, j, v);
      t.emplace_back(j, i, v);
      row_sum[static_cast<std::size_t>(i)] += std::abs(v);
      row_sum[static_cast<std::size_t>(j)] += std::abs(v);
    }
  for (int i = 0; i < n; ++i)
    t.emplace_back(i, i, 1.0 + row_sum[static_cast<std::size_t>(i)]);
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

Eigen::VectorXd random_vector(Eigen::Index n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::VectorXd b(n);
  for (double& x : b)
    x = normal(rng);
  return b;
}

/// The first stored off-diagonal entry (r, c), r < c, of a symmetric A.
std::pair<Eigen::Index, Eigen::Index> some_off_diagonal(const Eigen::SparseMatrix<double>& A) {
  for (Eigen::Index c = 0; c < A.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it)
      if (it.row() < c)
        return {it.row(), c};
  return {-1, -1};
}

double relative_residual(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& x, const Eigen::VectorXd& b) {
  return (A * x - b).norm() / b.norm();
}

std::string kind_name(LinearSolverKind kind) {
  return std::string(solve::to_string(kind));
}

class LinearSolverReuse : public ::testing::TestWithParam<std::tuple<LinearSolverKind, int>> {};

TEST_P(LinearSolverReuse, SameMatrixKeepsTheFactorisationChangedValuesRefactorise) {
  const auto [kind, n] = GetParam();
  SCOPED_TRACE(kind_name(kind) + " n = " + std::to_string(n));
  Eigen::SparseMatrix<double> A = random_spd(n, 7 + static_cast<std::uint64_t>(n));
  const Eigen::VectorXd b = random_vector(n, 8);
  solve::LinearSolver solver(kind);

  ASSERT_TRUE(solver.factorize(A));
  if (kind == LinearSolverKind::AUTO) {
    EXPECT_EQ(solver.kind(), n < 200 ? LinearSolverKind::DENSE_LDLT : LinearSolverKind::SUPERNODAL_LLT);
  } else {
    EXPECT_EQ(solver.kind(), kind);
  }
  Eigen::VectorXd x1, x2;
  ASSERT_TRUE(solver.solve(b, x1));
  EXPECT_LT(relative_residual(A, x1, b), 1e-10);
  EXPECT_EQ(solver.numeric_factorizations(), 1);
  EXPECT_EQ(solver.reused_factorizations(), 0);

  // The same matrix (another object with the same bits): kept.
  const Eigen::SparseMatrix<double> copy = A;
  ASSERT_TRUE(solver.factorize(copy));
  EXPECT_EQ(solver.numeric_factorizations(), 1);
  EXPECT_EQ(solver.reused_factorizations(), 1);
  ASSERT_TRUE(solver.solve(b, x2));
  EXPECT_TRUE(x1 == x2) << "the kept factorisation gives other bits";

  // One value changed symmetrically (still diagonally dominant): refactorised, and the new system is solved.
  const auto [r, c] = some_off_diagonal(A);
  ASSERT_GE(r, 0);
  A.coeffRef(r, c) += 0.25;
  A.coeffRef(c, r) += 0.25;
  A.coeffRef(r, r) += 0.25;
  A.coeffRef(c, c) += 0.25;
  ASSERT_TRUE(A.isCompressed());
  ASSERT_TRUE(solver.factorize(A));
  EXPECT_EQ(solver.numeric_factorizations(), 2);
  EXPECT_EQ(solver.reused_factorizations(), 1);
  Eigen::VectorXd x3;
  ASSERT_TRUE(solver.solve(b, x3));
  EXPECT_LT(relative_residual(A, x3, b), 1e-10);
  EXPECT_GT(relative_residual(A, x1, b), 1e-6) << "the change does not matter: the test could not see a reuse";
  if (kind != LinearSolverKind::DENSE_LDLT && solver.kind() != LinearSolverKind::DENSE_LDLT) {
    EXPECT_EQ(solver.symbolic_factorizations(), 1) << "same pattern: no new analysis";
  }

  // Only the last matrix is kept: the first one again is factorised anew.
  ASSERT_TRUE(solver.factorize(copy));
  EXPECT_EQ(solver.numeric_factorizations(), 3);
  Eigen::VectorXd x4;
  ASSERT_TRUE(solver.solve(b, x4));
  EXPECT_LT(relative_residual(copy, x4, b), 1e-10);

  // A single-bit change of one value is a change.
  Eigen::SparseMatrix<double> nudged = copy;
  nudged.valuePtr()[0] = std::nextafter(nudged.valuePtr()[0], 10.0);
  ASSERT_TRUE(solver.factorize(nudged));
  EXPECT_EQ(solver.numeric_factorizations(), 4);
  EXPECT_EQ(solver.reused_factorizations(), 1);
}

TEST_P(LinearSolverReuse, SameValuesInAnotherPatternAreNotReused) {
  const auto [kind, n] = GetParam();
  SCOPED_TRACE(kind_name(kind) + " n = " + std::to_string(n));
  const Eigen::SparseMatrix<double> A = random_spd(n, 9);
  // The same matrix with one more (explicit zero) entry pair: equal values, another pattern.
  Eigen::SparseMatrix<double> B = A;
  Eigen::Index r = 0, c = 1;
  while (B.coeff(r, c) != 0.0)
    ++c;
  B.insert(r, c) = 0.0;
  B.insert(c, r) = 0.0;
  B.makeCompressed();
  ASSERT_EQ(B.nonZeros(), A.nonZeros() + 2);
  solve::LinearSolver solver(kind);
  ASSERT_TRUE(solver.factorize(A));
  ASSERT_TRUE(solver.factorize(B));
  EXPECT_EQ(solver.numeric_factorizations(), 2);
  EXPECT_EQ(solver.reused_factorizations(), 0);
  const Eigen::VectorXd b = random_vector(n, 10);
  Eigen::VectorXd x;
  ASSERT_TRUE(solver.solve(b, x));
  EXPECT_LT(relative_residual(B, x, b), 1e-10);
}

TEST_P(LinearSolverReuse, FailedFactorisationIsNotReused) {
  const auto [kind, n] = GetParam();
  SCOPED_TRACE(kind_name(kind) + " n = " + std::to_string(n));
  const Eigen::SparseMatrix<double> A = random_spd(n, 11);
  Eigen::SparseMatrix<double> indefinite = A;
  indefinite.coeffRef(n / 2, n / 2) = -50.0;
  const Eigen::VectorXd b = random_vector(n, 12);
  solve::LinearSolver solver(kind);
  Eigen::VectorXd x;

  EXPECT_FALSE(solver.factorize(indefinite));
  EXPECT_FALSE(solver.factorize(indefinite)) << "a failed factorisation was kept as if it had succeeded";
  EXPECT_EQ(solver.reused_factorizations(), 0);
  EXPECT_EQ(solver.numeric_factorizations(), 2);
  EXPECT_FALSE(solver.solve(b, x));

  // After a success, a failure, then the successful matrix again: it solves that system (whether refactorised or
  // not), and the indefinite one still fails.
  ASSERT_TRUE(solver.factorize(A));
  EXPECT_FALSE(solver.factorize(indefinite));
  EXPECT_FALSE(solver.solve(b, x)) << "solve() after a failed factorisation";
  ASSERT_TRUE(solver.factorize(A));
  ASSERT_TRUE(solver.solve(b, x));
  EXPECT_LT(relative_residual(A, x, b), 1e-10);
  EXPECT_FALSE(solver.factorize(indefinite));
  EXPECT_EQ(solver.reused_factorizations() + solver.numeric_factorizations(), 6) << "every call counted once";
}

std::string param_name(const ::testing::TestParamInfo<std::tuple<LinearSolverKind, int>>& info) {
  return kind_name(std::get<0>(info.param)) + "_" + std::to_string(std::get<1>(info.param));
}

INSTANTIATE_TEST_SUITE_P(LinearSolverReuse, LinearSolverReuse,
                         ::testing::Combine(::testing::Values(LinearSolverKind::AUTO, LinearSolverKind::SIMPLICIAL_LDLT,
                                                              LinearSolverKind::SUPERNODAL_LLT,
                                                              LinearSolverKind::DENSE_LDLT),
                                            ::testing::Values(250, 120)),
                         param_name);

TEST(LinearSolverLagged, SlowlyChangingMatricesAreSolvedByPreconditionedCgWithoutFactorising) {
  const int n = 1500; // above LinearSolver::LAGGED_MIN_UNKNOWNS
  const Eigen::SparseMatrix<double> A = random_spd(n, 21);
  const Eigen::VectorXd b = random_vector(n, 22);
  for (const LinearSolverKind kind : {LinearSolverKind::SUPERNODAL_LLT, LinearSolverKind::SIMPLICIAL_LDLT}) {
    solve::LinearSolver solver(kind);
    solver.set_lagged_factorization(true);
    ASSERT_TRUE(solver.factorize(A));
    Eigen::VectorXd x;
    ASSERT_TRUE(solver.solve(b, x));
    EXPECT_EQ(solver.numeric_factorizations(), 1);
    // A few per cent change of every value (same pattern): CG on the new matrix, preconditioned by the old factor.
    Eigen::SparseMatrix<double> B = A;
    for (Eigen::Index k = 0; k < B.nonZeros(); ++k)
      B.valuePtr()[k] *= 1.0 + 0.02 * std::sin(static_cast<double>(k));
    B = Eigen::SparseMatrix<double>(0.5 * (B + Eigen::SparseMatrix<double>(B.transpose())));
    ASSERT_TRUE(solver.factorize(B));
    ASSERT_TRUE(solver.solve(b, x));
    EXPECT_EQ(solver.numeric_factorizations(), 1) << "the old factorisation was to serve";
    EXPECT_EQ(solver.lagged_solves(), 1);
    EXPECT_GT(solver.lagged_iterations(), 0);
    EXPECT_LE(solver.lagged_iterations(), solve::LinearSolver::LAGGED_MAX_ITERATIONS);
    EXPECT_LT(relative_residual(B, x, b), 10 * solve::LinearSolver::LAGGED_TOLERANCE);
    // The same without lagging: a factorisation per matrix, the same answer to round-off.
    solve::LinearSolver direct(kind);
    ASSERT_TRUE(direct.factorize(B));
    Eigen::VectorXd y;
    ASSERT_TRUE(direct.solve(b, y));
    EXPECT_LT((x - y).norm(), 1e-8 * y.norm());
  }
}

TEST(LinearSolverLagged, AnIndefiniteMatrixIsFactorisedAndReportedAsADirectSolveWould) {
  const int n = 1200;
  const Eigen::SparseMatrix<double> A = random_spd(n, 23);
  const Eigen::VectorXd b = random_vector(n, 24);
  solve::LinearSolver solver(LinearSolverKind::SUPERNODAL_LLT);
  solver.set_lagged_factorization(true);
  ASSERT_TRUE(solver.factorize(A));
  Eigen::VectorXd x;
  ASSERT_TRUE(solver.solve(b, x));
  // Flip the sign of the whole matrix: CG meets negative curvature at once, a proof that −A is not positive
  // definite, so solve() says so without factorising.
  const Eigen::SparseMatrix<double> negative = -A;
  EXPECT_TRUE(solver.factorize(negative)); // deferred: the answer comes with the solve
  EXPECT_FALSE(solver.solve(b, x));
  EXPECT_EQ(solver.numeric_factorizations(), 1);
  // Back to A: its own factorisation is still there (bitwise the same matrix), no CG needed.
  ASSERT_TRUE(solver.factorize(A));
  ASSERT_TRUE(solver.solve(b, x));
  EXPECT_LT(relative_residual(A, x, b), 1e-10);
  EXPECT_EQ(solver.numeric_factorizations(), 1);
  EXPECT_EQ(solver.reused_factorizations(), 1);
  // A slightly indefinite matrix whose CG does not meet negative curvature at once still fails honestly:
  // −A again after A, with a fresh solver without lagging, fails in the factorisation.
  solve::LinearSolver direct(LinearSolverKind::SUPERNODAL_LLT);
  EXPECT_FALSE(direct.factorize(negative));
}

TEST(LinearSolverLagged, AFarAwayMatrixGetsAFreshFactorisation) {
  const int n = 1200;
  const Eigen::SparseMatrix<double> A = random_spd(n, 25);
  const Eigen::SparseMatrix<double> far = random_spd(n, 25, 4); // same pattern (same seed), then values scrambled
  Eigen::SparseMatrix<double> B = far;
  std::mt19937_64 rng(26);
  std::uniform_real_distribution<double> scale(0.01, 100.0);
  Eigen::VectorXd d(n);
  for (double& v : d)
    v = scale(rng);
  B = Eigen::SparseMatrix<double>(d.asDiagonal() * B * d.asDiagonal()); // badly scaled: the old factor is no help
  ASSERT_TRUE(solve::same_pattern(A, B));
  const Eigen::VectorXd b = random_vector(n, 27);
  solve::LinearSolver solver(LinearSolverKind::SUPERNODAL_LLT);
  solver.set_lagged_factorization(true);
  ASSERT_TRUE(solver.factorize(A));
  ASSERT_TRUE(solver.factorize(B));
  Eigen::VectorXd x;
  ASSERT_TRUE(solver.solve(b, x));
  EXPECT_LT(relative_residual(B, x, b), 1e-9);
  EXPECT_EQ(solver.numeric_factorizations(), 2) << "CG without a useful preconditioner must give up and factorise";
}

} // namespace
} // namespace framesim

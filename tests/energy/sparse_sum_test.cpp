// SparseSum and SparseRestriction (energy/sparse_sum.hpp): cached union patterns give Eigen's results bit for bit,
// and a changed pattern is noticed.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "framesim/energy/sparse_sum.hpp"

namespace framesim::energy {
namespace {

Eigen::SparseMatrix<double> random_sparse(int n, double density, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), p(0.0, 1.0);
  std::vector<Eigen::Triplet<double>> t;
  for (int c = 0; c < n; ++c)
    for (int r = 0; r < n; ++r)
      if (p(rng) < density)
        t.emplace_back(r, c, u(rng));
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  A.makeCompressed();
  return A;
}

bool identical(const Eigen::SparseMatrix<double>& a, const Eigen::SparseMatrix<double>& b) {
  if (a.rows() != b.rows() || a.nonZeros() != b.nonZeros())
    return false;
  for (Eigen::Index c = 0; c <= a.outerSize(); ++c)
    if (a.outerIndexPtr()[c] != b.outerIndexPtr()[c])
      return false;
  for (Eigen::Index k = 0; k < a.nonZeros(); ++k)
    if (a.innerIndexPtr()[k] != b.innerIndexPtr()[k] || a.valuePtr()[k] != b.valuePtr()[k])
      return false;
  return true;
}

TEST(SparseSum, EqualsEigenSumsBitForBitAndNoticesPatternChanges) {
  std::mt19937 rng(3);
  SparseSum sum;
  std::vector<Eigen::SparseMatrix<double>> inputs;
  for (int round = 0; round < 6; ++round) {
    // Round 0 sets the patterns, rounds 1–2 keep them (new values), round 3 changes one, 4–5 keep the new ones.
    if (round == 0)
      inputs = {random_sparse(40, 0.1, rng), random_sparse(40, 0.05, rng), random_sparse(40, 0.2, rng)};
    else if (round == 3)
      inputs[1] = random_sparse(40, 0.07, rng);
    else
      for (auto& A : inputs)
        for (Eigen::Index k = 0; k < A.nonZeros(); ++k)
          A.valuePtr()[k] = std::uniform_real_distribution<double>(-2.0, 2.0)(rng);
    const std::vector<double> weights = {1.0, 0.5, -3.0};
    Eigen::SparseMatrix<double> expected(40, 40);
    for (std::size_t t = 0; t < inputs.size(); ++t)
      expected = Eigen::SparseMatrix<double>(expected + weights[t] * inputs[t]);
    EXPECT_TRUE(identical(sum(inputs, weights), expected)) << "round " << round;
  }
}

TEST(SparseRestriction, EqualsTheTripletSubmatrixAndNoticesPatternChanges) {
  std::mt19937 rng(5);
  SparseRestriction restrict;
  std::vector<Eigen::Index> index(30, -1);
  Eigen::Index kept = 0;
  for (int i = 0; i < 30; ++i)
    if (i % 3 != 1)
      index[static_cast<std::size_t>(i)] = kept++;
  Eigen::SparseMatrix<double> A;
  for (int round = 0; round < 4; ++round) {
    if (round % 2 == 0) // rounds 0 and 2: a new pattern; 1 and 3: new values only
      A = random_sparse(30, round == 0 ? 0.15 : 0.3, rng);
    else
      for (Eigen::Index k = 0; k < A.nonZeros(); ++k)
        A.valuePtr()[k] = std::uniform_real_distribution<double>(-2.0, 2.0)(rng);
    std::vector<Eigen::Triplet<double>> t;
    for (Eigen::Index c = 0; c < A.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it)
        if (index[static_cast<std::size_t>(it.row())] >= 0 && index[static_cast<std::size_t>(c)] >= 0)
          t.emplace_back(static_cast<int>(index[static_cast<std::size_t>(it.row())]),
                         static_cast<int>(index[static_cast<std::size_t>(c)]), it.value());
    Eigen::SparseMatrix<double> expected(kept, kept);
    expected.setFromTriplets(t.begin(), t.end());
    EXPECT_TRUE(identical(restrict(A, index, kept), expected)) << "round " << round;
  }
}

} // namespace
} // namespace framesim::energy

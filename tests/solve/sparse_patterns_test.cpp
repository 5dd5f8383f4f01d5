// Fixed patterns and scatter maps (solve/sparse_patterns.hpp): scattering into a union pattern gives Eigen's sums bit
// for bit, a restriction gives the submatrix, composed maps equal two scatters.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <span>
#include <vector>

#include "framesim/solve/sparse_patterns.hpp"

namespace framesim::solve {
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

/// Σ_t w_t A_t by scattering into the union pattern.
Eigen::SparseMatrix<double> scattered_sum(std::span<const Eigen::SparseMatrix<double>> inputs,
                                          std::span<const double> weights) {
  std::vector<Slots> positions;
  Eigen::SparseMatrix<double> sum = union_pattern(inputs, positions);
  for (std::size_t t = 0; t < inputs.size(); ++t)
    scatter_add(values_of(inputs[t]), weights[t], positions[t], values_of(sum));
  return sum;
}

TEST(SparsePatterns, ScatteringIntoTheUnionEqualsEigenSumsBitForBit) {
  std::mt19937 rng(3);
  for (int round = 0; round < 4; ++round) {
    const std::vector<Eigen::SparseMatrix<double>> inputs = {
        random_sparse(40, 0.1, rng), random_sparse(40, 0.05 * (round + 1), rng), random_sparse(40, 0.2, rng)};
    const std::vector<double> weights = {1.0, 0.5, -3.0};
    Eigen::SparseMatrix<double> expected(40, 40);
    for (std::size_t t = 0; t < inputs.size(); ++t)
      expected = Eigen::SparseMatrix<double>(expected + weights[t] * inputs[t]);
    EXPECT_TRUE(identical(scattered_sum(inputs, weights), expected)) << "round " << round;
    EXPECT_TRUE(same_pattern(scattered_sum(inputs, weights), expected));
  }
}

TEST(SparsePatterns, SamePatternComparesIndicesNotValues) {
  std::mt19937 rng(4);
  const Eigen::SparseMatrix<double> A = random_sparse(20, 0.2, rng);
  Eigen::SparseMatrix<double> B = A;
  B.valuePtr()[0] += 1.0;
  EXPECT_TRUE(same_pattern(A, B));
  EXPECT_FALSE(same_pattern(A, random_sparse(20, 0.2, rng)));
  EXPECT_FALSE(same_pattern(A, Eigen::SparseMatrix<double>(21, 20)));
}

TEST(SparsePatterns, RestrictionEqualsTheTripletSubmatrix) {
  std::mt19937 rng(5);
  std::vector<Eigen::Index> index(30, -1);
  Eigen::Index kept = 0;
  for (int i = 0; i < 30; ++i)
    if (i % 3 != 1)
      index[static_cast<std::size_t>(i)] = kept++;
  for (int round = 0; round < 3; ++round) {
    const Eigen::SparseMatrix<double> A = random_sparse(30, 0.1 * (round + 1), rng);
    std::vector<Eigen::Triplet<double>> t;
    for (Eigen::Index c = 0; c < A.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it)
        if (index[static_cast<std::size_t>(it.row())] >= 0 && index[static_cast<std::size_t>(c)] >= 0)
          t.emplace_back(static_cast<int>(index[static_cast<std::size_t>(it.row())]),
                         static_cast<int>(index[static_cast<std::size_t>(c)]), it.value());
    Eigen::SparseMatrix<double> expected(kept, kept);
    expected.setFromTriplets(t.begin(), t.end());
    Slots positions;
    Eigen::SparseMatrix<double> R = restricted_pattern(A, index, kept, positions);
    EXPECT_EQ(std::count_if(positions.begin(), positions.end(), [](std::int32_t p) { return p >= 0; }), R.nonZeros());
    scatter_add(values_of(A), 1.0, positions, values_of(R));
    EXPECT_TRUE(identical(R, expected)) << "round " << round;
  }
}

TEST(SparsePatterns, ComposedSlotsEqualTwoScatters) {
  // inner: 6 source entries into 4 middle slots (one dropped); outer: 4 middle slots into 3 targets (one dropped).
  const Slots inner = {0, 2, -1, 3, 1, 2};
  const Slots outer = {2, -1, 0, 1};
  Slots composed;
  compose_slots(inner, outer, composed);
  EXPECT_EQ(composed, (Slots{2, 0, -1, 1, -1, 0}));
  const std::vector<double> source = {1, 2, 3, 4, 5, 6};
  std::vector<double> middle(4, 0.0), twice(3, 0.0), once(3, 0.0);
  scatter_add(source, 2.0, inner, middle);
  scatter_add(middle, 1.0, outer, twice);
  scatter_add(source, 2.0, composed, once);
  EXPECT_EQ(once, twice);
  EXPECT_THROW(compose_slots(Slots{5}, outer, composed), std::exception);
  EXPECT_THROW(scatter_add(source, 1.0, Slots{0}, once), std::exception);
}

} // namespace
} // namespace framesim::solve

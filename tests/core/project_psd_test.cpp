// core::project_psd at the sizes the library uses (3: a contact point, 9: a law's tangent, 12: a point–triangle
// pair): negative eigenvalues clamped, positive eigenpairs kept, PSD input returned bit for bit.
#include <cstdint>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "framesim/core/project_psd.hpp"

namespace framesim::core {
namespace {

template <int N>
using Matrix = Eigen::Matrix<double, N, N>;

template <int N>
double min_eigenvalue(const Matrix<N>& H) {
  return Eigen::SelfAdjointEigenSolver<Matrix<N>>(0.5 * (H + H.transpose())).eigenvalues().minCoeff();
}

template <int N>
Matrix<N> random_symmetric(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Matrix<N> A;
  for (int i = 0; i < N * N; ++i)
    A(i / N, i % N) = normal(rng);
  return A + A.transpose();
}

template <class T>
class ProjectPsd : public ::testing::Test {};
using Sizes =
    ::testing::Types<std::integral_constant<int, 3>, std::integral_constant<int, 9>, std::integral_constant<int, 12>>;
TYPED_TEST_SUITE(ProjectPsd, Sizes);

TYPED_TEST(ProjectPsd, ClampsNegativeEigenvaluesAndKeepsTheRest) {
  constexpr int N = TypeParam::value;
  for (const std::uint64_t seed : {1U, 2U, 3U, 20240611U}) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    Matrix<N> H = random_symmetric<N>(rng);
    H(0, 0) -= 10.0 * H.norm(); // at least one clearly negative eigenvalue
    ASSERT_LT(min_eigenvalue<N>(H), 0.0);
    const Matrix<N> projected = project_psd<N>(H);
    // Tolerances: the eigendecomposition is accurate to a few eps·‖H‖; 1e-12 leaves room for N up to 12.
    EXPECT_GE(min_eigenvalue<N>(projected), -1e-12 * H.norm());
    // V Λ Vᵀ is symmetric up to a few eps·‖H‖ of round-off in the products.
    EXPECT_LT((projected - projected.transpose()).norm(), 1e-13 * H.norm());
    // The positive eigenpairs are untouched: H − projected is negative semi-definite, of rank = #negative.
    EXPECT_LE(Eigen::SelfAdjointEigenSolver<Matrix<N>>(H - projected).eigenvalues().maxCoeff(), 1e-12 * H.norm());
    // Idempotent: a projected matrix is PSD and comes back as it is (up to the symmetrisation's round-off).
    EXPECT_LE((project_psd<N>(projected) - projected).norm(), 1e-14 * H.norm());
  }
}

TYPED_TEST(ProjectPsd, ReturnsSymmetricPsdMatricesBitForBit) {
  constexpr int N = TypeParam::value;
  std::mt19937_64 rng(7);
  const Matrix<N> A = random_symmetric<N>(rng);
  const Matrix<N> product = A * A.transpose() + Matrix<N>::Identity();
  const Matrix<N> spd = 0.5 * (product + product.transpose()); // symmetric bit for bit (A Aᵀ need not be)
  EXPECT_EQ(project_psd<N>(spd), spd);
  EXPECT_EQ(project_psd<N>(Matrix<N>::Zero()), Matrix<N>::Zero());
  // A rank-one PSD matrix: its zero eigenvalues come out of the solver as ±round-off, not as negatives to clamp.
  const Eigen::Matrix<double, N, 1> g = A.col(0);
  const Matrix<N> outer = g * g.transpose();
  const Matrix<N> rank_one = 0.5 * (outer + outer.transpose());
  EXPECT_EQ(project_psd<N>(rank_one), rank_one);
}

TYPED_TEST(ProjectPsd, ProjectsTheSymmetricPart) {
  constexpr int N = TypeParam::value;
  std::mt19937_64 rng(11);
  const Matrix<N> S = random_symmetric<N>(rng);
  Matrix<N> B;
  for (int i = 0; i < N * N; ++i)
    B(i / N, i % N) = 0.1 * (i % 7) - 0.3;
  const Matrix<N> A = S + (B - B.transpose()); // S plus an antisymmetric part, which the projection ignores
  EXPECT_LE((project_psd<N>(A) - project_psd<N>(S)).norm(), 1e-12 * S.norm());
}

} // namespace
} // namespace framesim::core

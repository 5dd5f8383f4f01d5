// The rotation-variant SVD, the polar decomposition built on it and the rotation derivative ∂R/∂F.
#include <limits>
#include <random>
#include <vector>

#include <Eigen/SVD>

#include <gtest/gtest.h>

#include "constitutive/law_test_support.hpp"
#include "framesim/constitutive/polar_decomposition.hpp"
#include "framesim/constitutive/rotation_variant_svd.hpp"
#include "support/finite_difference.hpp"

namespace framesim::constitutive {
namespace {

// Jacobi SVD is backward stable: reconstruction and orthogonality hold to a few ulps of |F|.
constexpr double ROUND_OFF = 1e-12;

void expect_rotation(const Eigen::Matrix3d& R) {
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), ROUND_OFF);
  EXPECT_NEAR(R.determinant(), 1.0, ROUND_OFF);
}

using testing::DeformationCase;

class SvdRotationVariant : public ::testing::TestWithParam<DeformationCase> {};

TEST_P(SvdRotationVariant, FactorsIntoRotationsWithTheSignOnTheSmallestValue) {
  for (const std::uint64_t seed : testing::test_seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    const Eigen::Matrix3d F = testing::deformation(GetParam(), rng);
    const RotationVariantSvd svd = rotation_variant_svd(F);
    expect_rotation(svd.U);
    expect_rotation(svd.V);
    EXPECT_LT((svd.U * svd.sigma.asDiagonal() * svd.V.transpose() - F).norm(), ROUND_OFF * F.norm());
    EXPECT_GE(svd.sigma[0], svd.sigma[1]);
    EXPECT_GE(svd.sigma[1], std::abs(svd.sigma[2]));
    EXPECT_EQ(svd.sigma[2] < 0.0, F.determinant() < 0.0);
  }
}

TEST_P(SvdRotationVariant, PolarDecompositionIsRotationTimesSymmetric) {
  for (const std::uint64_t seed : testing::test_seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    const Eigen::Matrix3d F = testing::deformation(GetParam(), rng);
    const PolarDecomposition polar = polar_decomposition(F);
    expect_rotation(polar.R);
    EXPECT_LT((polar.S - polar.S.transpose()).norm(), ROUND_OFF * F.norm());
    EXPECT_LT((polar.R * polar.S - F).norm(), ROUND_OFF * F.norm());
  }
}

TEST_P(SvdRotationVariant, RotationDerivativeMatchesFiniteDifferences) {
  // R(F) is smooth here (all σa + σb >= 0.2), with derivatives of size 1/(σa + σb) <= 5; h = 1e-6 gives
  // truncation ~1e-11 and round-off ~1e-10, hence 1e-6.
  for (const std::uint64_t seed : testing::test_seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    const Eigen::Matrix3d F = testing::deformation(GetParam(), rng);
    const auto R = [](const Eigen::VectorXd& f) -> Eigen::VectorXd {
      return flatten(polar_decomposition(unflatten(f)).R);
    };
    const Matrix9d analytic = rotation_derivative(rotation_variant_svd(F));
    const Eigen::MatrixXd numeric = testing::finite_difference_jacobian(R, flatten(F), 1e-6);
    EXPECT_LT(testing::relative_error(analytic, numeric), 1e-6) << analytic << "\nFD\n" << numeric;
  }
}

std::string case_name(const ::testing::TestParamInfo<DeformationCase>& info) {
  return testing::to_string(info.param);
}

INSTANTIATE_TEST_SUITE_P(Svd, SvdRotationVariant,
                         ::testing::Values(DeformationCase::IDENTITY, DeformationCase::RANDOM,
                                           DeformationCase::NEAR_SINGULAR, DeformationCase::INVERTED,
                                           DeformationCase::LARGE_STRETCH),
                         case_name);

TEST(PolarDecomposition, ReflectionGivesTheClosestProperRotation) {
  // diag(1, 1, −1) is a reflection; the closest rotation is I with S = F (σ = 1, 1, −1).
  const Eigen::Matrix3d F = Eigen::Vector3d(1.0, 1.0, -1.0).asDiagonal();
  const PolarDecomposition polar = polar_decomposition(F);
  expect_rotation(polar.R);
  EXPECT_LT((polar.R * polar.S - F).norm(), ROUND_OFF);
  EXPECT_NEAR(polar.S.trace(), 1.0, ROUND_OFF);
}

TEST(PolarDecomposition, RotationIsItsOwnRotation) {
  std::mt19937_64 rng(testing::test_seeds().front());
  const Eigen::Matrix3d Q = testing::random_rotation(rng);
  const PolarDecomposition polar = polar_decomposition(Q);
  EXPECT_LT((polar.R - Q).norm(), ROUND_OFF);
  EXPECT_LT((polar.S - Eigen::Matrix3d::Identity()).norm(), ROUND_OFF);
}

TEST(SvdRotationVariant, DegenerateAndExtremeMatricesAndAgreementWithEigen) {
  // Zero, rank one and two, repeated values, a flattened inverted element, wide scales, and random matrices:
  // reconstruction, rotations, order and sign, and |σ| equal to Eigen's two-sided Jacobi SVD.
  std::mt19937_64 rng(testing::test_seeds().front());
  const Eigen::Matrix3d Q = testing::random_rotation(rng), P = testing::random_rotation(rng);
  std::vector<Eigen::Matrix3d> cases = {
      Eigen::Matrix3d::Zero(),
      Eigen::Matrix3d::Identity(),
      Q,
      Q * Eigen::Vector3d(3.0, 0.0, 0.0).asDiagonal() * P.transpose(),   // rank one
      Q * Eigen::Vector3d(2.0, 1.0, 0.0).asDiagonal() * P.transpose(),   // rank two
      Q * Eigen::Vector3d(2.0, 2.0, 2.0).asDiagonal() * P.transpose(),   // all equal
      Q * Eigen::Vector3d(1.0, 1.0, -1e-9).asDiagonal() * P.transpose(), // flattened, inverted
      Q * Eigen::Vector3d(1.0, 1.0 + 1e-12, 1.0 - 1e-12).asDiagonal() * P.transpose(),
      1e150 * Q,
      1e-150 * Q * Eigen::Vector3d(3.0, 2.0, -1.0).asDiagonal() * P.transpose(),
  };
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    Eigen::Matrix3d F;
    for (int k = 0; k < 9; ++k)
      F.data()[k] = u(rng);
    cases.push_back(F);
  }
  for (std::size_t c = 0; c < cases.size(); ++c) {
    SCOPED_TRACE(::testing::Message() << "case " << c);
    const Eigen::Matrix3d& F = cases[c];
    const RotationVariantSvd svd = rotation_variant_svd(F);
    expect_rotation(svd.U);
    expect_rotation(svd.V);
    const double scale = std::max(F.norm(), std::numeric_limits<double>::min());
    EXPECT_LE((svd.U * svd.sigma.asDiagonal() * svd.V.transpose() - F).norm(), ROUND_OFF * scale);
    EXPECT_GE(svd.sigma[0], svd.sigma[1]);
    EXPECT_GE(svd.sigma[1], std::abs(svd.sigma[2]));
    if (F.determinant() != 0.0) {
      EXPECT_EQ(svd.sigma[2] < 0.0, F.determinant() < 0.0);
    }
    const Eigen::Vector3d reference = Eigen::JacobiSVD<Eigen::Matrix3d>(F).singularValues();
    EXPECT_LE((svd.sigma.cwiseAbs() - reference).norm(), ROUND_OFF * scale);
  }
}

} // namespace
} // namespace framesim::constitutive

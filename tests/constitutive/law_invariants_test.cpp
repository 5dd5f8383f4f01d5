// Invariants every law must satisfy: rest state, frame indifference, isotropy, major symmetry, Hooke's small-strain
// limit.
#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "constitutive/law_test_support.hpp"
#include "framesim/constitutive/constitutive_law.hpp"
#include "framesim/constitutive/linear_elasticity.hpp"
#include "support/finite_difference.hpp"

namespace framesim::constitutive {
namespace {

// Rotating F changes only round-off: a few ulps per product, so 1e-12 relative to max(|value|, μ) is generous
// while any genuine dependence on the rotation would be O(1).
constexpr double ROUND_OFF = 1e-12;

class LawInvariants : public ::testing::TestWithParam<LawKind> {};

TEST_P(LawInvariants, RestStateHasZeroEnergyAndStress) {
  const LawKind kind = GetParam();
  const LameParameters lame = testing::test_lame();
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  EXPECT_NEAR(energy_density(kind, I, lame), 0.0, ROUND_OFF * lame.mu);
  EXPECT_LT(first_piola(kind, I, lame).norm(), ROUND_OFF * lame.mu);
}

TEST_P(LawInvariants, SmallStrainTangentIsHookesWithTheOriginalLameParameters) {
  const LawKind kind = GetParam();
  const LameParameters lame = testing::test_lame();
  const Matrix9d hooke = LinearElasticity::hooke_tangent(lame);
  EXPECT_LT(testing::relative_error(first_piola_derivative(kind, Eigen::Matrix3d::Identity(), lame), hooke), 1e-12)
      << first_piola_derivative(kind, Eigen::Matrix3d::Identity(), lame) << "\nHooke\n"
      << hooke;
}

TEST_P(LawInvariants, TangentHasMajorSymmetry) {
  const LawKind kind = GetParam();
  const LameParameters lame = testing::test_lame();
  for (const std::uint64_t seed : testing::test_seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    const Matrix9d H = first_piola_derivative(kind, testing::random_deformation(rng), lame);
    EXPECT_LT((H - H.transpose()).norm(), ROUND_OFF * H.norm());
  }
}

TEST_P(LawInvariants, FrameIndifference) {
  const LawKind kind = GetParam();
  if (kind == LawKind::LINEAR)
    GTEST_SKIP() << "linear elasticity is invariant to first order only (LinearElasticityRotation tests)";
  const LameParameters lame = testing::test_lame();
  for (const std::uint64_t seed : testing::test_seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    const Eigen::Matrix3d F = testing::random_deformation(rng);
    const Eigen::Matrix3d R = testing::random_rotation(rng);
    const double psi = energy_density(kind, F, lame);
    EXPECT_NEAR(energy_density(kind, R * F, lame), psi, ROUND_OFF * std::max(std::abs(psi), lame.mu));
    EXPECT_LT(testing::relative_error(first_piola(kind, R * F, lame), R * first_piola(kind, F, lame), lame.mu),
              ROUND_OFF);
  }
}

TEST_P(LawInvariants, Isotropy) {
  const LawKind kind = GetParam();
  const LameParameters lame = testing::test_lame();
  for (const std::uint64_t seed : testing::test_seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    const Eigen::Matrix3d F = testing::random_deformation(rng);
    const Eigen::Matrix3d Q = testing::random_rotation(rng);
    const double psi = energy_density(kind, F, lame);
    const double tolerance = ROUND_OFF * std::max(std::abs(psi), lame.mu);
    // Material symmetry proper: rotating the reference and current configurations together.
    EXPECT_NEAR(energy_density(kind, Q.transpose() * F * Q, lame), psi, tolerance);
    // Rotating the reference configuration alone; the linear law is not frame indifferent, so it fails this.
    if (kind != LawKind::LINEAR) {
      EXPECT_NEAR(energy_density(kind, F * Q, lame), psi, tolerance);
    }
  }
}

std::string law_name(const ::testing::TestParamInfo<LawKind>& info) {
  return std::string(to_string(info.param));
}

INSTANTIATE_TEST_SUITE_P(Law, LawInvariants, ::testing::ValuesIn(all_law_kinds().begin(), all_law_kinds().end()),
                         law_name);

/// A random unit axis.
Eigen::Vector3d random_axis(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  return Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
}

TEST(LawLinearElasticityRotation, InvariantToFirstOrderOnly) {
  const LameParameters lame = testing::test_lame();
  const std::uint64_t seed = testing::test_seeds().front();
  SCOPED_TRACE(::testing::Message() << "seed " << seed);
  std::mt19937_64 rng(seed);
  const Eigen::Vector3d axis = random_axis(rng);
  const auto R = [&](double theta) { return Eigen::AngleAxisd(theta, axis).toRotationMatrix(); };
  // Infinitesimal rotations (skew W) are in the tangent's null space, since sym(W) = 0.
  Eigen::Matrix3d W;
  W << 0.0, -axis.z(), axis.y(), axis.z(), 0.0, -axis.x(), -axis.y(), axis.x(), 0.0;
  EXPECT_LT((LinearElasticity::hooke_tangent(lame) * flatten(W)).norm(), 1e-12 * lame.mu);
  // A finite rotation by θ gives sym(R) − I = (cos θ − 1)(I − axis axisᵀ) = O(θ²): P = O(θ²) and ψ = O(θ⁴), so
  // halving θ divides P by 4 and ψ by 16 (up to O(θ²) relative), and a quarter turn is far from stress-free.
  const double theta = 1e-2;
  const double P_ratio =
      LinearElasticity::first_piola(R(theta), lame).norm() / LinearElasticity::first_piola(R(theta / 2), lame).norm();
  const double psi_ratio =
      LinearElasticity::energy_density(R(theta), lame) / LinearElasticity::energy_density(R(theta / 2), lame);
  EXPECT_NEAR(P_ratio, 4.0, 1e-3);
  EXPECT_NEAR(psi_ratio, 16.0, 1e-2);
  EXPECT_GT(LinearElasticity::energy_density(R(std::numbers::pi / 2), lame), 0.1 * lame.mu);
}

} // namespace
} // namespace framesim::constitutive

// PSD projection of 9×9 tangents, alone and through every law's project_psd flag.
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "constitutive/law_test_support.hpp"
#include "framesim/constitutive/constitutive_law.hpp"
#include "framesim/constitutive/project_psd.hpp"

namespace framesim::constitutive {
namespace {

double min_eigenvalue(const Matrix9d& H) {
  return Eigen::SelfAdjointEigenSolver<Matrix9d>(0.5 * (H + H.transpose())).eigenvalues().minCoeff();
}

Matrix9d random_symmetric(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Matrix9d A;
  for (int i = 0; i < 81; ++i)
    A(i / 9, i % 9) = normal(rng);
  return A + A.transpose();
}

TEST(ConstitutiveProjectPsd, ClampsNegativeEigenvaluesAndKeepsTheRest) {
  for (const std::uint64_t seed : testing::test_seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    const Matrix9d H = random_symmetric(rng);
    ASSERT_LT(min_eigenvalue(H), 0.0);
    const Matrix9d projected = project_psd(H);
    EXPECT_GE(min_eigenvalue(projected), -1e-9 * H.norm());
    EXPECT_LT((projected - projected.transpose()).norm(), 1e-12 * H.norm());
    // The positive eigenpairs are untouched: H − projected is negative semi-definite.
    EXPECT_LE(Eigen::SelfAdjointEigenSolver<Matrix9d>(H - projected).eigenvalues().maxCoeff(), 1e-9 * H.norm());
  }
}

TEST(ConstitutiveProjectPsd, LeavesPsdMatricesUnchanged) {
  std::mt19937_64 rng(testing::test_seeds().front());
  const Matrix9d A = random_symmetric(rng);
  const Matrix9d spd = A * A.transpose() + Matrix9d::Identity();
  EXPECT_EQ(project_psd(spd), spd);
  EXPECT_EQ(project_psd(Matrix9d::Zero()), Matrix9d::Zero());
}

class LawProjectedTangent : public ::testing::TestWithParam<LawKind> {};

TEST_P(LawProjectedTangent, IsPsdAndEqualsTheProjectedExactTangent) {
  const LawKind kind = GetParam();
  const LameParameters lame = testing::test_lame();
  for (const std::uint64_t seed : testing::test_seeds())
    for (const auto c : {testing::DeformationCase::RANDOM, testing::DeformationCase::NEAR_SINGULAR,
                         testing::DeformationCase::INVERTED, testing::DeformationCase::LARGE_STRETCH}) {
      if (c == testing::DeformationCase::INVERTED && !defined_when_inverted(kind))
        continue;
      SCOPED_TRACE(::testing::Message() << "seed " << seed << " F " << testing::to_string(c));
      std::mt19937_64 rng(seed);
      const Eigen::Matrix3d F = testing::deformation(c, rng);
      const Matrix9d exact = first_piola_derivative(kind, F, lame);
      const Matrix9d projected = first_piola_derivative(kind, F, lame, true);
      EXPECT_GE(min_eigenvalue(projected), -1e-9 * projected.norm());
      // Laws with a closed-form eigensystem (corotational) project analytically: equal up to round-off.
      EXPECT_LE((projected - project_psd(exact)).norm(), 1e-10 * exact.norm()) << to_string(kind);
      EXPECT_EQ(evaluate(kind, F, lame, true).dPdF, projected);
    }
}

TEST(LawExactTangent, IsIndefiniteUnderInversion) {
  // Sanity check that the projection has work to do: strongly compressed or inverted states of the nonlinear laws
  // have negative tangent eigenvalues (StVK softens, corotational and stable NH have negative twist modes).
  const LameParameters lame = testing::test_lame();
  const Eigen::Matrix3d inverted = Eigen::Vector3d(1.1, 0.9, -0.7).asDiagonal();
  for (const LawKind kind : {LawKind::COROTATIONAL, LawKind::ST_VENANT_KIRCHHOFF, LawKind::STABLE_NEO_HOOKEAN}) {
    SCOPED_TRACE(to_string(kind));
    EXPECT_LT(min_eigenvalue(first_piola_derivative(kind, inverted, lame)), 0.0);
  }
}

std::string law_name(const ::testing::TestParamInfo<LawKind>& info) {
  return std::string(to_string(info.param));
}

INSTANTIATE_TEST_SUITE_P(Law, LawProjectedTangent, ::testing::ValuesIn(all_law_kinds().begin(), all_law_kinds().end()),
                         law_name);

} // namespace
} // namespace framesim::constitutive

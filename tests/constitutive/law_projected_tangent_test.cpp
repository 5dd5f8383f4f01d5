// Every law's projected tangent (the project_psd flag): PSD, and core::project_psd of the exact tangent.
#include <random>
#include <string>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "constitutive/law_test_support.hpp"
#include "framesim/constitutive/constitutive_law.hpp"
#include "framesim/core/project_psd.hpp"
#include "support/law_domain.hpp"

namespace framesim::constitutive {
namespace {

double min_eigenvalue(const Matrix9d& H) {
  return Eigen::SelfAdjointEigenSolver<Matrix9d>(0.5 * (H + H.transpose())).eigenvalues().minCoeff();
}

class LawProjectedTangent : public ::testing::TestWithParam<LawKind> {};

TEST_P(LawProjectedTangent, IsPsdAndEqualsTheProjectedExactTangent) {
  const LawKind kind = GetParam();
  const LameParameters lame = testing::test_lame();
  for (const std::uint64_t seed : testing::test_seeds())
    for (const auto c : {testing::DeformationCase::RANDOM, testing::DeformationCase::NEAR_SINGULAR,
                         testing::DeformationCase::INVERTED, testing::DeformationCase::LARGE_STRETCH}) {
      if (c == testing::DeformationCase::INVERTED && !testing::defined_when_inverted(kind))
        continue;
      SCOPED_TRACE(::testing::Message() << "seed " << seed << " F " << testing::to_string(c));
      std::mt19937_64 rng(seed);
      const Eigen::Matrix3d F = testing::deformation(c, rng);
      const Matrix9d exact = first_piola_derivative(kind, F, lame);
      const Matrix9d projected = first_piola_derivative(kind, F, lame, true);
      EXPECT_GE(min_eigenvalue(projected), -1e-9 * projected.norm());
      // Laws with a closed-form eigensystem (corotational) project analytically: equal up to round-off.
      EXPECT_LE((projected - core::project_psd<9>(exact)).norm(), 1e-10 * exact.norm()) << to_string(kind);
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

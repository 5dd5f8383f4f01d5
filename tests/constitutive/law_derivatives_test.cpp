// ψ → P → ∂P/∂F of every law against central differences (the one finite-difference harness,
// tests/support/finite_difference.hpp).
#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>

#include <gtest/gtest.h>

#include "constitutive/law_test_support.hpp"
#include "framesim/constitutive/constitutive_law.hpp"
#include "framesim/constitutive/rotation_variant_svd.hpp"
#include "support/finite_difference.hpp"
#include "support/law_domain.hpp"

namespace framesim::constitutive {
namespace {

using testing::DeformationCase;

// Tolerances. Central differences with step h have truncation error ~ (h/ℓ)² and round-off ~ eps·|ψ|/(h·|P|),
// where ℓ is the distance from F to where the law's derivatives change quickly: ℓ ≈ 1 in general and
// ℓ ≈ |σ_min| ≈ 1e-3 near a singular F (the J terms). We use h = 1e-6·min(1, 10|σ_min|), so h/ℓ <= 1e-5
// (truncation <= 1e-10) everywhere; round-off is ~1e-10 for h = 1e-6 and ~1e-8 for the near-singular h = 1e-8.
// Errors are relative to max(|analytic|, |FD|, μ): μ sets the stress scale, so an exactly-zero stress (F = I) is
// compared in absolute terms at that scale. Measured worst cases over all laws and seeds 1..8: 3e-9 (general),
// 6e-8 (near-singular, corotational). The tolerances leave 15-30x margin and are still far below the O(1)
// relative error of any wrong or missing term.
constexpr double TOLERANCE = 1e-7;
constexpr double NEAR_SINGULAR_TOLERANCE = 1e-6;

double step_for(const Eigen::Matrix3d& F) {
  const double smallest = rotation_variant_svd(F).sigma.cwiseAbs().minCoeff();
  return 1e-6 * std::min(1.0, 10.0 * smallest);
}

using Param = std::tuple<LawKind, DeformationCase, std::uint64_t>;

class LawDerivatives : public ::testing::TestWithParam<Param> {};

TEST_P(LawDerivatives, StressAndTangentMatchFiniteDifferences) {
  const auto [kind, c, seed] = GetParam();
  if (c == DeformationCase::INVERTED && !testing::defined_when_inverted(kind))
    GTEST_SKIP() << to_string(kind) << " is not defined for det F <= 0";
  std::mt19937_64 rng(seed);
  const Eigen::Matrix3d F = testing::deformation(c, rng);
  SCOPED_TRACE(::testing::Message() << "seed " << seed << " (FRAMESIM_TEST_SEED), law " << to_string(kind) << ", F "
                                    << testing::to_string(c) << ", det F " << F.determinant());
  const LameParameters lame = testing::test_lame();
  const double h = step_for(F);
  const double tolerance = c == DeformationCase::NEAR_SINGULAR ? NEAR_SINGULAR_TOLERANCE : TOLERANCE;

  const auto psi = [&](const Eigen::VectorXd& f) { return energy_density(kind, unflatten(f), lame); };
  const auto P = [&](const Eigen::VectorXd& f) -> Eigen::VectorXd {
    return flatten(first_piola(kind, unflatten(f), lame));
  };
  const Vector9d f = flatten(F);
  const Vector9d analytic_P = flatten(first_piola(kind, F, lame));
  const Matrix9d analytic_dPdF = first_piola_derivative(kind, F, lame);

  const Eigen::VectorXd numeric_P = testing::finite_difference_gradient(psi, f, h);
  EXPECT_LT(testing::relative_error(analytic_P, numeric_P, lame.mu), tolerance) << "analytic P\n"
                                                                                << analytic_P.transpose() << "\nFD\n"
                                                                                << numeric_P.transpose();
  const Eigen::MatrixXd numeric_dPdF = testing::finite_difference_jacobian(P, f, h);
  EXPECT_LT(testing::relative_error(analytic_dPdF, numeric_dPdF, lame.mu), tolerance) << "analytic dP/dF\n"
                                                                                      << analytic_dPdF << "\nFD\n"
                                                                                      << numeric_dPdF;

  // The combined evaluation is the same arithmetic as the three separate kernels.
  const LawEvaluation all = evaluate(kind, F, lame);
  EXPECT_NEAR(all.psi, energy_density(kind, F, lame), 1e-14 * std::max(1.0, std::abs(all.psi)));
  EXPECT_LT(testing::relative_error(flatten(all.P), analytic_P, lame.mu), 1e-14);
  EXPECT_LT(testing::relative_error(all.dPdF, analytic_dPdF, lame.mu), 1e-14);
}

std::string param_name(const ::testing::TestParamInfo<Param>& info) {
  return std::string(to_string(std::get<0>(info.param))) + "_" + testing::to_string(std::get<1>(info.param)) + "_seed" +
         std::to_string(std::get<2>(info.param));
}

INSTANTIATE_TEST_SUITE_P(Law, LawDerivatives,
                         ::testing::Combine(::testing::ValuesIn(all_law_kinds().begin(), all_law_kinds().end()),
                                            ::testing::Values(DeformationCase::IDENTITY, DeformationCase::RANDOM,
                                                              DeformationCase::NEAR_SINGULAR, DeformationCase::INVERTED,
                                                              DeformationCase::LARGE_STRETCH),
                                            ::testing::ValuesIn(testing::test_seeds())),
                         param_name);

} // namespace
} // namespace framesim::constitutive

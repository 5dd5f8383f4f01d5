// Energies and stresses of each law under a uniaxial deformation, against hand-derived closed forms.
#include <cmath>

#include <gtest/gtest.h>

#include "constitutive/law_test_support.hpp"
#include "framesim/constitutive/constitutive_law.hpp"
#include "framesim/constitutive/mooney_rivlin.hpp"
#include "framesim/constitutive/stable_neo_hookean.hpp"

namespace framesim::constitutive {
namespace {

// The closed forms are evaluated with different arithmetic than the kernels; both are a handful of flops, so
// they agree to a few ulps of the larger terms (|ψ| <~ 10 μ here).
constexpr double ROUND_OFF = 1e-12;

/// F = diag(s, 1, 1): uniaxial strain, stretch s along x, no lateral motion.
Eigen::Matrix3d uniaxial(double s) {
  return Eigen::Vector3d(s, 1.0, 1.0).asDiagonal();
}

struct Expected {
  double psi, P11, P22; // P is diagonal: P33 = P22
};

void expect_uniaxial(LawKind kind, double s, const Expected& expected) {
  SCOPED_TRACE(::testing::Message() << to_string(kind) << " stretch " << s);
  const LameParameters lame = testing::test_lame();
  const double scale = lame.mu * std::max(1.0, std::abs(expected.psi) / lame.mu);
  const Eigen::Matrix3d P = first_piola(kind, uniaxial(s), lame);
  EXPECT_NEAR(energy_density(kind, uniaxial(s), lame), expected.psi, ROUND_OFF * scale);
  EXPECT_NEAR(P(0, 0), expected.P11, ROUND_OFF * scale);
  EXPECT_NEAR(P(1, 1), expected.P22, ROUND_OFF * scale);
  EXPECT_NEAR(P(2, 2), expected.P22, ROUND_OFF * scale);
  EXPECT_LT((P - Eigen::Matrix3d(P.diagonal().asDiagonal())).norm(), ROUND_OFF * scale);
}

constexpr double STRETCHES[] = {0.6, 1.5, 3.0};

TEST(LawUniaxial, LinearAndCorotationalAreHookeOnTheEngineeringStrain) {
  const auto [mu, lambda] = testing::test_lame();
  for (const double s : STRETCHES) {
    const double e = s - 1.0;
    const Expected hooke{(mu + 0.5 * lambda) * e * e, (2.0 * mu + lambda) * e, lambda * e};
    expect_uniaxial(LawKind::LINEAR, s, hooke);
    expect_uniaxial(LawKind::COROTATIONAL, s, hooke); // R = I for a positive diagonal F
  }
}

TEST(LawUniaxial, StVenantKirchhoffIsHookeOnTheGreenStrain) {
  const auto [mu, lambda] = testing::test_lame();
  for (const double s : STRETCHES) {
    const double E = 0.5 * (s * s - 1.0);
    expect_uniaxial(LawKind::ST_VENANT_KIRCHHOFF, s,
                    {(mu + 0.5 * lambda) * E * E, s * (2.0 * mu + lambda) * E, lambda * E});
  }
}

TEST(LawUniaxial, StableNeoHookean) {
  const StableNeoHookean::Parameters p = StableNeoHookean::reparameterise(testing::test_lame());
  const double rest = 0.5 * p.lambda * (1.0 - p.alpha) * (1.0 - p.alpha) - 0.5 * p.mu * std::log(4.0);
  for (const double s : STRETCHES) {
    // I_C = s² + 2, J = s, ∂J/∂F = diag(1, s, s).
    const double I_C = s * s + 2.0;
    const double shear = p.mu * (1.0 - 1.0 / (I_C + 1.0));
    const double psi = 0.5 * p.mu * (I_C - 3.0) + 0.5 * p.lambda * (s - p.alpha) * (s - p.alpha) -
                       0.5 * p.mu * std::log(I_C + 1.0) - rest;
    expect_uniaxial(LawKind::STABLE_NEO_HOOKEAN, s,
                    {psi, shear * s + p.lambda * (s - p.alpha), shear + p.lambda * (s - p.alpha) * s});
  }
}

TEST(LawUniaxial, MooneyRivlin) {
  const MooneyRivlin::Parameters p = MooneyRivlin::reparameterise(testing::test_lame());
  for (const double s : STRETCHES) {
    // I1 = s² + 2, I2 = 2s² + 1, J = s: Ī1 = s^(4/3) + 2 s^(−2/3), Ī2 = 2 s^(2/3) + s^(−4/3).
    const double psi = p.c10 * (std::pow(s, 4.0 / 3.0) + 2.0 * std::pow(s, -2.0 / 3.0) - 3.0) +
                       p.c01 * (2.0 * std::pow(s, 2.0 / 3.0) + std::pow(s, -4.0 / 3.0) - 3.0) +
                       0.5 * p.kappa * (s - 1.0) * (s - 1.0);
    // P11 = dψ/ds along the path; P22 = ∂ψ/∂F22 from ∂Ī1/∂F22 = 2 J^(−2/3) − (2/3) Ī1, etc., at F22 = 1.
    const double P11 = (4.0 / 3.0) * p.c10 * (std::pow(s, 1.0 / 3.0) - std::pow(s, -5.0 / 3.0)) +
                       (4.0 / 3.0) * p.c01 * (std::pow(s, -1.0 / 3.0) - std::pow(s, -7.0 / 3.0)) + p.kappa * (s - 1.0);
    const double I1 = s * s + 2.0;
    const double I2 = 2.0 * s * s + 1.0;
    const double j23 = std::pow(s, -2.0 / 3.0);
    const double j43 = std::pow(s, -4.0 / 3.0);
    // ∂I1/∂F22 = 2, ∂I2/∂F22 = 2(I1 − 1) (C22 = 1), ∂J/∂F22 = s.
    const double P22 = p.c10 * j23 * (2.0 - (2.0 / 3.0) * I1) + p.c01 * j43 * (2.0 * (I1 - 1.0) - (4.0 / 3.0) * I2) +
                       p.kappa * (s - 1.0) * s;
    expect_uniaxial(LawKind::MOONEY_RIVLIN, s, {psi, P11, P22});
  }
}

TEST(LawUniaxial, LinearUniaxialStressRecoversYoungsModulus) {
  // F = diag(1 + e, 1 − ν e, 1 − ν e) is Hooke's uniaxial stress state: P11 = E e, lateral stress 0.
  const double E = 1e5, nu = 0.3, e = 1e-3;
  const LameParameters lame = lame_parameters(E, nu);
  const Eigen::Matrix3d F = Eigen::Vector3d(1.0 + e, 1.0 - nu * e, 1.0 - nu * e).asDiagonal();
  const Eigen::Matrix3d P = first_piola(LawKind::LINEAR, F, lame);
  EXPECT_NEAR(P(0, 0), E * e, 1e-12 * E);
  EXPECT_NEAR(P(1, 1), 0.0, 1e-12 * E);
  EXPECT_NEAR(energy_density(LawKind::LINEAR, F, lame), 0.5 * E * e * e, 1e-12 * E * e * e);
}

TEST(LawMooneyRivlin, UndefinedForNonPositiveJacobian) {
  const LameParameters lame = testing::test_lame();
  for (const double s : {0.0, -0.5}) {
    SCOPED_TRACE(::testing::Message() << "stretch " << s);
    const Eigen::Matrix3d F = uniaxial(s);
    EXPECT_EQ(energy_density(LawKind::MOONEY_RIVLIN, F, lame), std::numeric_limits<double>::infinity());
    EXPECT_TRUE(first_piola(LawKind::MOONEY_RIVLIN, F, lame).array().isNaN().all());
    EXPECT_TRUE(first_piola_derivative(LawKind::MOONEY_RIVLIN, F, lame).array().isNaN().all());
    const LawEvaluation all = evaluate(LawKind::MOONEY_RIVLIN, F, lame, true);
    EXPECT_EQ(all.psi, std::numeric_limits<double>::infinity());
    EXPECT_TRUE(all.P.array().isNaN().all());
  }
}

TEST(LawStableNeoHookean, ResistsInversion) {
  // Along F = diag(s, 1, 1) the energy keeps growing as the element is pushed through flat and inverted.
  const LameParameters lame = testing::test_lame();
  double previous = energy_density(LawKind::STABLE_NEO_HOOKEAN, uniaxial(1.0), lame);
  for (double s = 0.9; s > -1.0; s -= 0.1) {
    const double psi = energy_density(LawKind::STABLE_NEO_HOOKEAN, uniaxial(s), lame);
    EXPECT_GT(psi, previous) << "stretch " << s;
    previous = psi;
  }
}

} // namespace
} // namespace framesim::constitutive

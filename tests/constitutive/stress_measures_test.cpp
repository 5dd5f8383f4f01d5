// Cauchy and von Mises stress: uniaxial and pure shear closed forms, hydrostatic gives zero, rotation invariance.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "framesim/constitutive/constitutive_law.hpp"
#include "framesim/constitutive/stress_measures.hpp"

namespace framesim::constitutive {
namespace {

TEST(StressMeasures, VonMisesClosedForms) {
  Eigen::Matrix3d uniaxial = Eigen::Matrix3d::Zero();
  uniaxial(0, 0) = -7.0;
  EXPECT_NEAR(von_mises_stress(uniaxial), 7.0, 1e-14);
  Eigen::Matrix3d shear = Eigen::Matrix3d::Zero();
  shear(0, 1) = shear(1, 0) = 2.0;
  EXPECT_NEAR(von_mises_stress(shear), 2.0 * std::sqrt(3.0), 1e-14);
  EXPECT_NEAR(von_mises_stress(5.0 * Eigen::Matrix3d::Identity()), 0.0, 1e-14);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(von_mises_stress(R * shear * R.transpose()), 2.0 * std::sqrt(3.0), 1e-13);
}

TEST(StressMeasures, CauchyOfAStretchedLinearBarIsUniaxial) {
  // Linear law, ν = 0, stretch ε along x: P = E ε e_x e_xᵀ, σ = P Fᵀ / J = E ε (1 + ε) / (1 + ε) e_x e_xᵀ.
  const auto law = ConstitutiveLaw::from_youngs_modulus(LawKind::LINEAR, 1e6, 0.0);
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 0) = 1.01;
  const Eigen::Matrix3d sigma = cauchy_stress(law.first_piola(F), F);
  EXPECT_NEAR(sigma(0, 0), 1e4, 1e-6);
  EXPECT_NEAR(sigma(1, 1), 0.0, 1e-9);
  EXPECT_NEAR(von_mises_stress(sigma), 1e4, 1e-6);
  // Inverted F: finite (nominal stress).
  F(0, 0) = -0.5;
  EXPECT_TRUE(cauchy_stress(law.first_piola(F), F).allFinite());
}

} // namespace
} // namespace framesim::constitutive

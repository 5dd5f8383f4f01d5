// The exponential map's derivatives at any rotation vector (not only at the identity) against finite differences,
// in every regime a solve meets: near the identity, on both sides of the series/closed-form switch, near and beyond
// a half turn; and the nearest rotation.
#include "framesim/kinematics/rotation_derivatives.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "framesim/kinematics/rigid_transform.hpp"
#include "kinematics/kinematics_test_util.hpp"
#include "kinematics/rigid_test_util.hpp"
#include "support/finite_difference.hpp"

namespace framesim {
namespace {

// Entries of R are O(1) with O(1) derivatives: central differences (h = 1e-6) are accurate to about 1e-10, second
// differences of the first derivative (h = 1e-5) to about 1e-9; 1e-7 hides no O(1) mistake.
constexpr double TOLERANCE = 1e-7;

Eigen::VectorXd flat(const Eigen::Matrix3d& M) {
  return Eigen::Map<const Eigen::VectorXd>(M.data(), 9);
}

TEST(RotationDerivatives, MatchFiniteDifferencesAtAnyAngle) {
  for (const std::uint64_t seed : testing::kinematics_seeds()) {
    std::mt19937_64 rng(seed);
    for (const double angle :
         {0.0, 1e-9, 1e-3, 0.7, 2.5, std::numbers::pi - 1e-3, std::numbers::pi, std::numbers::pi + 0.4,
          kinematics::SERIES_ANGLE - 1e-9, kinematics::SERIES_ANGLE + 1e-9, 5.5}) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed << ", angle " << angle);
      const Eigen::Vector3d theta = angle * testing::random_unit(rng);
      const kinematics::RotationDerivatives d = kinematics::rotation_exp_derivatives(theta);
      EXPECT_LT((d.R - kinematics::rotation_exp_matrix(theta)).cwiseAbs().maxCoeff(), 1e-14);
      const auto R_of = [](const Eigen::VectorXd& t) {
        return flat(kinematics::rotation_exp_matrix(Eigen::Vector3d(t)));
      };
      const Eigen::MatrixXd J = testing::finite_difference_jacobian(R_of, theta);
      for (int k = 0; k < 3; ++k) {
        EXPECT_LT((flat(d.first[k]) - J.col(k)).norm(), TOLERANCE) << "first derivative " << k;
        const auto dR_of = [k](const Eigen::VectorXd& t) {
          return flat(kinematics::rotation_exp_derivatives(Eigen::Vector3d(t)).first[k]);
        };
        const Eigen::MatrixXd J2 = testing::finite_difference_jacobian(dR_of, theta, 1e-5);
        for (int l = 0; l < 3; ++l)
          EXPECT_LT((flat(d.second[k][l]) - J2.col(l)).norm(), TOLERANCE) << "second derivative " << k << l;
      }
    }
  }
}

// The two branches of the scalar factors meet without a jump: one ulp below SERIES_ANGLE (series) and at it
// (closed forms) the second derivatives agree to 1e-13, while the third derivatives (O(1)) change them by about
// 1e-15 over that ulp.
TEST(RotationDerivatives, SeriesAndClosedFormsMeet) {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -1.0, 0.8).normalized();
  const double a = kinematics::SERIES_ANGLE;
  const kinematics::RotationDerivatives below = kinematics::rotation_exp_derivatives(std::nextafter(a, 0.0) * axis);
  const kinematics::RotationDerivatives above = kinematics::rotation_exp_derivatives(a * axis);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LT((below.first[k] - above.first[k]).cwiseAbs().maxCoeff(), 1e-13);
    for (int l = 0; l < 3; ++l)
      EXPECT_LT((below.second[k][l] - above.second[k][l]).cwiseAbs().maxCoeff(), 1e-13);
  }
}

TEST(NearestRotation, IsTheRotationOfAPolarDecompositionAndKeepsRotations) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d R = kinematics::rotation_exp_matrix(3.0 * testing::random_unit(rng));
    EXPECT_LT((kinematics::nearest_rotation(R) - R).cwiseAbs().maxCoeff(), 1e-14);
    // A symmetric positive stretch after the rotation: the polar factor is R again.
    Eigen::Matrix3d S = Eigen::Matrix3d::Random();
    S = S * S.transpose() + Eigen::Matrix3d::Identity();
    const Eigen::Matrix3d A = R * S;
    EXPECT_LT((kinematics::nearest_rotation(A) - R).cwiseAbs().maxCoeff(), 1e-12);
  }
  // A reflection gives a proper rotation.
  EXPECT_NEAR(kinematics::nearest_rotation(Eigen::Vector3d(1, 1, -1).asDiagonal()).determinant(), 1.0, 1e-14);
}

} // namespace
} // namespace framesim

// Frame types: DOF counts, names, and the monomial bases' derivatives against finite differences.
#include <gtest/gtest.h>

#include "framesim/core/error.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/kinematics/monomial_basis.hpp"
#include "support/finite_difference.hpp"

namespace framesim {
namespace {

using kinematics::FrameType;

TEST(KinematicsFrameType, CountsAndNames) {
  EXPECT_EQ(kinematics::dof_count(FrameType::AFFINE), 12);
  EXPECT_EQ(kinematics::dof_count(FrameType::QUADRATIC), 30);
  EXPECT_EQ(kinematics::dof_count(FrameType::QUADRATIC), 3 + 3 * kinematics::monomial_count(FrameType::QUADRATIC));
  EXPECT_LE(kinematics::dof_count(FrameType::QUADRATIC), kinematics::MAX_FRAME_DOFS);
  for (const FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC})
    EXPECT_EQ(kinematics::frame_type_from_name(kinematics::frame_type_name(type), "test"), type);
}

TEST(KinematicsFrameType, UnknownNameIsAnInputErrorNamingWhereAndWhatIsAllowed) {
  try {
    (void)kinematics::frame_type_from_name("rigid", "scene.json: /frames/type");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("scene.json: /frames/type"), std::string::npos) << message;
    EXPECT_NE(message.find("rigid"), std::string::npos) << message;
    EXPECT_NE(message.find("quadratic"), std::string::npos) << message;
  }
}

// The monomials are polynomials of degree <= 2, so central differences are exact up to round-off
// (O(eps/h) = 1e-10 with h = 1e-6): a tolerance of 1e-8 leaves two orders of margin.
TEST(QuadraticBasis, JacobianAndItsDerivativeMatchFiniteDifferences) {
  const Eigen::Vector3d u(0.3, -0.7, 1.1);
  const auto m = [](const Eigen::VectorXd& v) -> Eigen::VectorXd {
    return kinematics::QuadraticBasis::monomials(v.head<3>());
  };
  EXPECT_LT(testing::relative_error(kinematics::QuadraticBasis::jacobian(u), testing::finite_difference_jacobian(m, u)),
            1e-8);
  for (int k = 0; k < 3; ++k) {
    const auto column_k = [](const Eigen::VectorXd& v) -> Eigen::VectorXd {
      // ∂m/∂u_a at v, flattened column-major over (j, a); FD in u_k gives ∂²m_j/∂u_a∂u_k.
      const kinematics::QuadraticBasis::Jacobian J = kinematics::QuadraticBasis::jacobian(v.head<3>());
      return Eigen::Map<const Eigen::VectorXd>(J.data(), J.size());
    };
    const Eigen::MatrixXd fd = testing::finite_difference_jacobian(column_k, u).col(k);
    const kinematics::QuadraticBasis::Jacobian D = kinematics::QuadraticBasis::jacobian_derivative(k);
    EXPECT_LT(testing::relative_error(Eigen::Map<const Eigen::VectorXd>(D.data(), D.size()), fd), 1e-8) << "k " << k;
  }
}

TEST(AffineBasis, IsTheIdentityMap) {
  const Eigen::Vector3d u(0.3, -0.7, 1.1);
  EXPECT_EQ(kinematics::AffineBasis::monomials(u), u);
  EXPECT_EQ(kinematics::AffineBasis::jacobian(u), Eigen::Matrix3d::Identity());
  // The affine monomials are the first three quadratic ones, so the two bases agree on the linear part.
  EXPECT_EQ(kinematics::QuadraticBasis::monomials(u).head<3>(), u);
}

} // namespace
} // namespace framesim

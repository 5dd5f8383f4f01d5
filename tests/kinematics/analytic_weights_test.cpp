// The spatial derivatives themselves: with smooth analytic weights (normalised Gaussians with exact
// gradients and Hessians), F must be the finite-difference derivative in p of x(p), and ∂F/∂p_k that of F(p).
// The q-derivative tests cannot see a wrong F or ∇F formula; these can.
#include <gtest/gtest.h>

#include <random>

#include "framesim/core/tensor_layout.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "kinematics/kinematics_test_util.hpp"
#include "support/finite_difference.hpp"

namespace framesim {
namespace {

using kinematics::FrameType;
using kinematics::LinearMap;
using kinematics::MapOrder;

/// The one-point map at p with Gaussian-Shepard weights of all frames.
LinearMap map_at(FrameType type, const std::vector<Eigen::Vector3d>& frames, const Eigen::Vector3d& p) {
  kinematics::PointInfluences point;
  point.rest_position = p;
  point.influences = testing::gaussian_shepard(p, frames, 0.35);
  return LinearMap(type, frames, std::span(&point, 1), MapOrder::DEFORMATION_GRADIENT_DERIVATIVE);
}

TEST(KinematicsAnalyticWeights, WeightsArePartitionOfUnityWithExactDerivatives) {
  std::mt19937_64 rng(4);
  const auto frames = testing::random_frames(rng, 5);
  const Eigen::Vector3d p(0.4, 0.6, 0.3);
  const auto w = testing::gaussian_shepard(p, frames, 0.35);
  double sum = 0.0;
  Eigen::Vector3d dsum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ddsum = Eigen::Matrix3d::Zero();
  for (const auto& inf : w) {
    sum += inf.weight;
    dsum += inf.gradient;
    ddsum += inf.hessian;
  }
  EXPECT_NEAR(sum, 1.0, 1e-14);
  EXPECT_LT(dsum.norm(), 1e-12);
  EXPECT_LT(ddsum.norm(), 1e-11);
  // The fixture's derivatives are right (else the tests below would prove nothing): FD of w and ∇w in p.
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const auto wi = [&](const Eigen::VectorXd& y) { return testing::gaussian_shepard(y, frames, 0.35)[i].weight; };
    const auto dwi = [&](const Eigen::VectorXd& y) -> Eigen::VectorXd {
      return testing::gaussian_shepard(y, frames, 0.35)[i].gradient;
    };
    EXPECT_LT(testing::relative_error(w[i].gradient, testing::finite_difference_gradient(wi, p)), 1e-7);
    EXPECT_LT(testing::relative_error(w[i].hessian, testing::finite_difference_jacobian(dwi, p)), 1e-7);
  }
}

// Central differences in p of a smooth field: truncation O(h² |f'''|) with |f'''| ~ |q| / σ³ ~ 100 gives 1e-10,
// round-off O(eps |f| / h) ~ 1e-9; relative 1e-6 is well above both and far below any formula error (O(1)).
TEST(KinematicsAnalyticWeights, FAndGradFEqualFiniteDifferencesInP) {
  for (const FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC})
    for (const std::uint64_t seed : testing::kinematics_seeds()) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed << " type " << kinematics::frame_type_name(type));
      std::mt19937_64 rng(seed);
      std::normal_distribution<double> n(0.0, 1.0);
      const auto frames = testing::random_frames(rng, 6);
      Eigen::VectorXd q(static_cast<Eigen::Index>(frames.size()) * kinematics::dof_count(type));
      for (Eigen::Index j = 0; j < q.size(); ++j)
        q[j] = n(rng);
      const Eigen::Vector3d p = Eigen::Vector3d(0.5, 0.5, 0.5) + 0.2 * Eigen::Vector3d(n(rng), n(rng), n(rng));

      const LinearMap at_p = map_at(type, frames, p);
      const Eigen::Matrix3d F = at_p.deformation_gradients(q)[0];
      const kinematics::DeformationGradientDerivative dF = at_p.deformation_gradient_derivatives(q)[0];

      const auto x_of_p = [&](const Eigen::VectorXd& y) -> Eigen::VectorXd {
        return map_at(type, frames, y).points(q)[0];
      };
      const auto F_of_p = [&](const Eigen::VectorXd& y) -> Eigen::VectorXd {
        return flatten(map_at(type, frames, y).deformation_gradients(q)[0]);
      };
      EXPECT_LT(testing::relative_error(F, testing::finite_difference_jacobian(x_of_p, p)), 1e-6);
      const Eigen::MatrixXd dF_fd = testing::finite_difference_jacobian(F_of_p, p); // 9×3, column k = ∂vec(F)/∂p_k
      for (int k = 0; k < 3; ++k)
        EXPECT_LT(testing::relative_error(flatten(dF[static_cast<std::size_t>(k)]), dF_fd.col(k)), 1e-6) << "k " << k;
    }
}

} // namespace
} // namespace framesim

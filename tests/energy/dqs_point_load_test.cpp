// Point forces on points that dual-quaternion skinning moves: the potential is −Σ f·x_DQS, its gradient matches
// finite differences at a twisted state, and a point under one rigid frame keeps linear blending's generalised force.
#include "framesim/energy/dqs_point_load.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "framesim/kinematics/linear_map.hpp"
#include "kinematics/rigid_test_util.hpp"
#include "support/finite_difference.hpp"

namespace framesim {
namespace {

using kinematics::FrameType;

TEST(DqsPointLoad, ThePotentialIsTheWorkOnTheBlendedPointsAndItsGradientIsExact) {
  const FrameType type = FrameType::QUADRATIC;
  const std::vector<Eigen::Vector3d> centres{{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, {0.5, 0.0, 0.0}};
  const std::vector<std::uint8_t> rigid{1, 1, 0};
  std::vector<kinematics::PointInfluences> points;
  std::vector<Eigen::Vector3d> forces;
  for (int i = 0; i < 5; ++i) {
    const double s = 0.1 + 0.2 * i;
    kinematics::PointInfluences p;
    p.rest_position = {s, 0.05, -0.03};
    p.influences = {testing::axial_influence(0, (1 - s) * (1 - s), -2 * (1 - s)),
                    testing::axial_influence(1, s * s, 2 * s), testing::axial_influence(2, 2 * s * (1 - s), 2 - 4 * s)};
    points.push_back(p);
    forces.emplace_back(0.3 * i, -1.0, 0.5);
  }
  const Eigen::VectorXd rest = kinematics::rest_dofs(type, centres);
  Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(rest.size(), -1.0, 1.0);
  const kinematics::DqsMap map(type, centres, rigid, points);
  const energy::DqsPointLoad load(b, map, forces);

  // Frame 1 turned by 2.5 rad about the bar's axis and moved.
  Eigen::VectorXd q = rest;
  const Eigen::Matrix3d R = testing::axis_angle({1.0, 0.2, 0.0}, 2.5).toRotationMatrix();
  const int N = kinematics::dof_count(type);
  const int M = kinematics::monomial_count(type);
  q.segment<3>(N) = Eigen::Vector3d(1.1, 0.2, -0.1);
  for (int r = 0; r < 3; ++r)
    for (int j = 0; j < 3; ++j)
      q[N + 3 + M * r + j] = R(r, j);

  const std::vector<Eigen::Vector3d> x = map.points(q);
  double expected = -b.dot(q);
  for (std::size_t p = 0; p < x.size(); ++p)
    expected -= forces[p].dot(x[p]);
  EXPECT_NEAR(load.value(q), expected, 1e-12 * std::abs(expected));
  const Eigen::VectorXd fd =
      testing::finite_difference_gradient([&](const Eigen::VectorXd& z) { return load.value(z); }, q);
  EXPECT_LT(testing::relative_error(load.gradient(q), fd), 1e-7);
  EXPECT_EQ(load.hessian_pattern().nonZeros(), 0);

  // At rest DQS and linear blending have the same Jacobian along the rigid frames' motions: a translation of
  // every frame does the same work.
  const kinematics::LinearMap linear(type, centres, points, kinematics::MapOrder::POINT);
  const Eigen::VectorXd generalised = b + linear.points_transpose_times(forces);
  Eigen::VectorXd translation = Eigen::VectorXd::Zero(rest.size());
  for (int i = 0; i < 3; ++i)
    translation.segment<3>(i * N) = Eigen::Vector3d(0.2, -0.4, 0.7);
  EXPECT_NEAR(-load.gradient(rest).dot(translation), generalised.dot(translation), 1e-12);
}

} // namespace
} // namespace framesim

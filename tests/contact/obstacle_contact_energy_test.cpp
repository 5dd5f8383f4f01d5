// ObstacleContactEnergy: gradient and Hessian against finite differences (barrier and lagged friction), PSD
// Hessians on curved obstacles, the continuous-collision step bound and the forces it reports.
#include <gtest/gtest.h>

#include <memory>
#include <random>

#include <Eigen/Eigenvalues>

#include "framesim/contact/conservative_advancement.hpp"
#include "framesim/contact/obstacle_contact_energy.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "support/finite_difference.hpp"

namespace framesim::contact {
namespace {

constexpr double DHAT = 0.1;

/// Two affine frames at x = 0 and x = 1 blending points along the bar (weights 1 − s, s), at heights z within d̂
/// of the ground z = 0.
CollisionPoints bar_points() {
  const std::vector<Eigen::Vector3d> frames = {{0, 0, 0}, {1, 0, 0}};
  std::vector<kinematics::PointInfluences> points;
  std::vector<double> areas;
  const double s_values[] = {0.0, 0.2, 0.5, 0.7, 1.0};
  const double heights[] = {0.05, 0.03, 0.06, 0.04, 0.07};
  for (int i = 0; i < 5; ++i) {
    kinematics::PointInfluences p;
    const double s = s_values[i];
    p.rest_position = {s, 0.1 * i, heights[i]};
    p.influences = {{0, 1.0 - s, {-1, 0, 0}, Eigen::Matrix3d::Zero()}, {1, s, {1, 0, 0}, Eigen::Matrix3d::Zero()}};
    points.push_back(p);
    areas.push_back(0.01 * (1 + i));
  }
  CollisionPoints c;
  c.map = kinematics::LinearMap(kinematics::FrameType::AFFINE, frames, points, kinematics::MapOrder::POINT);
  c.areas = areas;
  return c;
}

Eigen::VectorXd rest_q() {
  const std::vector<Eigen::Vector3d> frames = {{0, 0, 0}, {1, 0, 0}};
  return kinematics::rest_dofs(kinematics::FrameType::AFFINE, frames);
}

Eigen::VectorXd perturbed(const Eigen::VectorXd& q, double scale, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd r = q;
  for (Eigen::Index i = 0; i < r.size(); ++i)
    r[i] += scale * u(rng);
  return r;
}

ObstacleContactEnergy ground_energy(double friction) {
  ContactParameters parameters;
  parameters.dhat = DHAT;
  parameters.stiffness = 1e3;
  parameters.friction_smoothing = 4e-3;
  return ObstacleContactEnergy(
      bar_points(), {{std::make_shared<PlaneObstacle>(Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()), friction}},
      parameters);
}

TEST(ObstacleContactEnergy, GradientAndHessianMatchFiniteDifferencesOnTheGround) {
  const std::uint32_t seed = 20261218;
  SCOPED_TRACE(seed);
  ObstacleContactEnergy energy = ground_energy(0.6);
  const Eigen::VectorXd q0 = rest_q();
  energy.lag_friction(q0, 0.0);
  energy.set_time(0.0);
  // Perturbations of 5e-3 give slips on both sides of ε = 4e-3 (stick and slide branches of f₀) and keep every
  // point inside (0, d̂).
  const Eigen::VectorXd q = perturbed(q0, 5e-3, seed);
  ASSERT_GT(energy.min_distance(q), 0.0);
  ASSERT_GT(energy.value(q), 0.0);
  // h = 1e-7 on energies of order 1e-3 J with DOFs of order 1: round-off ~1e-9 relative, truncation ~1e-14.
  const auto value = [&](const Eigen::VectorXd& x) { return energy.value(x); };
  const auto gradient = [&](const Eigen::VectorXd& x) { return energy.gradient(x); };
  const Eigen::VectorXd g = energy.gradient(q);
  EXPECT_LT(testing::relative_error(g, testing::finite_difference_gradient(value, q, 1e-7)), 1e-6);
  // On a plane the barrier's Hessian κ a b'' n nᵀ and friction's are PSD already: the projection changes nothing,
  // so the assembled Hessian is the exact one.
  const Eigen::MatrixXd H = Eigen::MatrixXd(energy.hessian(q));
  EXPECT_LT(testing::relative_error(H, testing::finite_difference_jacobian(gradient, q, 1e-7)), 1e-5);
  EXPECT_LT((H - H.transpose()).norm(), 1e-12 * H.norm());
}

TEST(ObstacleContactEnergy, HessianValuesFollowThePattern) {
  ObstacleContactEnergy energy = ground_energy(0.3);
  const Eigen::VectorXd q0 = rest_q();
  energy.lag_friction(q0, 0.0);
  const Eigen::VectorXd q = perturbed(q0, 3e-3, 7);
  Eigen::SparseMatrix<double> pattern = energy.hessian_pattern();
  std::vector<std::int32_t> slots(static_cast<std::size_t>(pattern.nonZeros()));
  for (std::size_t i = 0; i < slots.size(); ++i)
    slots[i] = static_cast<std::int32_t>(i);
  std::vector<double> values(slots.size(), 0.0);
  energy.add_hessian_values(q, solve::Tangent::CONFIGURED, 2.0, slots, values);
  std::copy(values.begin(), values.end(), pattern.valuePtr());
  EXPECT_LT((Eigen::MatrixXd(pattern) - 2.0 * Eigen::MatrixXd(energy.hessian(q))).norm(), 1e-12);
}

TEST(ObstacleContactEnergy, CurvedObstaclesGiveExactGradientsAndPsdHessians) {
  const std::uint32_t seed = 99;
  SCOPED_TRACE(seed);
  ContactParameters parameters;
  parameters.dhat = DHAT;
  parameters.stiffness = 1e3;
  // A sphere just below the bar's middle and a capsule along it: points within d̂ of both.
  std::vector<ObstacleContact> obstacles = {
      {std::make_shared<SphereObstacle>(Eigen::Vector3d(0.5, 0.2, -0.3), 0.32), 0.0},
      {std::make_shared<CapsuleObstacle>(Eigen::Vector3d(-0.2, 0.2, 0.16), Eigen::Vector3d(1.2, 0.2, 0.16), 0.06),
       0.0}};
  ObstacleContactEnergy energy(bar_points(), obstacles, parameters);
  const Eigen::VectorXd q = perturbed(rest_q(), 2e-3, seed);
  ASSERT_GT(energy.min_distance(q), 0.0);
  ContactForces f = energy.forces(q);
  ASSERT_GT(f.active, 2);
  const auto value = [&](const Eigen::VectorXd& x) { return energy.value(x); };
  EXPECT_LT(testing::relative_error(energy.gradient(q), testing::finite_difference_gradient(value, q, 1e-7)), 1e-6);
  const Eigen::MatrixXd H = Eigen::MatrixXd(energy.hessian(q));
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(H);
  EXPECT_GE(eigen.eigenvalues().minCoeff(), -1e-9 * eigen.eigenvalues().cwiseAbs().maxCoeff());
}

TEST(ObstacleContactEnergy, ForcesAreMinusTheGradientAndBalanceTheObstacles) {
  ObstacleContactEnergy energy = ground_energy(0.5);
  const Eigen::VectorXd q0 = rest_q();
  energy.lag_friction(q0, 0.0);
  const Eigen::VectorXd q = perturbed(q0, 4e-3, 3);
  const ContactForces f = energy.forces(q);
  std::vector<Eigen::Vector3d> total(f.normal.size());
  for (std::size_t p = 0; p < total.size(); ++p)
    total[p] = f.normal[p] + f.friction[p];
  const Eigen::VectorXd generalised = energy.points().map.points_transpose_times(total);
  EXPECT_LT((generalised + energy.gradient(q)).norm(), 1e-10 * energy.gradient(q).norm());
  EXPECT_EQ(f.active, 5);
  EXPECT_GT(f.total_normal.z(), 0.0); // the ground pushes up
  EXPECT_LT((f.on_obstacle[0] + f.total_normal + f.total_friction).norm(), 1e-12);
  EXPECT_NEAR(f.total_normal.x(), 0.0, 1e-12); // a plane pushes along its normal only
}

TEST(ObstacleContactEnergy, TheStepBoundKeepsEveryPointOutside) {
  ObstacleContactEnergy energy = ground_energy(0.0);
  const Eigen::VectorXd q = rest_q();
  // Push everything down by 1 m: far through the ground.
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(q.size());
  dq[2] = -1.0;
  dq[12 + 2] = -0.8;
  const double alpha = energy.max_step(q, dq);
  ASSERT_GT(alpha, 0.0);
  ASSERT_LT(alpha, 1.0);
  const std::vector<Eigen::Vector3d> x = energy.points().map.points(q);
  const std::vector<Eigen::Vector3d> y = energy.points().map.points(Eigen::VectorXd(q + alpha * dq));
  double closest = 1.0;
  for (std::size_t p = 0; p < x.size(); ++p) {
    EXPECT_GE(y[p].z(), CCD_SEPARATION * x[p].z() * (1 - 1e-9)) << p;
    closest = std::min(closest, y[p].z() / x[p].z());
  }
  // ... and the bound is tight: some point reaches the separation floor (within the advancement's tolerance).
  EXPECT_LT(closest, CCD_SEPARATION * 1.01);
  EXPECT_TRUE(std::isfinite(energy.value(q + alpha * dq)));
  // Lifting everything is never limited.
  EXPECT_EQ(energy.max_step(q, -dq), 1.0);
}

TEST(ObstacleContactEnergy, ThinObstaclesAreNotTunnelled) {
  // A 1 mm thick plate the points would jump over in one step: the bound stops them in front of it.
  ContactParameters parameters;
  parameters.dhat = 1e-3;
  parameters.stiffness = 1e3;
  ObstacleContactEnergy energy(
      bar_points(),
      {{std::make_shared<BoxObstacle>(Eigen::Vector3d(0.5, 0.2, -0.5), Eigen::Vector3d(2, 2, 5e-4)), 0.0}}, parameters);
  const Eigen::VectorXd q = rest_q();
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(q.size());
  dq[2] = dq[14] = -1.0; // both frames down 1 m: every point would end 0.9 m below the plate
  const double alpha = energy.max_step(q, dq);
  const std::vector<Eigen::Vector3d> y = energy.points().map.points(Eigen::VectorXd(q + alpha * dq));
  for (const Eigen::Vector3d& p : y)
    EXPECT_GT(p.z(), -0.5 + 5e-4) << alpha;
}

TEST(ObstacleContactEnergy, PointsInsideAnObstacleHaveInfiniteEnergy) {
  ObstacleContactEnergy energy = ground_energy(0.0);
  Eigen::VectorXd q = rest_q();
  q[2] -= 0.1; // frame 0 down by 10 cm: its points go below z = 0
  EXPECT_EQ(energy.value(q), std::numeric_limits<double>::infinity());
  EXPECT_LT(energy.min_distance(q), 0.0);
  EXPECT_EQ(energy.max_step(q, q), 0.0);
}

} // namespace
} // namespace framesim::contact

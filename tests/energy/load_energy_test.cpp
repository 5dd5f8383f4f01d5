// The linear terms (gravity, point force, region force), InertiaEnergy, DragSpringEnergy: values against their
// definitions, derivatives against finite differences.
#include <gtest/gtest.h>

#include "energy/energy_test_scenes.hpp"
#include "framesim/core/error.hpp"
#include "framesim/energy/drag_spring_energy.hpp"
#include "framesim/energy/gravity_energy.hpp"
#include "framesim/energy/inertia_energy.hpp"
#include "framesim/energy/mass_matrix.hpp"
#include "framesim/energy/point_targets_energy.hpp"
#include "framesim/energy/quadratic_energy.hpp"
#include "framesim/energy/region_force_energy.hpp"
#include "support/finite_difference.hpp"
#include "support/point_force_energy.hpp"

namespace framesim {
namespace {

using kinematics::FrameType;

struct PointScene {
  std::vector<Eigen::Vector3d> frames;
  std::vector<kinematics::PointInfluences> points;
  std::vector<double> masses;
};

PointScene point_scene(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  PointScene s;
  s.frames = testing::random_frames(rng, 5);
  s.points = testing::random_points(rng, 40, 5, 3);
  for (std::size_t p = 0; p < s.points.size(); ++p)
    s.masses.push_back(u(rng));
  return s;
}

/// Checks an energy term's gradient and Hessian against central differences at q.
void expect_derivatives(const energy::EnergyTerm& term, const Eigen::VectorXd& q) {
  const Eigen::VectorXd g_fd =
      testing::finite_difference_gradient([&](const Eigen::VectorXd& x) { return term.value(x); }, q);
  // Quadratic or linear terms: central differences are exact up to round-off eps·|E|/h ~ 1e-10 relative.
  EXPECT_LT(testing::relative_error(term.gradient(q), g_fd), 1e-7);
  const Eigen::MatrixXd H_fd =
      testing::finite_difference_jacobian([&](const Eigen::VectorXd& x) { return term.gradient(x); }, q);
  EXPECT_LT(testing::relative_error(Eigen::MatrixXd(term.hessian(q)), H_fd), 1e-7);
}

TEST(EnergyLoads, GravityIsMinusMassTimesGravityDotPositions) {
  for (FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC}) {
    const PointScene s = point_scene(2);
    const kinematics::LinearMap map(type, s.frames, s.points, kinematics::MapOrder::POINT);
    const Eigen::Vector3d g(0.0, 0.0, -9.81);
    const energy::LinearEnergy gravity = energy::gravity_energy(map, s.masses, g);
    const Eigen::VectorXd q = testing::random_state(2, type, s.frames, 0.1);
    double expected = 0.0;
    const std::vector<Eigen::Vector3d> x = map.points(q);
    for (std::size_t p = 0; p < x.size(); ++p)
      expected -= s.masses[p] * g.dot(x[p]);
    EXPECT_NEAR(gravity.value(q), expected, 1e-12 * std::abs(expected));
    expect_derivatives(gravity, q);
    EXPECT_EQ(gravity.hessian(q).nonZeros(), 0);
    // −qᵀ M ĝ with ĝ the translation-by-g DOFs (t_i = g, Q_i = 0), since Σ_i J_i ĝ_i = Σ_i w_i g = g.
    const Eigen::SparseMatrix<double> M = energy::mass_matrix(map, s.masses);
    Eigen::VectorXd g_hat = Eigen::VectorXd::Zero(map.dof_count());
    for (std::int32_t i = 0; i < map.frame_count(); ++i)
      g_hat.segment<3>(i * kinematics::dof_count(type)) = g;
    EXPECT_LT(testing::relative_error(gravity.generalised_force(), M * g_hat), 1e-12);
  }
}

TEST(EnergyLoads, PointForceIsMinusForceDotPosition) {
  const PointScene s = point_scene(3);
  const Eigen::Vector3d f(1.0, -2.0, 0.5);
  for (FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC}) {
    const energy::LinearEnergy load = testing::point_force_energy(type, s.frames, s.points[7], f);
    const kinematics::LinearMap map(type, s.frames, s.points, kinematics::MapOrder::POINT);
    const Eigen::VectorXd q = testing::random_state(3, type, s.frames, 0.1);
    EXPECT_NEAR(load.value(q), -f.dot(map.points(q)[7]), 1e-12);
    expect_derivatives(load, q);
  }
}

TEST(EnergyLoads, RegionForceSpreadsTheTotalForce) {
  const PointScene s = point_scene(4);
  const kinematics::LinearMap map(FrameType::AFFINE, s.frames, s.points, kinematics::MapOrder::POINT);
  const Eigen::AlignedBox3d box(Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.5, 1.0, 1.0));
  const Eigen::Vector3d f(0.0, 3.0, -1.0);
  const energy::LinearEnergy load = energy::region_force_energy(map, s.masses, box, f);
  // Under a uniform translation δ every point moves by δ: the work is f·δ whatever the spreading.
  const Eigen::Vector3d delta(0.1, 0.2, -0.3);
  const Eigen::VectorXd q0 = kinematics::rest_dofs(FrameType::AFFINE, s.frames);
  Eigen::VectorXd q1 = q0;
  for (std::int32_t i = 0; i < map.frame_count(); ++i)
    q1.segment<3>(12 * i) += delta;
  EXPECT_NEAR(load.value(q1) - load.value(q0), -f.dot(delta), 1e-12);
  // Against the definition at a deformed state.
  const Eigen::VectorXd q = testing::random_state(4, FrameType::AFFINE, s.frames, 0.1);
  const std::vector<Eigen::Vector3d> x = map.points(q);
  double total = 0.0, expected = 0.0;
  for (std::size_t p = 0; p < x.size(); ++p)
    if (box.contains(s.points[p].rest_position))
      total += s.masses[p];
  for (std::size_t p = 0; p < x.size(); ++p)
    if (box.contains(s.points[p].rest_position))
      expected -= s.masses[p] / total * f.dot(x[p]);
  EXPECT_NEAR(load.value(q), expected, 1e-12);
  const Eigen::AlignedBox3d empty(Eigen::Vector3d::Constant(5.0), Eigen::Vector3d::Constant(6.0));
  EXPECT_THROW((void)energy::region_force_energy(map, s.masses, empty, f, "scene.json: /loads/0"), InputError);
}

TEST(EnergyInertia, ValueGradientHessian) {
  const PointScene s = point_scene(5);
  const kinematics::LinearMap map(FrameType::AFFINE, s.frames, s.points, kinematics::MapOrder::POINT);
  energy::InertiaEnergy inertia(energy::mass_matrix(map, s.masses), 0.01);
  const Eigen::VectorXd x_tilde = testing::random_state(6, FrameType::AFFINE, s.frames, 0.05);
  inertia.set_x_tilde(x_tilde);
  EXPECT_EQ(inertia.value(x_tilde), 0.0);
  EXPECT_EQ(inertia.gradient(x_tilde).norm(), 0.0);
  const Eigen::VectorXd q = testing::random_state(5, FrameType::AFFINE, s.frames, 0.05);
  // Against the point masses: ½ h⁻² Σ m_p |x_p(q) − x_p(q̃)|².
  const std::vector<Eigen::Vector3d> x = map.points(q), xt = map.points(x_tilde);
  double expected = 0.0;
  for (std::size_t p = 0; p < x.size(); ++p)
    expected += 0.5 * s.masses[p] * (x[p] - xt[p]).squaredNorm() / (0.01 * 0.01);
  EXPECT_NEAR(inertia.value(q), expected, 1e-12 * expected);
  expect_derivatives(inertia, q);
}

TEST(EnergyDragSpring, ValueGradientHessian) {
  const PointScene s = point_scene(7);
  for (FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC}) {
    energy::DragSpringEnergy spring(type, s.frames, s.points[3], 50.0);
    const Eigen::VectorXd rest = kinematics::rest_dofs(type, s.frames);
    EXPECT_NEAR(spring.value(rest), 0.0, 1e-20);
    spring.set_target(s.points[3].rest_position + Eigen::Vector3d(0.1, 0.0, -0.2));
    const Eigen::VectorXd q = testing::random_state(7, type, s.frames, 0.1);
    EXPECT_NEAR(spring.value(q), 0.5 * 50.0 * (spring.point(q) - spring.target()).squaredNorm(), 1e-12);
    expect_derivatives(spring, q);
    const auto nnz = spring.hessian(q).nonZeros();
    spring.set_stiffness(0.0);
    EXPECT_EQ(spring.hessian(q).nonZeros(), nnz); // fixed pattern whatever k
  }
}

TEST(EnergyPointTargets, PenaltyValueGradientHessianAndRigidTargets) {
  const PointScene s = point_scene(8);
  for (FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC}) {
    const kinematics::LinearMap map(type, s.frames, s.points, kinematics::MapOrder::POINT);
    energy::PointTargetsEnergy penalty(map, s.masses, 1e3);
    const Eigen::VectorXd rest = kinematics::rest_dofs(type, s.frames);
    EXPECT_NEAR(penalty.value(rest), 0.0, 1e-20);
    EXPECT_NEAR(penalty.max_violation(rest), 0.0, 1e-14);
    // Targets from a rigid motion of the rest positions: the same motion of all frames has zero energy.
    const Eigen::Matrix3d R = testing::random_rotation(8);
    const Eigen::Vector3d b(0.3, -0.1, 0.2);
    std::vector<Eigen::Vector3d> targets;
    for (const auto& p : s.points)
      targets.push_back(R * p.rest_position + b);
    penalty.set_targets(targets);
    const Eigen::VectorXd moved = testing::affine_motion(type, s.frames, R, b);
    EXPECT_LT(penalty.value(moved), 1e-18);
    EXPECT_LT(penalty.gradient(moved).norm(), 1e-9);
    const Eigen::VectorXd q = testing::random_state(8, type, s.frames, 0.1);
    double expected = 0.0;
    const auto x = map.points(q);
    for (std::size_t p = 0; p < x.size(); ++p)
      expected += 0.5 * 1e3 * s.masses[p] * (x[p] - targets[p]).squaredNorm();
    EXPECT_NEAR(penalty.value(q), expected, 1e-12 * expected);
    expect_derivatives(penalty, q);
  }
}

TEST(EnergyQuadratic, DampingTermValueGradientHessian) {
  const PointScene s = point_scene(9);
  const kinematics::LinearMap map(FrameType::AFFINE, s.frames, s.points, kinematics::MapOrder::POINT);
  const Eigen::SparseMatrix<double> M = energy::mass_matrix(map, s.masses);
  energy::QuadraticEnergy damping(0.5 * M);
  const Eigen::VectorXd centre = testing::random_state(10, FrameType::AFFINE, s.frames, 0.05);
  damping.set_centre(centre);
  EXPECT_NEAR(damping.value(centre), 0.0, 1e-20);
  const Eigen::VectorXd q = testing::random_state(11, FrameType::AFFINE, s.frames, 0.1);
  const Eigen::VectorXd d = q - centre;
  EXPECT_NEAR(damping.value(q), 0.25 * d.dot(M * d), 1e-12);
  expect_derivatives(damping, q);
  EXPECT_THROW(damping.set_centre(Eigen::VectorXd::Zero(3)), InternalError);
}

} // namespace
} // namespace framesim

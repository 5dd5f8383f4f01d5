// TotalEnergy (weighted sum as a solve::Objective) and ReducedObjective (fixed-DOF elimination).
#include <gtest/gtest.h>

#include <memory>

#include "energy/energy_test_scenes.hpp"
#include "framesim/energy/drag_spring_energy.hpp"
#include "framesim/energy/elastic_energy.hpp"
#include "framesim/energy/quadratic_energy.hpp"
#include "framesim/energy/reduced_objective.hpp"
#include "framesim/energy/total_energy.hpp"
#include "framesim/solve/newton.hpp"
#include "support/finite_difference.hpp"
#include "support/point_force_energy.hpp"

namespace framesim {
namespace {

using kinematics::FrameType;

struct Problem {
  testing::RandomSamples scene;
  std::shared_ptr<energy::ElasticEnergy> elastic;
  std::shared_ptr<energy::DragSpringEnergy> spring;
  std::shared_ptr<energy::LinearEnergy> load;
};

Problem problem() {
  Problem p;
  p.scene = testing::random_samples(21, 30, 5, 3);
  p.elastic =
      std::make_shared<energy::ElasticEnergy>(FrameType::AFFINE, p.scene.frames, p.scene.samples,
                                              energy::ElasticEnergyOptions{constitutive::LawKind::COROTATIONAL, true});
  const kinematics::PointInfluences point{p.scene.samples[2].position, p.scene.samples[2].influences};
  p.spring = std::make_shared<energy::DragSpringEnergy>(FrameType::AFFINE, p.scene.frames, point, 1e3);
  p.spring->set_target(point.rest_position + Eigen::Vector3d(0.0, 0.05, 0.0));
  p.load = std::make_shared<energy::LinearEnergy>(
      testing::point_force_energy(FrameType::AFFINE, p.scene.frames, point, Eigen::Vector3d(5.0, 0.0, 0.0)));
  return p;
}

TEST(EnergyTotal, WeightedSumAndDerivatives) {
  const Problem p = problem();
  energy::TotalEnergy total(p.elastic->dof_count());
  total.add(p.elastic, 1.0);
  total.add(p.spring, 2.0);
  total.add(p.load, 0.5);
  const Eigen::VectorXd q = testing::random_state(21, FrameType::AFFINE, p.scene.frames, 0.03);
  EXPECT_NEAR(total.value(q), p.elastic->value(q) + 2.0 * p.spring->value(q) + 0.5 * p.load->value(q), 1e-10);
  const Eigen::VectorXd g_fd =
      testing::finite_difference_gradient([&](const Eigen::VectorXd& x) { return total.value(x); }, q);
  EXPECT_LT(testing::relative_error(total.gradient(q), g_fd), 1e-6);
  // The Hessian of the projected corotational energy is not its exact second derivative: compare with the
  // sum of the terms' own Hessians instead.
  const Eigen::MatrixXd H_expected =
      Eigen::MatrixXd(p.elastic->hessian(q)) + 2.0 * Eigen::MatrixXd(p.spring->hessian(q));
  EXPECT_LT(testing::relative_error(Eigen::MatrixXd(total.hessian(q)), H_expected), 1e-14);
  EXPECT_EQ(total.hessian(q).nonZeros(),
            total.hessian(kinematics::rest_dofs(FrameType::AFFINE, p.scene.frames)).nonZeros());
}

TEST(EnergyTotal, QuadraticWhenEveryWeightedTermIs) {
  // The sum is quadratic exactly when its terms with a non-zero weight are: Newton's one-step rule relies on it.
  const Problem p = problem();
  const Eigen::Index n = p.elastic->dof_count();
  Eigen::SparseMatrix<double> K(n, n);
  K.setIdentity();
  auto quadratic = std::make_shared<energy::QuadraticEnergy>(K);
  energy::TotalEnergy total(n);
  EXPECT_TRUE(total.quadratic()); // no terms: zero
  total.add(quadratic, 1.0);
  total.add(p.load, 1.0);
  EXPECT_TRUE(total.quadratic());
  const std::size_t corotational = total.add(p.elastic, 1.0);
  EXPECT_FALSE(total.quadratic());
  total.set_weight(corotational, 0.0);
  EXPECT_TRUE(total.quadratic());
  std::vector<std::uint8_t> fixed(static_cast<std::size_t>(n), 0);
  fixed[0] = 1;
  const energy::ReducedObjective reduced(total, fixed, Eigen::VectorXd::Zero(n));
  EXPECT_TRUE(reduced.quadratic());
  total.set_weight(corotational, 1.0);
  EXPECT_FALSE(reduced.quadratic());
}

TEST(EnergyReduced, FixedFramesAreEliminated) {
  const Problem p = problem();
  energy::TotalEnergy total(p.elastic->dof_count());
  total.add(p.elastic);
  total.add(p.spring);
  const std::vector<std::int32_t> fixed = {0, 3};
  const std::vector<std::uint8_t> mask = energy::fixed_frame_mask(FrameType::AFFINE, 5, fixed);
  const Eigen::VectorXd q_full = testing::random_state(22, FrameType::AFFINE, p.scene.frames, 0.03);
  const energy::ReducedObjective reduced(total, mask, q_full);
  EXPECT_EQ(reduced.size(), 36);
  const Eigen::VectorXd q = reduced.to_reduced(q_full);
  EXPECT_EQ((reduced.to_full(q) - q_full).norm(), 0.0);
  EXPECT_EQ(reduced.value(q), total.value(q_full));
  const Eigen::VectorXd g_fd =
      testing::finite_difference_gradient([&](const Eigen::VectorXd& x) { return reduced.value(x); }, q);
  EXPECT_LT(testing::relative_error(reduced.gradient(q), g_fd), 1e-6);
  // Free rows and columns of the full Hessian (frames 1, 2, 4 → full DOFs 12..35 and 48..59).
  const Eigen::MatrixXd H(total.hessian(q_full));
  Eigen::MatrixXd expected(36, 36);
  const std::vector<Eigen::Index> free_start = {12, 24, 48};
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b)
      expected.block<12, 12>(12 * a, 12 * b) = H.block<12, 12>(free_start[a], free_start[b]);
  EXPECT_EQ((Eigen::MatrixXd(reduced.hessian(q)) - expected).norm(), 0.0);
}

TEST(EnergyReduced, NewtonPullsTheSpringPointTowardsItsTarget) {
  const Problem p = problem();
  energy::TotalEnergy total(p.elastic->dof_count());
  total.add(p.elastic);
  total.add(p.spring);
  const std::vector<std::int32_t> fixed = {0};
  const Eigen::VectorXd rest = kinematics::rest_dofs(FrameType::AFFINE, p.scene.frames);
  const energy::ReducedObjective reduced(total, energy::fixed_frame_mask(FrameType::AFFINE, 5, fixed), rest);
  Eigen::VectorXd q = reduced.to_reduced(rest);
  const solve::SolveReport report = solve::newton(reduced, q, {});
  EXPECT_TRUE(report.converged()) << report.summary();
  const Eigen::VectorXd q_full = reduced.to_full(q);
  EXPECT_EQ((q_full.head<12>() - rest.head<12>()).norm(), 0.0);
  // The point moved towards the target, and equilibrium: the full gradient vanishes on the free DOFs.
  EXPECT_LT((p.spring->point(q_full) - p.spring->target()).norm(), 0.05);
  EXPECT_LT(reduced.gradient(q).norm(), 1e-6 * std::max(1.0, report.initial_gradient_norm));
}

} // namespace
} // namespace framesim

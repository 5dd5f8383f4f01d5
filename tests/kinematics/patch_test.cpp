// Exact reproduction: the rest state, affine and rigid patch tests, and global quadratic fields for quadratic
// frames, at random partition-of-unity weights (the identities need only Σw = 1, Σ∇w = 0, Σ∇²w = 0).
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Geometry>

#include "framesim/core/tensor_layout.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "kinematics/kinematics_test_util.hpp"

namespace framesim {
namespace {

using kinematics::FrameType;
using kinematics::LinearMap;
using kinematics::MapOrder;

constexpr FrameType TYPES[] = {FrameType::AFFINE, FrameType::QUADRATIC};

// "Exactly" means up to round-off: the identities cancel terms of size |∇w| |p| ~ 10 and |∇²w| |p| ~ 30 in
// double precision, leaving about 1e-14; 1e-12 keeps a margin without hiding an O(1) formula error.
constexpr double EXACT = 1e-12;

/// Checks that the map reproduces `field` (x = f, F = ∇f, ∂F/∂p_k = ∂_k ∇f) at every point.
void expect_reproduces(const LinearMap& map, const Eigen::VectorXd& q, const testing::PolynomialField& field) {
  const auto x = map.points(q);
  const auto F = map.deformation_gradients(q);
  const auto dF = map.deformation_gradient_derivatives(q);
  for (std::size_t p = 0; p < map.point_count(); ++p) {
    const Eigen::Vector3d& rest = map.rest_position(p);
    EXPECT_LT((x[p] - field.value(rest)).norm(), EXACT) << "point " << p;
    EXPECT_LT((F[p] - field.gradient(rest)).norm(), EXACT) << "point " << p;
    for (int k = 0; k < 3; ++k)
      EXPECT_LT((dF[p][static_cast<std::size_t>(k)] - field.gradient_derivative(k)).norm(), EXACT)
          << "point " << p << " k " << k;
  }
}

TEST(KinematicsRest, RestDofsGiveIdentityMotion) {
  for (const FrameType type : TYPES)
    for (const std::uint64_t seed : testing::kinematics_seeds()) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed << " type " << kinematics::frame_type_name(type));
      std::mt19937_64 rng(seed);
      const auto frames = testing::random_frames(rng, 9);
      const auto points = testing::random_points(rng, 50, 9, 4);
      const LinearMap map(type, frames, points, MapOrder::DEFORMATION_GRADIENT_DERIVATIVE);
      const Eigen::VectorXd q0 = kinematics::rest_dofs(type, frames);
      ASSERT_EQ(q0.size(), map.dof_count());
      expect_reproduces(map, q0, testing::PolynomialField{}); // f(p) = p: x = p, F = I, ∇F = 0
    }
}

TEST(KinematicsRest, RestDofsLayout) {
  const std::vector<Eigen::Vector3d> c = {{1, 2, 3}, {4, 5, 6}};
  const Eigen::VectorXd affine = kinematics::rest_dofs(FrameType::AFFINE, c);
  Eigen::Matrix<double, 12, 1> expected;
  expected << 4, 5, 6, 1, 0, 0, 0, 1, 0, 0, 0, 1; // [t, vec(I) row-major]
  EXPECT_EQ(affine.segment<12>(12), expected);
  const Eigen::VectorXd quadratic = kinematics::rest_dofs(FrameType::QUADRATIC, c);
  ASSERT_EQ(quadratic.size(), 60);
  Eigen::Matrix<double, 30, 1> q1 = Eigen::Matrix<double, 30, 1>::Zero();
  q1.head<3>() << 4, 5, 6;
  q1[3] = q1[3 + 9 + 1] = q1[3 + 18 + 2] = 1; // Q = [I | 0], row-major 3×9
  EXPECT_EQ(quadratic.segment<30>(30), q1);
}

TEST(AffinePatch, EveryFrameOnOneAffineMapReproducesItExactly) {
  for (const FrameType type : TYPES)
    for (const std::uint64_t seed : testing::kinematics_seeds()) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed << " type " << kinematics::frame_type_name(type));
      std::mt19937_64 rng(seed);
      std::normal_distribution<double> n(0.0, 1.0);
      const auto frames = testing::random_frames(rng, 9);
      const auto points = testing::random_points(rng, 50, 9, 4);
      const LinearMap map(type, frames, points, MapOrder::DEFORMATION_GRADIENT_DERIVATIVE);
      testing::PolynomialField field; // t_i = b + M c_i, A_i = M
      field.b = {n(rng), n(rng), n(rng)};
      field.L = Eigen::Matrix3d::NullaryExpr([&](Eigen::Index, Eigen::Index) { return n(rng); });
      expect_reproduces(map, testing::field_dofs(type, frames, field), field);
    }
}

TEST(AffinePatch, RigidMotionOfAllFramesGivesFEqualR) {
  for (const FrameType type : TYPES) {
    SCOPED_TRACE(kinematics::frame_type_name(type));
    std::mt19937_64 rng(23);
    const auto frames = testing::random_frames(rng, 6);
    const auto points = testing::random_points(rng, 40, 6, 4);
    const LinearMap map(type, frames, points, MapOrder::DEFORMATION_GRADIENT_DERIVATIVE);
    testing::PolynomialField rigid;
    rigid.L = Eigen::AngleAxisd(2.1, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
    rigid.b = {0.3, -1.2, 2.0};
    const auto F = map.deformation_gradients(testing::field_dofs(type, frames, rigid));
    for (const Eigen::Matrix3d& Fp : F) {
      EXPECT_LT((Fp - rigid.L).norm(), EXACT);
      EXPECT_LT((Fp.transpose() * Fp - Eigen::Matrix3d::Identity()).norm(), EXACT);
    }
    expect_reproduces(map, testing::field_dofs(type, frames, rigid), rigid);
  }
}

TEST(QuadraticPatch, GlobalQuadraticFieldIsReproducedExactly) {
  for (const std::uint64_t seed : testing::kinematics_seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    const auto frames = testing::random_frames(rng, 9);
    const auto points = testing::random_points(rng, 50, 9, 4);
    const LinearMap map(FrameType::QUADRATIC, frames, points, MapOrder::DEFORMATION_GRADIENT_DERIVATIVE);
    testing::PolynomialField field;
    field.b = {n(rng), n(rng), n(rng)};
    field.L = Eigen::Matrix3d::NullaryExpr([&](Eigen::Index, Eigen::Index) { return n(rng); });
    field.K = Eigen::Matrix<double, 3, 6>::NullaryExpr([&](Eigen::Index, Eigen::Index) { return n(rng); });
    expect_reproduces(map, testing::field_dofs(FrameType::QUADRATIC, frames, field), field);
  }
}

// The reason quadratic frames exist (docs/design/004-locking-study.md): affine frames cannot represent a bending field,
// so with non-trivial weights they miss it, while quadratic frames reproduce it.
TEST(QuadraticPatch, PureBendingIsExactForQuadraticFramesOnly) {
  std::mt19937_64 rng(29);
  const auto frames = testing::random_frames(rng, 9);
  const auto points = testing::random_points(rng, 50, 9, 4);
  testing::PolynomialField bending; // x' = x, z' = z − κ x² / 2: a beam along x bent in the xz plane
  bending.K(2, 0) = -0.5;
  const LinearMap quadratic(FrameType::QUADRATIC, frames, points);
  const auto Fq = quadratic.deformation_gradients(testing::field_dofs(FrameType::QUADRATIC, frames, bending));

  // Best affine frames: each frame takes the field's first-order Taylor expansion around its c_i.
  const LinearMap affine(FrameType::AFFINE, frames, points);
  Eigen::VectorXd qa = kinematics::rest_dofs(FrameType::AFFINE, frames);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    qa.segment<3>(12 * static_cast<Eigen::Index>(i)) = bending.value(frames[i]);
    qa.segment<9>(12 * static_cast<Eigen::Index>(i) + 3) = flatten(bending.gradient(frames[i]));
  }
  const auto Fa = affine.deformation_gradients(qa);
  double affine_error = 0.0;
  for (std::size_t p = 0; p < points.size(); ++p) {
    EXPECT_LT((Fq[p] - bending.gradient(points[p].rest_position)).norm(), EXACT);
    affine_error = std::max(affine_error, (Fa[p] - bending.gradient(points[p].rest_position)).norm());
  }
  EXPECT_GT(affine_error, 1e-2);
}

} // namespace
} // namespace framesim

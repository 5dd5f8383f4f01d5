// The kinematic maps against the formulas of docs/derivations/kinematics.md and their constant Jacobian blocks against
// finite differences in q, for both frame types, random q and random partition-of-unity weights and derivatives.
#include <gtest/gtest.h>

#include <random>

#include "framesim/core/error.hpp"
#include "framesim/core/tensor_layout.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "kinematics/kinematics_test_util.hpp"
#include "support/finite_difference.hpp"

namespace framesim {
namespace {

using kinematics::FrameType;
using kinematics::LinearMap;
using kinematics::MapOrder;

constexpr FrameType TYPES[] = {FrameType::AFFINE, FrameType::QUADRATIC};

struct RandomSetup {
  std::vector<Eigen::Vector3d> frames;
  std::vector<kinematics::PointInfluences> points;
  Eigen::VectorXd q;
};

RandomSetup random_setup(std::uint64_t seed, FrameType type, int point_count = 6, int frame_count = 7,
                         int influences = 4) {
  std::mt19937_64 rng(seed);
  RandomSetup s;
  s.frames = testing::random_frames(rng, frame_count);
  s.points = testing::random_points(rng, point_count, frame_count, influences);
  std::normal_distribution<double> n(0.0, 1.0);
  s.q = Eigen::VectorXd(frame_count * kinematics::dof_count(type));
  for (Eigen::Index j = 0; j < s.q.size(); ++j)
    s.q[j] = n(rng);
  return s;
}

Eigen::VectorXd stacked(const std::vector<Eigen::Vector3d>& x) {
  Eigen::VectorXd v(3 * static_cast<Eigen::Index>(x.size()));
  for (std::size_t p = 0; p < x.size(); ++p)
    v.segment<3>(3 * static_cast<Eigen::Index>(p)) = x[p];
  return v;
}
Eigen::VectorXd stacked(const std::vector<Eigen::Matrix3d>& F) {
  Eigen::VectorXd v(9 * static_cast<Eigen::Index>(F.size()));
  for (std::size_t p = 0; p < F.size(); ++p)
    v.segment<9>(9 * static_cast<Eigen::Index>(p)) = flatten(F[p]);
  return v;
}
Eigen::VectorXd stacked(const std::vector<kinematics::DeformationGradientDerivative>& dF) {
  Eigen::VectorXd v(27 * static_cast<Eigen::Index>(dF.size()));
  for (std::size_t p = 0; p < dF.size(); ++p)
    for (int k = 0; k < 3; ++k)
      v.segment<9>(27 * static_cast<Eigen::Index>(p) + 9 * k) = flatten(dF[p][static_cast<std::size_t>(k)]);
  return v;
}

/// The dense Jacobian assembled from the per-(point, frame) blocks, rows `rows_per_point` per point.
template <class BlockOf>
Eigen::MatrixXd dense_from_blocks(const LinearMap& map, int rows_per_point, BlockOf block_of) {
  const int n = kinematics::dof_count(map.frame_type());
  Eigen::MatrixXd J =
      Eigen::MatrixXd::Zero(rows_per_point * static_cast<Eigen::Index>(map.point_count()), map.dof_count());
  for (std::size_t p = 0; p < map.point_count(); ++p)
    for (int s = 0; s < map.influence_count(p); ++s)
      J.block(rows_per_point * static_cast<Eigen::Index>(p), static_cast<Eigen::Index>(map.frame(p, s)) * n,
              rows_per_point, n) += block_of(p, s);
  return J;
}

TEST(KinematicsLinearMap, MatchesTheDesignFormulasAtRandomStates) {
  for (const FrameType type : TYPES)
    for (const std::uint64_t seed : testing::kinematics_seeds()) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed << " type " << kinematics::frame_type_name(type));
      const RandomSetup s = random_setup(seed, type);
      const LinearMap map(type, s.frames, s.points, MapOrder::DEFORMATION_GRADIENT_DERIVATIVE);
      const auto x = map.points(s.q);
      const auto F = map.deformation_gradients(s.q);
      const auto dF = map.deformation_gradient_derivatives(s.q);
      for (std::size_t p = 0; p < s.points.size(); ++p) {
        const testing::ReferenceKinematics ref = testing::reference_kinematics(type, s.frames, s.points[p], s.q);
        // Same sums in a different order: agreement to a few ulps of the O(10) magnitudes.
        EXPECT_LT((x[p] - ref.x).norm(), 1e-12 * (1 + ref.x.norm()));
        EXPECT_LT((F[p] - ref.F).norm(), 1e-12 * (1 + ref.F.norm()));
        for (int k = 0; k < 3; ++k)
          EXPECT_LT((dF[p][static_cast<std::size_t>(k)] - ref.dF[k]).norm(), 1e-12 * (1 + ref.dF[k].norm()));
      }
    }
}

// The maps are linear in q, so central differences have no truncation error: what remains is round-off,
// O(eps |f| / h) = 1e-10 relative for h = 1e-6 and |f| = O(10). 1e-8 leaves two orders of margin.
TEST(JacobianBlocks, EqualFiniteDifferencesOfTheMapsInQ) {
  for (const FrameType type : TYPES)
    for (const std::uint64_t seed : testing::kinematics_seeds()) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed << " type " << kinematics::frame_type_name(type));
      const RandomSetup s = random_setup(seed, type);
      const LinearMap map(type, s.frames, s.points, MapOrder::DEFORMATION_GRADIENT_DERIVATIVE);

      const Eigen::MatrixXd Jx = dense_from_blocks(map, 3, [&](auto p, int k) { return map.point_block(p, k); });
      const Eigen::MatrixXd JF =
          dense_from_blocks(map, 9, [&](auto p, int k) { return map.deformation_gradient_block(p, k); });
      const Eigen::MatrixXd JdF =
          dense_from_blocks(map, 27, [&](auto p, int k) { return map.deformation_gradient_derivative_block(p, k); });

      const auto fx = [&](const Eigen::VectorXd& q) -> Eigen::VectorXd { return stacked(map.points(q)); };
      const auto fF = [&](const Eigen::VectorXd& q) -> Eigen::VectorXd {
        return stacked(map.deformation_gradients(q));
      };
      const auto fdF = [&](const Eigen::VectorXd& q) -> Eigen::VectorXd {
        return stacked(map.deformation_gradient_derivatives(q));
      };
      EXPECT_LT(testing::relative_error(Jx, testing::finite_difference_jacobian(fx, s.q)), 1e-8);
      EXPECT_LT(testing::relative_error(JF, testing::finite_difference_jacobian(fF, s.q)), 1e-8);
      EXPECT_LT(testing::relative_error(JdF, testing::finite_difference_jacobian(fdF, s.q)), 1e-8);
      // Linearity: J q reproduces the maps themselves (no constant term).
      EXPECT_LT(testing::relative_error(Jx * s.q, fx(s.q)), 1e-13);
      EXPECT_LT(testing::relative_error(JF * s.q, fF(s.q)), 1e-13);
      EXPECT_LT(testing::relative_error(JdF * s.q, fdF(s.q)), 1e-13);
    }
}

TEST(JacobianBlocks, AffinePointBlockIsWeightTimesIdentityAndOffsets) {
  std::mt19937_64 rng(7);
  const auto frames = testing::random_frames(rng, 5);
  const auto points = testing::random_points(rng, 3, 5, 3);
  const LinearMap map(FrameType::AFFINE, frames, points, MapOrder::POINT);
  for (std::size_t p = 0; p < points.size(); ++p)
    for (int s = 0; s < map.influence_count(p); ++s) {
      const shape_functions::Influence& inf = points[p].influences[static_cast<std::size_t>(s)];
      const Eigen::Vector3d wu = inf.weight * (points[p].rest_position - frames[static_cast<std::size_t>(inf.frame)]);
      Eigen::Matrix<double, 3, 12> expected = Eigen::Matrix<double, 3, 12>::Zero();
      expected.leftCols<3>() = inf.weight * Eigen::Matrix3d::Identity(); // w I₃
      for (int r = 0; r < 3; ++r)
        expected.block<1, 3>(r, 3 + 3 * r) = wu.transpose(); // I₃ ⊗ (w u)ᵀ on row-major vec(A)
      EXPECT_LT((map.point_block(p, s) - expected).norm(), 1e-15);
    }
}

TEST(KinematicsSparse, MatricesEqualTheBlocksAndHaveSortedRows) {
  for (const FrameType type : TYPES) {
    SCOPED_TRACE(kinematics::frame_type_name(type));
    const RandomSetup s = random_setup(5, type, 9, 8, 4);
    const LinearMap map(type, s.frames, s.points, MapOrder::DEFORMATION_GRADIENT_DERIVATIVE);
    const kinematics::SparseRowMatrix Jx = map.point_matrix();
    const kinematics::SparseRowMatrix JF = map.deformation_gradient_matrix();
    const kinematics::SparseRowMatrix JdF = map.deformation_gradient_derivative_matrix();
    EXPECT_EQ(Jx.rows(), 3 * 9);
    EXPECT_EQ(JF.rows(), 9 * 9);
    EXPECT_EQ(JdF.rows(), 27 * 9);
    EXPECT_EQ(Jx.cols(), map.dof_count());
    EXPECT_EQ(Eigen::MatrixXd(Jx), dense_from_blocks(map, 3, [&](auto p, int k) { return map.point_block(p, k); }));
    EXPECT_EQ(Eigen::MatrixXd(JF),
              dense_from_blocks(map, 9, [&](auto p, int k) { return map.deformation_gradient_block(p, k); }));
    EXPECT_EQ(Eigen::MatrixXd(JdF), dense_from_blocks(map, 27, [&](auto p, int k) {
                return map.deformation_gradient_derivative_block(p, k);
              }));
    // Every row holds #influences·(1+M) entries with strictly increasing columns (a valid compressed matrix).
    const int per_row = 4 * (1 + kinematics::monomial_count(type));
    for (const auto* J : {&Jx, &JF, &JdF}) {
      EXPECT_TRUE(J->isCompressed());
      for (Eigen::Index r = 0; r < J->rows(); ++r) {
        const int begin = J->outerIndexPtr()[r], end = J->outerIndexPtr()[r + 1];
        EXPECT_EQ(end - begin, per_row);
        for (int k = begin + 1; k < end; ++k)
          EXPECT_LT(J->innerIndexPtr()[k - 1], J->innerIndexPtr()[k]);
      }
    }
    // And the products agree with the maps.
    EXPECT_LT(testing::relative_error(Jx * s.q, stacked(map.points(s.q))), 1e-13);
    EXPECT_LT(testing::relative_error(JF * s.q, stacked(map.deformation_gradients(s.q))), 1e-13);
    EXPECT_LT(testing::relative_error(JdF * s.q, stacked(map.deformation_gradient_derivatives(s.q))), 1e-13);
  }
}

TEST(KinematicsTranspose, EqualsTheSparseTransposeProducts) {
  for (const FrameType type : TYPES) {
    SCOPED_TRACE(kinematics::frame_type_name(type));
    // Enough points for several TBB tasks, so the parallel reduction is exercised.
    const RandomSetup s = random_setup(11, type, 3000, 12, 4);
    const LinearMap map(type, s.frames, s.points, MapOrder::DEFORMATION_GRADIENT_DERIVATIVE);
    std::mt19937_64 rng(3);
    std::normal_distribution<double> n(0.0, 1.0);
    std::vector<Eigen::Vector3d> f(map.point_count());
    std::vector<Eigen::Matrix3d> P(map.point_count());
    std::vector<kinematics::DeformationGradientDerivative> Pi(map.point_count());
    for (std::size_t p = 0; p < map.point_count(); ++p) {
      f[p] = {n(rng), n(rng), n(rng)};
      P[p] = Eigen::Matrix3d::NullaryExpr([&](Eigen::Index, Eigen::Index) { return n(rng); });
      for (auto& m : Pi[p])
        m = Eigen::Matrix3d::NullaryExpr([&](Eigen::Index, Eigen::Index) { return n(rng); });
    }
    const Eigen::VectorXd gx = map.point_matrix().transpose() * stacked(f);
    const Eigen::VectorXd gF = map.deformation_gradient_matrix().transpose() * stacked(P);
    const Eigen::VectorXd gdF = map.deformation_gradient_derivative_matrix().transpose() * stacked(Pi);
    // Sums of 3000·4 terms in different orders: round-off about 1e-14 relative; 1e-12 is safe.
    EXPECT_LT(testing::relative_error(map.points_transpose_times(f), gx), 1e-12);
    EXPECT_LT(testing::relative_error(map.deformation_gradients_transpose_times(P), gF), 1e-12);
    EXPECT_LT(testing::relative_error(map.deformation_gradient_derivatives_transpose_times(Pi), gdF), 1e-12);
    // Deterministic: the same call twice gives bit-identical results.
    EXPECT_EQ(map.deformation_gradients_transpose_times(P), map.deformation_gradients_transpose_times(P));

    Eigen::VectorXd ax = Eigen::VectorXd::Zero(map.dof_count());
    Eigen::VectorXd aF = ax, adF = ax;
    for (std::size_t p = 0; p < map.point_count(); ++p) {
      map.add_point_transpose_times(p, f[p], ax);
      map.add_deformation_gradient_transpose_times(p, P[p], aF);
      map.add_deformation_gradient_derivative_transpose_times(p, Pi[p], adF);
    }
    EXPECT_LT(testing::relative_error(ax, gx), 1e-12);
    EXPECT_LT(testing::relative_error(aF, gF), 1e-12);
    EXPECT_LT(testing::relative_error(adF, gdF), 1e-12);
  }
}

TEST(KinematicsLinearMap, SkipsUnusedSlotsAndRejectsBadFrames) {
  std::vector<Eigen::Vector3d> frames = {{0, 0, 0}, {1, 0, 0}};
  kinematics::PointInfluences point;
  point.rest_position = {0.25, 0, 0};
  point.influences.resize(3);
  point.influences[0].frame = 1;
  point.influences[0].weight = 0.25;
  point.influences[1].frame = 0;
  point.influences[1].weight = 0.75;
  point.influences[2].frame = -1; // unused slot
  const LinearMap map(FrameType::AFFINE, frames, std::span(&point, 1));
  EXPECT_EQ(map.influence_count(0), 2);
  EXPECT_EQ(map.frame(0, 0), 1);
  EXPECT_EQ(map.dof_count(), 24);

  point.influences[2].frame = 2; // out of range
  EXPECT_THROW(LinearMap(FrameType::AFFINE, frames, std::span(&point, 1)), InternalError);
  point.influences[2].frame = 1; // duplicate
  EXPECT_THROW(LinearMap(FrameType::AFFINE, frames, std::span(&point, 1)), InternalError);

  // Asking for F from a points-only map, or passing a q of the wrong size, is a programmer error.
  point.influences[2].frame = -1;
  const LinearMap points_only(FrameType::AFFINE, frames, std::span(&point, 1), MapOrder::POINT);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(24);
  EXPECT_THROW((void)points_only.deformation_gradients(q), InternalError);
  EXPECT_THROW((void)points_only.points(Eigen::VectorXd::Zero(30)), InternalError);
}

} // namespace
} // namespace framesim

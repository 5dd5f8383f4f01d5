// Dual-quaternion skinning over the frame DOFs: the rest state, exact rigid motions carried by every frame, the
// Jacobians with respect to q against finite differences in every rotation regime (affine and quadratic layouts,
// rigid frames mixed with a deformable one), the tangent projection, and the candy wrapper of a half-turn twist,
// which DQS keeps at its volume and linear blending collapses.
#include "framesim/kinematics/dqs_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "framesim/kinematics/linear_map.hpp"
#include "framesim/kinematics/rotation_derivatives.hpp"
#include "kinematics/kinematics_test_util.hpp"
#include "kinematics/rigid_test_util.hpp"
#include "support/finite_difference.hpp"

namespace framesim {
namespace {

using kinematics::DqsMap;
using kinematics::FrameType;
using kinematics::RigidTransform;
using testing::RotationCase;

// Central differences (h = 1e-6) of x and F carry ≈ 2e-10 |f| of round-off per entry.
constexpr double JACOBIAN_TOLERANCE = 1e-7;

/// A bar along x, [0, 1] × [−0.1, 0.1]²: rigid frames 0 (at x = 0) and 1 (at x = 1), a deformable frame 2 at
/// x = 0.5, with the quadratic Bernstein weights (1 − s)², s², 2 s (1 − s) (a partition of unity); without the
/// deformable frame the linear weights 1 − s, s.
struct Bar {
  std::vector<Eigen::Vector3d> centres;
  std::vector<std::uint8_t> rigid;
  std::vector<kinematics::PointInfluences> points;
};

Bar make_bar(bool deformable, int n) {
  Bar bar;
  bar.centres = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}};
  bar.rigid = {1, 1};
  if (deformable) {
    bar.centres.emplace_back(0.5, 0.0, 0.0);
    bar.rigid.push_back(0);
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) {
        const double s = (i + 0.5) / n;
        kinematics::PointInfluences p;
        p.rest_position = {s, -0.1 + 0.1 * j, -0.1 + 0.1 * k};
        if (deformable)
          p.influences = {testing::axial_influence(0, (1 - s) * (1 - s), -2 * (1 - s)),
                          testing::axial_influence(1, s * s, 2 * s),
                          testing::axial_influence(2, 2 * s * (1 - s), 2 - 4 * s)};
        else
          p.influences = {testing::axial_influence(0, 1 - s, -1.0), testing::axial_influence(1, s, 1.0)};
        bar.points.push_back(p);
      }
  return bar;
}

/// Writes frame `frame` of `type` as [t | A | Q₂] into q.
void set_frame(FrameType type, int frame, const Eigen::Vector3d& t, const Eigen::Matrix3d& A,
               const Eigen::MatrixXd& quadratic, Eigen::VectorXd& q) {
  const int N = kinematics::dof_count(type);
  const int M = kinematics::monomial_count(type);
  double* qi = q.data() + frame * N;
  for (int r = 0; r < 3; ++r) {
    qi[r] = t[r];
    for (int j = 0; j < M; ++j)
      qi[3 + M * r + j] = j < 3 ? A(r, j) : quadratic(r, j - 3);
  }
}

/// A rigid frame's DOFs for the motion p ↦ R (p − c) + t.
void set_rigid(FrameType type, int frame, const RigidTransform& state, Eigen::VectorXd& q) {
  set_frame(type, frame, state.translation(), state.rotation_matrix(), Eigen::MatrixXd::Zero(3, 6), q);
}

Eigen::MatrixXd stacked_point_jacobian(const DqsMap& map, std::size_t point, const Eigen::VectorXd& q) {
  DqsMap::Evaluation e;
  map.evaluate(point, map.rigid_states(q), q, true, e);
  const int N = kinematics::dof_count(map.frame_type());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(12, map.dof_count());
  for (std::size_t s = 0; s < map.frames(point).size(); ++s) {
    J.block(0, map.frames(point)[s] * N, 3, N) = e.point_blocks[s];
    J.block(3, map.frames(point)[s] * N, 9, N) = e.gradient_blocks[s];
  }
  return J;
}

Eigen::VectorXd point_and_gradient(const DqsMap& map, std::size_t point, const Eigen::VectorXd& q) {
  DqsMap::Evaluation e;
  map.evaluate(point, map.rigid_states(q), q, false, e);
  Eigen::VectorXd out(12);
  out.head<3>() = e.x;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      out[3 + 3 * r + c] = e.F(r, c);
  return out;
}

class DqsMapTypes : public ::testing::TestWithParam<FrameType> {};

TEST_P(DqsMapTypes, TheRestStateMapsEveryPointToItself) {
  const FrameType type = GetParam();
  const Bar bar = make_bar(true, 8);
  const DqsMap map(type, bar.centres, bar.rigid, bar.points);
  const Eigen::VectorXd q = kinematics::rest_dofs(type, bar.centres);
  const std::vector<Eigen::Vector3d> x = map.points(q);
  const std::vector<Eigen::Matrix3d> F = map.deformation_gradients(q);
  for (std::size_t p = 0; p < x.size(); ++p) {
    EXPECT_LT((x[p] - bar.points[p].rest_position).norm(), 1e-14) << "point " << p;
    EXPECT_LT((F[p] - Eigen::Matrix3d::Identity()).norm(), 1e-14) << "point " << p;
  }
}

TEST_P(DqsMapTypes, ARigidMotionOfEveryFrameIsReproducedExactly) {
  const FrameType type = GetParam();
  const Bar bar = make_bar(true, 8);
  const DqsMap map(type, bar.centres, bar.rigid, bar.points);
  for (const std::uint64_t seed : testing::kinematics_seeds())
    for (const double angle : {0.3, 2.0, std::numbers::pi - 1e-4, std::numbers::pi}) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed << ", angle " << angle);
      std::mt19937_64 rng(seed);
      const Eigen::Matrix3d R = testing::axis_angle(testing::random_unit(rng), angle).toRotationMatrix();
      const Eigen::Vector3d T(0.4, -1.2, 0.7);
      Eigen::VectorXd q = kinematics::rest_dofs(type, bar.centres);
      for (int i = 0; i < 3; ++i)
        set_frame(type, i, R * bar.centres[static_cast<std::size_t>(i)] + T, R, Eigen::MatrixXd::Zero(3, 6), q);
      const std::vector<Eigen::Vector3d> x = map.points(q);
      const std::vector<Eigen::Matrix3d> F = map.deformation_gradients(q);
      for (std::size_t p = 0; p < x.size(); ++p) {
        EXPECT_LT((x[p] - (R * bar.points[p].rest_position + T)).norm(), 1e-12) << "point " << p;
        EXPECT_LT((F[p] - R).norm(), 1e-12) << "point " << p;
      }
    }
}

TEST_P(DqsMapTypes, JacobiansMatchFiniteDifferencesInEveryRotationRegime) {
  const FrameType type = GetParam();
  const Bar bar = make_bar(true, 4);
  const DqsMap map(type, bar.centres, bar.rigid, bar.points);
  for (const RotationCase regime : testing::ROTATION_CASES)
    for (const std::uint64_t seed : testing::kinematics_seeds()) {
      SCOPED_TRACE(::testing::Message() << testing::rotation_case_name(regime) << ", seed " << seed);
      std::mt19937_64 rng(seed);
      const std::vector<RigidTransform> states = testing::rigid_states(rng, regime, {bar.centres[0], bar.centres[1]});
      Eigen::VectorXd q = kinematics::rest_dofs(type, bar.centres);
      set_rigid(type, 0, states[0], q);
      set_rigid(type, 1, states[1], q);
      // The deformable frame: any matrix.
      std::normal_distribution<double> n(0.0, 0.3);
      const Eigen::Matrix3d A = Eigen::Matrix3d::Identity() + Eigen::Matrix3d::NullaryExpr([&] { return n(rng); });
      const Eigen::MatrixXd Q2 = Eigen::MatrixXd::NullaryExpr(3, 6, [&] { return n(rng); });
      set_frame(type, 2, bar.centres[2] + Eigen::Vector3d(n(rng), n(rng), n(rng)), A, Q2, q);
      for (std::size_t p = 0; p < map.point_count(); p += 5) {
        const Eigen::MatrixXd J = stacked_point_jacobian(map, p, q);
        const Eigen::MatrixXd fd = testing::finite_difference_jacobian(
            [&](const Eigen::VectorXd& qq) { return point_and_gradient(map, p, qq); }, q);
        EXPECT_LT(testing::relative_error(J, fd), JACOBIAN_TOLERANCE) << "point " << p;
      }
    }
}

INSTANTIATE_TEST_SUITE_P(FrameTypes, DqsMapTypes, ::testing::Values(FrameType::AFFINE, FrameType::QUADRATIC),
                         [](const auto& param_info) {
                           return std::string(kinematics::frame_type_name(param_info.param));
                         });

TEST(DqsMap, TheTangentProjectionInvertsTheRigidTangent) {
  std::mt19937_64 rng(7);
  const Eigen::Matrix3d R = testing::axis_angle(testing::random_unit(rng), 2.9).toRotationMatrix();
  for (const FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC}) {
    const Eigen::Matrix<double, 6, Eigen::Dynamic> P = kinematics::rigid_tangent_projection(type, R);
    const int M = kinematics::monomial_count(type);
    for (int k = 0; k < 6; ++k) {
      // dq = [e_k | 0] for k < 3, [0 | [e_{k−3}]× R | 0] otherwise: P dq = e_k.
      Eigen::VectorXd dq = Eigen::VectorXd::Zero(kinematics::dof_count(type));
      if (k < 3) {
        dq[k] = 1.0;
      } else {
        const Eigen::Matrix3d dA = kinematics::skew(Eigen::Vector3d::Unit(k - 3)) * R;
        for (int r = 0; r < 3; ++r)
          for (int j = 0; j < 3; ++j)
            dq[3 + M * r + j] = dA(r, j);
      }
      EXPECT_LT((P * dq - kinematics::Vector6d::Unit(k)).norm(), 1e-15);
    }
    // A symmetric change of the linear block (a stretch, off the manifold) does not turn the frame.
    Eigen::VectorXd stretch = Eigen::VectorXd::Zero(kinematics::dof_count(type));
    const Eigen::Matrix3d S = Eigen::Vector3d(1.0, 2.0, 3.0).asDiagonal();
    const Eigen::Matrix3d dA = S * R;
    for (int r = 0; r < 3; ++r)
      for (int j = 0; j < 3; ++j)
        stretch[3 + M * r + j] = dA(r, j);
    EXPECT_LT((P * stretch).norm(), 1e-15);
  }
}

/// Σ_p det F_p over the points with 0.4 < s < 0.6: the twisted bar's mid-section volume in units of the rest one.
double mid_section_volume(const std::vector<kinematics::PointInfluences>& points,
                          const std::vector<Eigen::Matrix3d>& F) {
  double volume = 0.0;
  int count = 0;
  for (std::size_t p = 0; p < points.size(); ++p)
    if (std::abs(points[p].rest_position.x() - 0.5) < 0.1) {
      volume += F[p].determinant();
      ++count;
    }
  return volume / count;
}

TEST(DqsMap, AHalfTurnTwistKeepsTheMidSectionVolumeWhereLinearBlendingCollapsesIt) {
  const Bar bar = make_bar(false, 40);
  const FrameType type = FrameType::AFFINE;
  const kinematics::SkinningMap dqs(type, bar.centres, bar.points, kinematics::MapOrder::DEFORMATION_GRADIENT,
                                    bar.rigid);
  const kinematics::SkinningMap linear(type, bar.centres, bar.points, kinematics::MapOrder::DEFORMATION_GRADIENT, {});
  EXPECT_EQ(dqs.blended_points().size(), bar.points.size());
  EXPECT_TRUE(linear.blended_points().empty());
  for (const double degrees : {90.0, 179.0}) {
    SCOPED_TRACE(::testing::Message() << degrees << " degrees");
    Eigen::VectorXd q = kinematics::rest_dofs(type, bar.centres);
    set_rigid(type, 1,
              RigidTransform(bar.centres[1],
                             testing::axis_angle(Eigen::Vector3d::UnitX(), degrees * std::numbers::pi / 180.0)),
              q);
    const double v_dqs = mid_section_volume(bar.points, dqs.deformation_gradients(q));
    const double v_linear = mid_section_volume(bar.points, linear.deformation_gradients(q));
    // DQS: a twist about the bar's axis moves every cross-section rigidly, the volume stays (to the stretch of the
    // interpolated translation, zero here). Linear blending: det F = cos²(φ/2) at mid-section for a twist φ.
    EXPECT_NEAR(v_dqs, 1.0, 0.01);
    const double half = 0.5 * degrees * std::numbers::pi / 180.0;
    EXPECT_LT(v_linear, std::cos(half) * std::cos(half) + 0.05);
  }
}

TEST(SkinningMap, PointsUnderOneRigidFrameKeepTheLinearMap) {
  Bar bar = make_bar(true, 6);
  // Points past the deformable frame's support see only frame 1 (rigid) and frame 2.
  kinematics::PointInfluences lone;
  lone.rest_position = {0.9, 0.0, 0.0};
  lone.influences = {testing::axial_influence(1, 0.7, 1.0), testing::axial_influence(2, 0.3, -1.0)};
  bar.points.push_back(lone);
  const kinematics::SkinningMap map(FrameType::AFFINE, bar.centres, bar.points,
                                    kinematics::MapOrder::DEFORMATION_GRADIENT, bar.rigid);
  ASSERT_EQ(map.blended_points().size(), bar.points.size() - 1);
  std::mt19937_64 rng(3);
  const std::vector<RigidTransform> states =
      testing::rigid_states(rng, RotationCase::RANDOM, {bar.centres[0], bar.centres[1]});
  Eigen::VectorXd q = kinematics::rest_dofs(FrameType::AFFINE, bar.centres);
  set_rigid(FrameType::AFFINE, 0, states[0], q);
  set_rigid(FrameType::AFFINE, 1, states[1], q);
  const std::vector<Eigen::Vector3d> x = map.points(q);
  const std::vector<Eigen::Vector3d> x_linear = map.linear().points(q);
  EXPECT_EQ(x.back(), x_linear.back());
  // The blended points differ from linear blending once two rigid frames turn apart.
  EXPECT_GT((x.front() - x_linear.front()).norm(), 1e-6);
}

} // namespace
} // namespace framesim

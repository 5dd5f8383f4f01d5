// Dual-quaternion skinning: unit dual quaternions, exact rigid motions, the sign rule, the derivatives of x and F
// against finite differences in every rotation regime (pure rigid points and the rigid part of mixed points), the
// combination with affine frames, and the candy-wrapper defect of linear blending that DQS avoids.
#include "framesim/kinematics/dual_quaternion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "framesim/core/tensor_layout.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "kinematics/kinematics_test_util.hpp"
#include "kinematics/rigid_test_util.hpp"
#include "support/finite_difference.hpp"

namespace framesim {
namespace {

using kinematics::DualQuaternion;
using kinematics::DualQuaternionSkinning;
using kinematics::RigidTransform;
using testing::RotationCase;

// Tolerances as in rigid_transform_test.cpp: central differences (h = 1e-6) of x and F carry ≈ 2e-10 |f| of
// round-off per entry, second differences (h = 1e-4) ≈ 2e-8 |f|; over the ≲ 600 entries of a 24×24 Hessian with
// |f| ≲ 3 that is ≲ 2e-6 relative. Hence 1e-7 for Jacobians, 1e-5 for Hessians.
constexpr double JACOBIAN_TOLERANCE = 1e-7;
constexpr double HESSIAN_TOLERANCE = 1e-5;

constexpr int FRAMES = 4;

shape_functions::Influence influence(std::int32_t frame, double weight, const Eigen::Vector3d& gradient) {
  shape_functions::Influence out;
  out.frame = frame;
  out.weight = weight;
  out.gradient = gradient;
  return out;
}

TEST(DualQuaternion, RoundTripsARigidMotion) {
  for (const std::uint64_t seed : testing::kinematics_seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    const Eigen::Quaterniond r = testing::axis_angle(testing::random_unit(rng), 2.5);
    const Eigen::Vector3d t(0.5, -2.0, 1.0);
    const DualQuaternion q = DualQuaternion::from_rigid(r, t);
    EXPECT_NEAR(q.real.norm(), 1.0, 1e-15);
    EXPECT_NEAR(q.real.coeffs().dot(q.dual.coeffs()), 0.0, 1e-15);
    EXPECT_LT((q.translation() - t).norm(), 1e-14);
    EXPECT_LT((q.rotation().toRotationMatrix() - r.toRotationMatrix()).norm(), 1e-14);
    const Eigen::Vector3d p(0.3, 0.7, -1.1);
    EXPECT_LT((q.transform(p) - (r * p + t)).norm(), 1e-14);
    EXPECT_EQ(DualQuaternion::from_coefficients(q.coefficients()).coefficients(), q.coefficients());

    // Scaling and an added scalar part of dual ⊗ real* (which x ignores) are undone by normalized().
    DualQuaternion b = q;
    b.real.coeffs() *= 3.0;
    b.dual.coeffs() = 3.0 * q.dual.coeffs() + 0.4 * b.real.coeffs();
    const DualQuaternion c = b.normalized();
    EXPECT_NEAR(c.real.norm(), 1.0, 1e-15);
    EXPECT_NEAR(c.real.coeffs().dot(c.dual.coeffs()), 0.0, 1e-15);
    EXPECT_LT((c.coefficients() - q.coefficients()).norm(), 1e-14);
    EXPECT_LT((b.transform(p) - (r * p + t)).norm(), 1e-14);

    // A frame's dual quaternion is its point map p ↦ R (p − c) + t.
    const Eigen::Vector3d centre(1.0, 2.0, 0.5);
    const RigidTransform frame(t, r);
    EXPECT_LT((kinematics::frame_dual_quaternion(frame, centre).transform(p) - frame.map(p - centre)).norm(), 1e-14);
  }
}

// Every frame carries the same rigid motion: DQS gives x = R p + t and F = R exactly, in every regime, and the
// rest state gives x = p, F = I.
TEST(DualQuaternionSkinning, ReproducesARigidMotion) {
  for (const std::uint64_t seed : testing::kinematics_seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    const std::vector<Eigen::Vector3d> centres = testing::random_frames(rng, 7);
    const auto points = testing::random_points(rng, 20, 7, 4);
    for (const double angle : {0.0, 1e-9, 1.0, 179.9 * std::numbers::pi / 180, std::numbers::pi}) {
      SCOPED_TRACE(::testing::Message() << "angle " << angle);
      const Eigen::Quaterniond r = testing::axis_angle(testing::random_unit(rng), angle);
      const Eigen::Vector3d t = angle == 0.0 ? Eigen::Vector3d::Zero() : Eigen::Vector3d(0.3, -1.0, 2.0);
      std::vector<RigidTransform> moved;
      for (const Eigen::Vector3d& c : centres)
        moved.emplace_back(r * c + t, r);
      for (const auto& point : points) {
        const DualQuaternionSkinning dqs(moved, centres, point);
        EXPECT_NEAR(dqs.rigid_weight(), 1.0, 1e-14);
        EXPECT_LT((dqs.point() - (r * point.rest_position + t)).norm(), 1e-12);
        EXPECT_LT((dqs.deformation_gradient() - r.toRotationMatrix()).norm(), 1e-12);
      }
    }
  }
}

// q and −q are the same rotation: without the sign rule their blend would cancel (b_r = 0 at equal weights).
TEST(DualQuaternionSkinning, AntipodalQuaternionsBlendToTheirRotation) {
  const Eigen::Quaterniond r = testing::axis_angle(Eigen::Vector3d(1.0, 2.0, -1.0), 0.8);
  Eigen::Quaterniond minus = r;
  minus.coeffs() = -r.coeffs();
  const Eigen::Vector3d t(0.2, 0.1, -0.5);
  const std::vector<Eigen::Vector3d> centres = {{0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}};
  const std::vector<RigidTransform> frames = {RigidTransform(r * centres[0] + t, r),
                                              RigidTransform(r * centres[1] + t, minus)};
  for (const double w0 : {0.5, 0.3, 0.9}) {
    SCOPED_TRACE(::testing::Message() << "w0 " << w0);
    kinematics::PointInfluences point;
    point.rest_position = {0.4, 0.3, -0.2};
    point.influences = {influence(0, w0, Eigen::Vector3d(-1.0, 0.0, 0.0)),
                        influence(1, 1 - w0, Eigen::Vector3d(1.0, 0.0, 0.0))};
    const DualQuaternionSkinning dqs(frames, centres, point);
    EXPECT_EQ(dqs.sign(dqs.pivot_slot()), 1.0);
    EXPECT_EQ(dqs.sign(1 - dqs.pivot_slot()), -1.0);
    EXPECT_LT((dqs.blended().rotation().toRotationMatrix() - r.toRotationMatrix()).norm(), 1e-14);
    EXPECT_LT((dqs.point() - (r * point.rest_position + t)).norm(), 1e-14);
    EXPECT_LT((dqs.deformation_gradient() - r.toRotationMatrix()).norm(), 1e-14);
  }
}

// To first order about the rest state DQS and linear blending agree: both blend the frames' twists linearly.
TEST(DualQuaternionSkinning, JacobianAtRestEqualsLinearBlending) {
  for (const std::uint64_t seed : testing::kinematics_seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    const std::vector<Eigen::Vector3d> centres = testing::random_frames(rng, FRAMES);
    std::vector<RigidTransform> rest;
    for (const Eigen::Vector3d& c : centres)
      rest.push_back(RigidTransform::rest(c));
    const auto point = testing::random_rigid_point(rng, FRAMES, 1.0, Eigen::Vector3d::Zero());
    const DualQuaternionSkinning dqs(rest, centres, point);
    for (int s = 0; s < FRAMES; ++s) {
      const auto& inf = point.influences[static_cast<std::size_t>(s)];
      const Eigen::Vector3d u = point.rest_position - centres[static_cast<std::size_t>(s)];
      const RigidTransform& f = rest[static_cast<std::size_t>(s)];
      EXPECT_LT((dqs.point_jacobian(s) - inf.weight * kinematics::rigid_point_jacobian(f, u)).norm(), 1e-14);
      EXPECT_LT((dqs.deformation_gradient_jacobian(s) -
                 kinematics::rigid_gradient_term_jacobian(f, u, inf.weight, inf.gradient))
                    .norm(),
                1e-13);
    }
  }
}

/// One point, FRAMES rigid frames in one rotation regime; `mixed`: the rigid weights sum to 0.6 with a non-zero
/// gradient sum (the rigid part of a point that deformable frames also move).
struct DqsCase {
  std::vector<Eigen::Vector3d> centres;
  std::vector<RigidTransform> frames;
  kinematics::PointInfluences point;

  [[nodiscard]] DualQuaternionSkinning at(const Eigen::VectorXd& delta) const {
    return {testing::incremented(frames, delta), centres, point};
  }
};

DqsCase dqs_case(std::uint64_t seed, RotationCase c, bool mixed) {
  std::mt19937_64 rng(seed);
  DqsCase out;
  out.centres = testing::random_frames(rng, FRAMES);
  out.frames = testing::rigid_states(rng, c, out.centres);
  out.point = mixed ? testing::random_rigid_point(rng, FRAMES, 0.6, Eigen::Vector3d(0.5, -1.0, 0.8))
                    : testing::random_rigid_point(rng, FRAMES, 1.0, Eigen::Vector3d::Zero());
  return out;
}

TEST(DualQuaternionSkinning, DerivativesMatchFiniteDifferencesInEveryRotationRegime) {
  for (const bool mixed : {false, true})
    for (const RotationCase c : testing::ROTATION_CASES)
      for (const std::uint64_t seed : testing::kinematics_seeds()) {
        SCOPED_TRACE(::testing::Message() << testing::rotation_case_name(c) << ", seed " << seed
                                          << (mixed ? ", mixed point" : ", rigid point"));
        const DqsCase s = dqs_case(seed, c, mixed);
        const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6 * FRAMES);
        const DualQuaternionSkinning dqs = s.at(zero);
        // The finite differences must not cross the sign rule's switch (r_i·r_pivot = 0): the steps turn a
        // quaternion by less than 2e-4.
        const Eigen::Quaterniond& pivot = s.frames[static_cast<std::size_t>(dqs.pivot_slot())].rotation();
        for (const RigidTransform& f : s.frames) {
          EXPECT_GT(std::abs(f.rotation().coeffs().dot(pivot.coeffs())), 2e-4);
          EXPECT_LT(testing::orthonormality_error(f.rotation_matrix()), 1e-12);
        }
        std::mt19937_64 rng(seed + 1000);
        const Eigen::Vector3d lambda = testing::random_unit(rng);

        Eigen::MatrixXd Jx(3, 6 * FRAMES);
        Eigen::MatrixXd JF(9, 6 * FRAMES);
        for (int i = 0; i < FRAMES; ++i) {
          Jx.middleCols<6>(6 * i) = dqs.point_jacobian(i);
          JF.middleCols<6>(6 * i) = dqs.deformation_gradient_jacobian(i);
        }
        const Eigen::MatrixXd Hx = dqs.point_hessian(lambda);
        EXPECT_LT((Hx - Hx.transpose()).norm(), 1e-13 * std::max(1.0, Hx.norm()));
        for (int i = 0; i < FRAMES; ++i)
          for (int j = 0; j < FRAMES; ++j)
            EXPECT_LT((dqs.point_hessian(i, j, lambda) - Hx.block<6, 6>(6 * i, 6 * j)).norm(), 1e-13);

        const Eigen::MatrixXd Jx_fd = testing::finite_difference_jacobian(
            [&](const Eigen::VectorXd& d) -> Eigen::VectorXd { return s.at(d).point(); }, zero);
        const Eigen::MatrixXd JF_fd = testing::finite_difference_jacobian(
            [&](const Eigen::VectorXd& d) -> Eigen::VectorXd { return flatten(s.at(d).deformation_gradient()); }, zero);
        const Eigen::MatrixXd Hx_fd = testing::finite_difference_hessian(
            [&](const Eigen::VectorXd& d) { return lambda.dot(s.at(d).point()); }, zero);
        EXPECT_LT(testing::relative_error(Jx, Jx_fd, 1.0), JACOBIAN_TOLERANCE);
        EXPECT_LT(testing::relative_error(JF, JF_fd, 1.0), JACOBIAN_TOLERANCE);
        EXPECT_LT(testing::relative_error(Hx, Hx_fd, 1.0), HESSIAN_TOLERANCE);
      }
}

// F_r = ∂x_r/∂p with smooth weights: Gaussian-Shepard weights over rigid and affine frames together; the rigid
// part of the point uses the rigid frames' weights only (W_r < 1, ∇W_r ≠ 0), the pure case all of them.
TEST(DualQuaternionSkinning, DeformationGradientIsTheSpatialDerivative) {
  for (const bool mixed : {false, true})
    for (const std::uint64_t seed : testing::kinematics_seeds()) {
      SCOPED_TRACE(::testing::Message() << "seed " << seed << (mixed ? ", mixed point" : ", rigid point"));
      std::mt19937_64 rng(seed);
      std::vector<Eigen::Vector3d> centres = testing::random_frames(rng, FRAMES + 2);
      const auto frames = testing::rigid_states(rng, RotationCase::RANDOM, centres);
      const int rigid = mixed ? FRAMES : FRAMES + 2; // frames past `rigid` stand for deformable ones
      auto rigid_part = [&](const Eigen::Vector3d& p) {
        kinematics::PointInfluences point;
        point.rest_position = p;
        for (const auto& inf : testing::gaussian_shepard(p, centres, 0.5))
          if (inf.frame < rigid)
            point.influences.push_back(inf);
        return DualQuaternionSkinning(frames, centres, point);
      };
      const Eigen::Vector3d p0(0.4, 0.6, 0.5);
      const Eigen::MatrixXd numeric = testing::finite_difference_jacobian(
          [&](const Eigen::VectorXd& p) -> Eigen::VectorXd { return rigid_part(p).point(); }, p0);
      const DualQuaternionSkinning dqs = rigid_part(p0);
      if (mixed) {
        EXPECT_LT(dqs.rigid_weight(), 1.0 - 1e-3);
      }
      EXPECT_LT(testing::relative_error(dqs.deformation_gradient(), numeric, 1.0), JACOBIAN_TOLERANCE);
    }
}

// The combination rule: rigid frames by DQS weighted by W_r, affine frames (LinearMap) added linearly. At rest the
// point is fixed with F = I; when every frame carries one rigid motion, x = R p + t and F = R.
TEST(DualQuaternionSkinning, CombinesWithAffineFramesExactly) {
  for (const std::uint64_t seed : testing::kinematics_seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    const std::vector<Eigen::Vector3d> rigid_centres = testing::random_frames(rng, 3);
    const std::vector<Eigen::Vector3d> affine_centres = testing::random_frames(rng, 4);
    const auto mixed = testing::random_points(rng, 10, 7, 7); // frames 0–2 rigid, 3–6 affine
    const Eigen::Quaterniond r = testing::axis_angle(testing::random_unit(rng), 2.9);
    const Eigen::Vector3d t(1.0, -0.5, 0.25);
    for (const bool moved : {false, true}) {
      SCOPED_TRACE(moved ? "rigid motion" : "rest");
      std::vector<RigidTransform> rigid;
      for (const Eigen::Vector3d& c : rigid_centres)
        rigid.push_back(moved ? RigidTransform(r * c + t, r) : RigidTransform::rest(c));
      Eigen::VectorXd q = kinematics::rest_dofs(kinematics::FrameType::AFFINE, affine_centres);
      if (moved)
        for (std::size_t j = 0; j < affine_centres.size(); ++j) {
          auto qj = q.segment<12>(12 * static_cast<Eigen::Index>(j));
          qj.head<3>() = r * affine_centres[j] + t;
          qj.tail<9>() = flatten(r.toRotationMatrix());
        }
      for (const auto& point : mixed) {
        kinematics::PointInfluences rigid_point{point.rest_position, {}};
        kinematics::PointInfluences affine_point{point.rest_position, {}};
        for (auto inf : point.influences) {
          if (inf.frame < 3) {
            rigid_point.influences.push_back(inf);
          } else {
            inf.frame -= 3;
            affine_point.influences.push_back(inf);
          }
        }
        const DualQuaternionSkinning dqs(rigid, rigid_centres, rigid_point);
        const kinematics::LinearMap affine(kinematics::FrameType::AFFINE, affine_centres, std::span(&affine_point, 1));
        const Eigen::Vector3d x = dqs.point() + affine.points(q)[0];
        const Eigen::Matrix3d F = dqs.deformation_gradient() + affine.deformation_gradients(q)[0];
        const Eigen::Vector3d x_expected = moved ? Eigen::Vector3d(r * point.rest_position + t) : point.rest_position;
        const Eigen::Matrix3d F_expected = moved ? r.toRotationMatrix() : Eigen::Matrix3d::Identity();
        EXPECT_LT((x - x_expected).norm(), 1e-12);
        EXPECT_LT((F - F_expected).norm(), 1e-12);
      }
    }
  }
}

/// Radius and cross-section area at x = `s`·L of a bar of radius r along x between two rigid frames at its ends,
/// the second turned by `angle` about x, with weights linear in x (w_1 = x/L), by linear blending and by DQS.
struct Section {
  double linear_min_radius = 0.0;
  double linear_area = 0.0;
  double dqs_min_radius = 0.0;
  double dqs_max_radius = 0.0;
  double dqs_area = 0.0;
  double rest_area = 0.0;
};

Section twisted_bar_section(double angle, double s) {
  constexpr double L = 2.0;
  constexpr double r = 0.1;
  constexpr int N = 64; // points around the section
  const std::vector<Eigen::Vector3d> centres = {{0.0, 0.0, 0.0}, {L, 0.0, 0.0}};
  const std::vector<RigidTransform> frames = {
      RigidTransform::rest(centres[0]),
      RigidTransform(centres[1], testing::axis_angle(Eigen::Vector3d::UnitX(), angle))};
  std::vector<Eigen::Vector2d> linear(N), dqs(N), rest(N);
  for (int k = 0; k < N; ++k) {
    const double phi = 2 * std::numbers::pi * k / N;
    kinematics::PointInfluences point;
    point.rest_position = {s * L, r * std::cos(phi), r * std::sin(phi)};
    point.influences = {influence(0, 1 - s, Eigen::Vector3d(-1 / L, 0.0, 0.0)),
                        influence(1, s, Eigen::Vector3d(1 / L, 0.0, 0.0))};
    linear[k] = kinematics::linear_rigid_blend(frames, centres, point).x.tail<2>();
    dqs[k] = DualQuaternionSkinning(frames, centres, point).point().tail<2>();
    rest[k] = point.rest_position.tail<2>();
  }
  auto area = [](const std::vector<Eigen::Vector2d>& v) { // shoelace, |signed area|
    double a = 0.0;
    for (std::size_t k = 0; k < v.size(); ++k) {
      const Eigen::Vector2d& p = v[k];
      const Eigen::Vector2d& q = v[(k + 1) % v.size()];
      a += p.x() * q.y() - q.x() * p.y();
    }
    return std::abs(a) / 2;
  };
  Section out;
  out.linear_min_radius = out.dqs_min_radius = 1e300;
  for (int k = 0; k < N; ++k) {
    out.linear_min_radius = std::min(out.linear_min_radius, linear[k].norm());
    out.dqs_min_radius = std::min(out.dqs_min_radius, dqs[k].norm());
    out.dqs_max_radius = std::max(out.dqs_max_radius, dqs[k].norm());
  }
  out.linear_area = area(linear);
  out.dqs_area = area(dqs);
  out.rest_area = area(rest);
  return out;
}

// The candy wrapper: with the second frame turned by 180° (and 179.9°) about the bar's axis, linear blending
// collapses the mid-section to the axis, while DQS keeps its radius and area within 1% at every section.
TEST(DualQuaternionSkinning, KeepsTheCandyWrapperOpenWhereLinearBlendingCollapsesIt) {
  constexpr double r = 0.1;
  for (const double angle : {std::numbers::pi, 179.9 * std::numbers::pi / 180}) {
    SCOPED_TRACE(::testing::Message() << "twist " << angle);
    const Section mid = twisted_bar_section(angle, 0.5);
    // Linear blending at mid-span averages y and its half-turned image: radius r |cos(angle/2)|.
    EXPECT_LT(mid.linear_min_radius, 1e-3 * r);
    EXPECT_LT(mid.linear_area, 1e-5 * mid.rest_area);
    for (const double s : {0.1, 0.25, 0.5, 0.75, 0.9}) {
      SCOPED_TRACE(::testing::Message() << "section at " << s << " L");
      const Section section = twisted_bar_section(angle, s);
      EXPECT_GT(section.dqs_min_radius, 0.99 * r);
      EXPECT_LT(section.dqs_max_radius, 1.01 * r);
      EXPECT_NEAR(section.dqs_area, section.rest_area, 0.01 * section.rest_area);
    }
  }
}

} // namespace
} // namespace framesim

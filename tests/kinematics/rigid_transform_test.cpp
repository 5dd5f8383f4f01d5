// Rigid frames: the exponential and logarithm maps, increments on the manifold, and the derivatives of linear
// blending of rigid frames against finite differences in every rotation regime (random, 179.9°, exactly π, near
// the identity, after 10,000 increments).
#include "framesim/kinematics/rigid_transform.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "framesim/core/tensor_layout.hpp"
#include "kinematics/kinematics_test_util.hpp"
#include "kinematics/rigid_test_util.hpp"
#include "support/finite_difference.hpp"

namespace framesim {
namespace {

using kinematics::RigidTransform;
using testing::RotationCase;

constexpr double EPS = std::numeric_limits<double>::epsilon();

// Tolerances of the finite-difference checks. Jacobians: central differences with h = 1e-6 have truncation
// error h² |f'''| / 6 ≈ 1e-13 and round-off eps |f| / h ≈ 2e-10 |f| per entry; with |x| ≲ 3 m over ≲ 100 entries the
// relative (Frobenius) error stays below 1e-8, so 1e-7 leaves a margin without hiding an O(1) mistake. Hessians:
// second differences with h = 1e-4 have round-off eps |f| / h² ≈ 2e-8 |f| and truncation h² |f⁗| ≈ 1e-8 per
// entry; over ≲ 600 entries with |f| ≲ 3 that is ≲ 2e-6 relative to a Hessian of norm ≳ 1, hence 1e-5.
constexpr double JACOBIAN_TOLERANCE = 1e-7;
constexpr double HESSIAN_TOLERANCE = 1e-5;

constexpr int FRAMES = 4;

TEST(RigidExponentialMap, QuaternionAndRodriguesAgreeWithAngleAxis) {
  for (const std::uint64_t seed : testing::kinematics_seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    for (const double angle :
         {1e-12, 1e-6, 0.999e-3, 1.001e-3, 0.5, 3.0, std::numbers::pi - 1e-7, std::numbers::pi, 3.2, 5.0, 10.0}) {
      SCOPED_TRACE(::testing::Message() << "angle " << angle);
      const Eigen::Vector3d axis = testing::random_unit(rng);
      const Eigen::Matrix3d reference = Eigen::AngleAxisd(angle, axis).toRotationMatrix();
      const Eigen::Quaterniond q = kinematics::rotation_exp(angle * axis);
      EXPECT_NEAR(q.norm(), 1.0, 4 * EPS);
      EXPECT_LT((q.toRotationMatrix() - reference).cwiseAbs().maxCoeff(), 1e-14);
      const Eigen::Matrix3d R = kinematics::rotation_exp_matrix(angle * axis);
      EXPECT_LT((R - reference).cwiseAbs().maxCoeff(), 1e-14);
      EXPECT_LT(testing::orthonormality_error(R), 1e-14);
    }
    EXPECT_EQ(kinematics::rotation_exp(Eigen::Vector3d::Zero()).coeffs(), Eigen::Quaterniond::Identity().coeffs());
    EXPECT_EQ(kinematics::rotation_exp_matrix(Eigen::Vector3d::Zero()), Eigen::Matrix3d::Identity());
  }
}

// The series branch must agree with the closed form where they meet and with an extended-precision evaluation of
// the closed form everywhere below it (cos, sin of the half angle in long double): a few ulps at most.
TEST(RigidExponentialMap, SmallAngleBranchIsContinuousWithTheClosedForm) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
  for (double angle = 1e-10; angle < 0.1; angle *= 1.37) {
    SCOPED_TRACE(::testing::Message() << "angle " << angle);
    const Eigen::Quaterniond q = kinematics::rotation_exp(angle * axis);
    const long double a = angle;
    const long double c = std::cos(a / 2);
    const long double s = std::sin(a / 2) / a;
    EXPECT_NEAR(q.w(), static_cast<double>(c), 2 * EPS);
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(q.vec()[k], static_cast<double>(s * a) * axis[k], 2 * EPS * angle);
    const long double A = std::sin(a) / a;
    const long double B = 2 * s * s;
    const Eigen::Matrix3d K = kinematics::skew(axis * angle);
    const Eigen::Matrix3d R = kinematics::rotation_exp_matrix(angle * axis);
    const Eigen::Matrix3d reference =
        Eigen::Matrix3d::Identity() + static_cast<double>(A) * K + static_cast<double>(B) * K * K;
    EXPECT_LT((R - reference).cwiseAbs().maxCoeff(), 4 * EPS);
    const Eigen::Vector3d theta = kinematics::rotation_log(q);
    EXPECT_LT((theta - angle * axis).norm(), 4 * EPS * angle);
  }
  // Straddling the thresholds (1e-14 apart in relative terms, so the function itself changes by ≈ 1e-17): each
  // branch is within about 2 ulps of the exact value there (the series' truncation is O(θ⁶) ≈ 1e-18), so the
  // entries may differ by a few ulps and no more. The logarithm switches on |vec(q)| = sin(θ/2) at SMALL_ANGLE / 2.
  const double below = kinematics::SMALL_ANGLE * (1 - 1e-14);
  const double above = kinematics::SMALL_ANGLE * (1 + 1e-14);
  const Eigen::Quaterniond qb = kinematics::rotation_exp(below * axis);
  const Eigen::Quaterniond qa = kinematics::rotation_exp(above * axis);
  EXPECT_LT((qb.coeffs() - qa.coeffs()).cwiseAbs().maxCoeff(), 4 * EPS);
  EXPECT_LT((kinematics::rotation_exp_matrix(below * axis) - kinematics::rotation_exp_matrix(above * axis))
                .cwiseAbs()
                .maxCoeff(),
            4 * EPS);
  auto with_vector_norm = [&](double s) {
    return Eigen::Quaterniond(std::sqrt(1 - s * s), s * axis.x(), s * axis.y(), s * axis.z());
  };
  const Eigen::Vector3d log_below = kinematics::rotation_log(with_vector_norm(below / 2));
  const Eigen::Vector3d log_above = kinematics::rotation_log(with_vector_norm(above / 2));
  // |θ| ≈ 2 |vec(q)|, so the logarithm itself changes by about (above − below) between the two quaternions.
  EXPECT_LT((log_below - log_above).cwiseAbs().maxCoeff(), (above - below) + 4 * EPS * kinematics::SMALL_ANGLE);
}

TEST(RigidExponentialMap, LogInvertsExpUpToAHalfTurn) {
  for (const std::uint64_t seed : testing::kinematics_seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    for (const double angle : {0.0, 1e-10, 1e-4, 0.999e-3, 1.001e-3, 1.0, 3.0, std::numbers::pi - 1e-7}) {
      SCOPED_TRACE(::testing::Message() << "angle " << angle);
      const Eigen::Vector3d theta = angle * testing::random_unit(rng);
      const Eigen::Quaterniond q = kinematics::rotation_exp(theta);
      EXPECT_LT((kinematics::rotation_log(q) - theta).norm(), 1e-14 * std::max(angle, 1.0));
      // q and −q are the same rotation: the same logarithm.
      Eigen::Quaterniond minus = q;
      minus.coeffs() = -q.coeffs();
      EXPECT_LT((kinematics::rotation_log(minus) - theta).norm(), 1e-14 * std::max(angle, 1.0));
    }
    // Exactly a half turn: the logarithm has length π and gives the same rotation back.
    const Eigen::Vector3d axis = testing::random_unit(rng);
    const Eigen::Quaterniond half(0.0, axis.x(), axis.y(), axis.z());
    const Eigen::Vector3d theta = kinematics::rotation_log(half);
    EXPECT_NEAR(theta.norm(), std::numbers::pi, 4 * EPS);
    EXPECT_LT((kinematics::rotation_exp_matrix(theta) - half.toRotationMatrix()).cwiseAbs().maxCoeff(), 1e-15);
    // Beyond π the logarithm wraps to the shorter rotation about the opposite axis.
    const Eigen::Vector3d wrapped = kinematics::rotation_log(kinematics::rotation_exp(4.0 * axis));
    EXPECT_LT((wrapped - (4.0 - 2 * std::numbers::pi) * axis).norm(), 1e-14);
  }
}

TEST(RigidTransform, TenThousandIncrementsStayOrthonormalAndComposeLikeMatrices) {
  for (const std::uint64_t seed : testing::kinematics_seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    const Eigen::Vector3d centre(0.2, -0.4, 1.0);
    RigidTransform state = RigidTransform::rest(centre);
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity(); // the same rotations composed as matrices
    Eigen::Vector3d t = centre;
    for (int step = 1; step <= testing::ACCUMULATED_STEPS; ++step) {
      const kinematics::Vector6d delta = testing::random_increment(rng);
      state.increment(delta);
      R = kinematics::rotation_exp_matrix(delta.tail<3>()) * R;
      t += delta.head<3>();
      if (step % 1000 == 0) {
        SCOPED_TRACE(::testing::Message() << "step " << step);
        EXPECT_LT(testing::orthonormality_error(state.rotation_matrix()), 1e-12);
        EXPECT_NEAR(state.rotation().norm(), 1.0, 1e-15);
        EXPECT_NEAR(state.rotation_matrix().determinant(), 1.0, 1e-12);
        // The unnormalised matrix product drifts by about √step · eps; 1e-10 bounds it.
        EXPECT_LT((state.rotation_matrix() - R).cwiseAbs().maxCoeff(), 1e-10);
        EXPECT_LT((state.translation() - t).norm(), 1e-10);
      }
    }
  }
}

TEST(RigidTransform, RestStateAndLargeIncrementMapPoints) {
  const Eigen::Vector3d c(1.0, 2.0, 3.0);
  const RigidTransform rest = RigidTransform::rest(c);
  const Eigen::Vector3d p(0.5, -1.0, 4.0);
  EXPECT_EQ(rest.map(p - c), p);
  // A single increment of 2.5 rad is applied exactly (no linearisation): y = exp([δθ]×)(p − c) + c + δt.
  kinematics::Vector6d delta;
  delta << 0.1, 0.2, -0.3, 1.5, -2.0, 0.0;
  const RigidTransform moved = rest.incremented(delta);
  const Eigen::Vector3d expected =
      Eigen::AngleAxisd(2.5, delta.tail<3>().normalized()).toRotationMatrix() * (p - c) + c + delta.head<3>();
  EXPECT_LT((moved.map(p - c) - expected).norm(), 1e-14);
}

// Every frame carries the same rigid motion (t_i = R c_i + t, R_i = R): linear blending with Σw = 1, Σ∇w = 0
// reproduces x = R p + t and F = R exactly.
TEST(RigidLinearBlend, ReproducesARigidMotion) {
  for (const std::uint64_t seed : testing::kinematics_seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    const std::vector<Eigen::Vector3d> centres = testing::random_frames(rng, 7);
    const auto points = testing::random_points(rng, 20, 7, 4);
    const Eigen::Quaterniond r = testing::axis_angle(testing::random_unit(rng), 2.0);
    const Eigen::Vector3d t(0.3, -1.0, 2.0);
    std::vector<RigidTransform> rest;
    std::vector<RigidTransform> moved;
    for (const Eigen::Vector3d& c : centres) {
      rest.push_back(RigidTransform::rest(c));
      moved.emplace_back(r * c + t, r);
    }
    for (const auto& point : points) {
      const auto at_rest = kinematics::linear_rigid_blend(rest, centres, point);
      EXPECT_LT((at_rest.x - point.rest_position).norm(), 1e-12);
      EXPECT_LT((at_rest.F - Eigen::Matrix3d::Identity()).norm(), 1e-12);
      const auto out = kinematics::linear_rigid_blend(moved, centres, point);
      EXPECT_LT((out.x - (r * point.rest_position + t)).norm(), 1e-12);
      EXPECT_LT((out.F - r.toRotationMatrix()).norm(), 1e-12);
    }
  }
}

// F of the linear blend is ∂x/∂p: checked with smooth Gaussian-Shepard weights and their exact gradients.
TEST(RigidLinearBlend, DeformationGradientIsTheSpatialDerivative) {
  for (const std::uint64_t seed : testing::kinematics_seeds()) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    std::mt19937_64 rng(seed);
    const std::vector<Eigen::Vector3d> centres = testing::random_frames(rng, FRAMES);
    const auto frames = testing::rigid_states(rng, RotationCase::RANDOM, centres);
    auto point_at = [&](const Eigen::Vector3d& p) {
      kinematics::PointInfluences point;
      point.rest_position = p;
      point.influences = testing::gaussian_shepard(p, centres, 0.4);
      return point;
    };
    const Eigen::Vector3d p0(0.4, 0.6, 0.5);
    const Eigen::MatrixXd numeric = testing::finite_difference_jacobian(
        [&](const Eigen::VectorXd& p) -> Eigen::VectorXd {
          return kinematics::linear_rigid_blend(frames, centres, point_at(p)).x;
        },
        p0);
    const Eigen::Matrix3d F = kinematics::linear_rigid_blend(frames, centres, point_at(p0)).F;
    EXPECT_LT(testing::relative_error(F, numeric, 1.0), JACOBIAN_TOLERANCE);
  }
}

/// The blended x (or F) as a function of the stacked increments of every frame.
struct LinearBlendCase {
  std::vector<Eigen::Vector3d> centres;
  std::vector<RigidTransform> frames;
  kinematics::PointInfluences point;

  [[nodiscard]] kinematics::RigidPointKinematics at(const Eigen::VectorXd& delta) const {
    return kinematics::linear_rigid_blend(testing::incremented(frames, delta), centres, point);
  }
  [[nodiscard]] Eigen::Vector3d offset(int i) const {
    return point.rest_position - centres[static_cast<std::size_t>(i)];
  }
  [[nodiscard]] const shape_functions::Influence& influence(int i) const {
    return point.influences[static_cast<std::size_t>(i)];
  }
};

LinearBlendCase linear_blend_case(std::uint64_t seed, RotationCase c) {
  std::mt19937_64 rng(seed);
  LinearBlendCase out;
  out.centres = testing::random_frames(rng, FRAMES);
  out.frames = testing::rigid_states(rng, c, out.centres);
  out.point = testing::random_rigid_point(rng, FRAMES, 1.0, Eigen::Vector3d::Zero());
  return out;
}

TEST(RigidLinearBlend, DerivativesMatchFiniteDifferencesInEveryRotationRegime) {
  for (const RotationCase c : testing::ROTATION_CASES)
    for (const std::uint64_t seed : testing::kinematics_seeds()) {
      SCOPED_TRACE(::testing::Message() << testing::rotation_case_name(c) << ", seed " << seed);
      const LinearBlendCase s = linear_blend_case(seed, c);
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6 * FRAMES);
      std::mt19937_64 rng(seed + 1000);
      const Eigen::Vector3d lambda = testing::random_unit(rng);
      const Eigen::Matrix3d Lambda = testing::random_symmetric(rng, 1.0) + kinematics::skew(testing::random_unit(rng));

      Eigen::MatrixXd Jx = Eigen::MatrixXd::Zero(3, 6 * FRAMES);
      Eigen::MatrixXd JF = Eigen::MatrixXd::Zero(9, 6 * FRAMES);
      Eigen::MatrixXd Hx = Eigen::MatrixXd::Zero(6 * FRAMES, 6 * FRAMES);
      Eigen::MatrixXd HF = Eigen::MatrixXd::Zero(6 * FRAMES, 6 * FRAMES);
      for (int i = 0; i < FRAMES; ++i) {
        const RigidTransform& f = s.frames[static_cast<std::size_t>(i)];
        const auto& inf = s.influence(i);
        Jx.middleCols<6>(6 * i) = inf.weight * kinematics::rigid_point_jacobian(f, s.offset(i));
        JF.middleCols<6>(6 * i) = kinematics::rigid_gradient_term_jacobian(f, s.offset(i), inf.weight, inf.gradient);
        Hx.block<6, 6>(6 * i, 6 * i) = kinematics::rigid_point_hessian(f, s.offset(i), inf.weight * lambda);
        HF.block<6, 6>(6 * i, 6 * i) =
            kinematics::rigid_gradient_term_hessian(f, s.offset(i), inf.weight, inf.gradient, Lambda);
        EXPECT_LT((Hx.block<6, 6>(6 * i, 6 * i) - Hx.block<6, 6>(6 * i, 6 * i).transpose()).norm(), 1e-15);
        EXPECT_LT((HF.block<6, 6>(6 * i, 6 * i) - HF.block<6, 6>(6 * i, 6 * i).transpose()).norm(), 1e-14);
      }
      const Eigen::MatrixXd Jx_fd = testing::finite_difference_jacobian(
          [&](const Eigen::VectorXd& d) -> Eigen::VectorXd { return s.at(d).x; }, zero);
      const Eigen::MatrixXd JF_fd = testing::finite_difference_jacobian(
          [&](const Eigen::VectorXd& d) -> Eigen::VectorXd { return flatten(s.at(d).F); }, zero);
      const Eigen::MatrixXd Hx_fd =
          testing::finite_difference_hessian([&](const Eigen::VectorXd& d) { return lambda.dot(s.at(d).x); }, zero);
      const Eigen::MatrixXd HF_fd = testing::finite_difference_hessian(
          [&](const Eigen::VectorXd& d) { return (Lambda.array() * s.at(d).F.array()).sum(); }, zero);
      EXPECT_LT(testing::relative_error(Jx, Jx_fd, 1.0), JACOBIAN_TOLERANCE);
      EXPECT_LT(testing::relative_error(JF, JF_fd, 1.0), JACOBIAN_TOLERANCE);
      EXPECT_LT(testing::relative_error(Hx, Hx_fd, 1.0), HESSIAN_TOLERANCE);
      EXPECT_LT(testing::relative_error(HF, HF_fd, 1.0), HESSIAN_TOLERANCE);
      for (const RigidTransform& f : s.frames)
        EXPECT_LT(testing::orthonormality_error(f.rotation_matrix()), 1e-12);
    }
}

} // namespace
} // namespace framesim

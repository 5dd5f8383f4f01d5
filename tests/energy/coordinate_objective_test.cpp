// Solve coordinates of constrained frames (rigid, and affine in a quadratic model): the map and its inverse, the
// pulled-back gradient, Hessian and Hessian products against finite differences at rotations up to and beyond a
// half turn, the projected tangent, masks, and the reduced objective built on them.
#include "framesim/energy/coordinate_objective.hpp"

#include <gtest/gtest.h>

#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>

#include "framesim/core/error.hpp"
#include "framesim/energy/reduced_objective.hpp"
#include "framesim/kinematics/rigid_transform.hpp"
#include "kinematics/rigid_test_util.hpp"
#include "support/finite_difference.hpp"

namespace framesim {
namespace {

using placement::FrameMotion;

/// E(q) = ½ qᵀ K q + bᵀ q + c Σ_i cos(q_i): smooth, non-quadratic, with a dense Hessian (a fixed pattern) that is
/// positive definite where c = 0.
class TestObjective final : public solve::Objective {
public:
  TestObjective(Eigen::Index n, double c, std::uint64_t seed) : m_c(c) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal;
    Eigen::MatrixXd A(n, n);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j)
        A(i, j) = normal(rng);
    m_K = A * A.transpose() / static_cast<double>(n) + Eigen::MatrixXd::Identity(n, n);
    m_b = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
  }
  [[nodiscard]] Eigen::Index size() const override { return m_K.rows(); }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override {
    return 0.5 * q.dot(m_K * q) + m_b.dot(q) + m_c * q.array().cos().sum();
  }
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override {
    return m_K * q + m_b - m_c * q.array().sin().matrix();
  }
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override {
    Eigen::MatrixXd H = m_K;
    H.diagonal() -= m_c * q.array().cos().matrix();
    return H.sparseView(0.0, 0.0);
  }

private:
  Eigen::MatrixXd m_K;
  Eigen::VectorXd m_b;
  double m_c;
};

Eigen::MatrixXd dense(const Eigen::SparseMatrix<double>& A) {
  return Eigen::MatrixXd(A);
}

struct Layout {
  kinematics::FrameType type;
  std::vector<FrameMotion> motions;
};

const Layout LAYOUTS[] = {
    {kinematics::FrameType::QUADRATIC, {FrameMotion::RIGID, FrameMotion::AFFINE, FrameMotion::MODEL}},
    {kinematics::FrameType::AFFINE, {FrameMotion::MODEL, FrameMotion::RIGID, FrameMotion::RIGID}},
};

/// Local coordinates with each rigid frame's θ of length `angle`, the rest random, around a random base.
Eigen::VectorXd random_coordinates(energy::FrameCoordinates& coordinates, double angle, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  // A random full state whose rigid blocks are random rotations: the base.
  Eigen::VectorXd z = Eigen::VectorXd::NullaryExpr(coordinates.local_size(), [&] { return 0.3 * normal(rng); });
  Eigen::VectorXd q;
  Eigen::VectorXd base_z = z;
  Eigen::Index local = 0, full = 0;
  for (const energy::ConstrainedFrame& frame : coordinates.frames()) {
    local += frame.offset - full;
    if (frame.motion == FrameMotion::RIGID)
      base_z.segment<3>(local + 3) = 2.0 * testing::random_unit(rng);
    local += frame.motion == FrameMotion::RIGID ? 6 : 12;
    full = frame.offset + 3 * (1 + frame.monomials);
  }
  coordinates.to_full(base_z, q);
  coordinates.rebase(q);
  local = 0;
  full = 0;
  for (const energy::ConstrainedFrame& frame : coordinates.frames()) {
    local += frame.offset - full;
    if (frame.motion == FrameMotion::RIGID)
      z.segment<3>(local + 3) = angle * testing::random_unit(rng);
    local += frame.motion == FrameMotion::RIGID ? 6 : 12;
    full = frame.offset + 3 * (1 + frame.monomials);
  }
  return z;
}

TEST(FrameCoordinates, MapsBackAndForthAndKeepsRigidBlocksRotations) {
  std::mt19937_64 rng(11);
  for (const Layout& layout : LAYOUTS) {
    energy::FrameCoordinates coordinates = energy::FrameCoordinates::of_model(layout.type, layout.motions);
    for (const double angle : {0.0, 0.5, std::numbers::pi - 1e-3}) {
      const Eigen::VectorXd z = random_coordinates(coordinates, angle, rng);
      Eigen::VectorXd q, back;
      coordinates.to_full(z, q);
      coordinates.to_local(q, back);
      EXPECT_LT((back - z).cwiseAbs().maxCoeff(), 1e-12) << "angle " << angle;
      for (const energy::ConstrainedFrame& frame : coordinates.frames()) {
        Eigen::Matrix3d A;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c)
            A(r, c) = q[frame.offset + 3 + r * frame.monomials + c];
        if (frame.motion == FrameMotion::RIGID) {
          EXPECT_LT((A * A.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-13);
          EXPECT_NEAR(A.determinant(), 1.0, 1e-13);
        }
        for (int r = 0; r < 3; ++r)
          for (int c = 3; c < frame.monomials; ++c)
            EXPECT_EQ(q[frame.offset + 3 + r * frame.monomials + c], 0.0);
      }
    }
  }
}

TEST(CoordinateObjective, GradientHessianAndProductsMatchFiniteDifferences) {
  std::mt19937_64 rng(5);
  for (const Layout& layout : LAYOUTS) {
    energy::FrameCoordinates coordinates = energy::FrameCoordinates::of_model(layout.type, layout.motions);
    const TestObjective full(coordinates.full_size(), 0.7, 3);
    const energy::CoordinateObjective objective(full, coordinates);
    for (const double angle : {0.0, 1e-9, 0.8, std::numbers::pi - 1e-3, std::numbers::pi + 0.3}) {
      SCOPED_TRACE(::testing::Message() << "type " << kinematics::frame_type_name(layout.type) << ", angle " << angle);
      const Eigen::VectorXd z = random_coordinates(coordinates, angle, rng);
      const auto f = [&](const Eigen::VectorXd& x) { return objective.value(x); };
      const Eigen::VectorXd g = objective.gradient(z);
      EXPECT_LT(testing::relative_error(g, testing::finite_difference_gradient(f, z)), 1e-7);
      const Eigen::MatrixXd H = dense(objective.hessian(z));
      EXPECT_LT(testing::relative_error(H, testing::finite_difference_hessian(f, z)), 1e-5);
      EXPECT_LT((H - H.transpose()).cwiseAbs().maxCoeff(), 1e-12 * H.cwiseAbs().maxCoeff());
      const Eigen::VectorXd v =
          Eigen::VectorXd::NullaryExpr(z.size(), [&] { return std::normal_distribution<>()(rng); });
      Eigen::VectorXd Hv;
      objective.hessian_times(z, solve::Tangent::CONFIGURED, v, Hv);
      EXPECT_LT((Hv - H * v).norm(), 1e-12 * (H * v).norm());
      // The pattern holds every entry.
      const Eigen::SparseMatrix<double> pattern = objective.hessian_pattern();
      EXPECT_EQ(objective.hessian(z).nonZeros(), pattern.nonZeros());
    }
  }
}

// With a convex full objective the projected tangent is PSD in the coordinates too, though the rotation's
// curvature (the gradient times ∂²R) alone is indefinite.
TEST(CoordinateObjective, ProjectedTangentIsPositiveSemiDefinite) {
  std::mt19937_64 rng(9);
  energy::FrameCoordinates coordinates = energy::FrameCoordinates::of_model(
      kinematics::FrameType::AFFINE, std::vector<FrameMotion>{FrameMotion::RIGID, FrameMotion::RIGID});
  const TestObjective full(coordinates.full_size(), 0.0, 4);
  const energy::CoordinateObjective objective(full, coordinates);
  bool indefinite_seen = false;
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::VectorXd z = random_coordinates(coordinates, 2.0, rng);
    Eigen::SparseMatrix<double> H;
    objective.hessian_into(z, solve::Tangent::PROJECTED, H);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> projected(dense(H));
    EXPECT_GE(projected.eigenvalues().minCoeff(), -1e-10 * projected.eigenvalues().cwiseAbs().maxCoeff());
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> exact(dense(objective.hessian(z)));
    indefinite_seen = indefinite_seen || exact.eigenvalues().minCoeff() < 0.0;
  }
  EXPECT_TRUE(indefinite_seen) << "the test never met an indefinite exact Hessian";
}

TEST(FrameCoordinates, AConstrainedFrameFixedInPartIsAnInputError) {
  const energy::FrameCoordinates coordinates = energy::FrameCoordinates::of_model(
      kinematics::FrameType::AFFINE, std::vector<FrameMotion>{FrameMotion::RIGID, FrameMotion::MODEL});
  std::vector<std::uint8_t> mask(24, 0);
  for (int d = 0; d < 12; ++d)
    mask[static_cast<std::size_t>(d)] = 1;
  mask[12] = 1; // a MODEL frame may be fixed in part
  const std::vector<std::uint8_t> local = coordinates.local_mask(mask, "test");
  ASSERT_EQ(local.size(), 18u);
  EXPECT_EQ(std::count(local.begin(), local.begin() + 6, 1), 6);
  EXPECT_EQ(local[6], 1);
  EXPECT_EQ(std::count(local.begin() + 7, local.end(), 1), 0);
  mask[3] = 0;
  try {
    (void)coordinates.local_mask(mask, "scene.json: /boundary_conditions/0");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("fixed in part (11 of the 12 DOFs"), std::string::npos) << e.what();
  }
  // A quadratic model's rigid frame with only its quadratic block fixed (always 0 for it) is free.
  const energy::FrameCoordinates quadratic = energy::FrameCoordinates::of_model(
      kinematics::FrameType::QUADRATIC, std::vector<FrameMotion>{FrameMotion::RIGID});
  std::vector<std::uint8_t> upper(30, 0);
  for (int r = 0; r < 3; ++r)
    for (int c = 3; c < 9; ++c)
      upper[static_cast<std::size_t>(3 + 9 * r + c)] = 1;
  const std::vector<std::uint8_t> free = quadratic.local_mask(upper, "test");
  EXPECT_EQ(std::count(free.begin(), free.end(), 1), 0);
}

// Reduced coordinates on top: the full state round-trips, a fixed rigid frame keeps the values it was given, and the
// rotation is re-centred by set_full_values so that the start of a solve has θ = 0.
TEST(ReducedObjective, WithConstrainedFramesSpeaksFullDofs) {
  std::mt19937_64 rng(2);
  auto coordinates = std::make_shared<energy::FrameCoordinates>(energy::FrameCoordinates::of_model(
      kinematics::FrameType::QUADRATIC,
      std::vector<FrameMotion>{FrameMotion::RIGID, FrameMotion::RIGID, FrameMotion::AFFINE}));
  const TestObjective full(coordinates->full_size(), 0.5, 8);
  Eigen::VectorXd start;
  coordinates->to_full(random_coordinates(*coordinates, 1.0, rng), start);
  std::vector<std::uint8_t> fixed(static_cast<std::size_t>(full.size()), 0);
  for (int d = 30; d < 60; ++d)
    fixed[static_cast<std::size_t>(d)] = 1; // the second rigid frame
  energy::ReducedObjective reduced(full, fixed, start, coordinates);
  EXPECT_EQ(reduced.size(), 6 + 12);
  const Eigen::VectorXd q_r = reduced.to_reduced(start);
  EXPECT_LT(q_r.segment<3>(3).norm(), 1e-12) << "not re-centred";
  EXPECT_LT((reduced.to_full(q_r) - start).cwiseAbs().maxCoeff(), 1e-12);
  const Eigen::VectorXd moved = reduced.to_full(q_r + Eigen::VectorXd::Constant(q_r.size(), 0.1));
  EXPECT_LT((moved.segment(30, 30) - start.segment(30, 30)).cwiseAbs().maxCoeff(), 1e-12) << "fixed frame moved";
  const auto f = [&](const Eigen::VectorXd& x) { return reduced.value(x); };
  const Eigen::VectorXd x = q_r + Eigen::VectorXd::Constant(q_r.size(), 0.2);
  EXPECT_LT(testing::relative_error(reduced.gradient(x), testing::finite_difference_gradient(f, x)), 1e-7);
  EXPECT_LT(testing::relative_error(dense(reduced.hessian(x)), testing::finite_difference_hessian(f, x)), 1e-5);
}

} // namespace
} // namespace framesim

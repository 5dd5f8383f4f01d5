// Newton's projected fallback (NewtonOptions::projected_fallback): where the configured Hessian does not factorise,
// the projected one (Tangent::PROJECTED) is tried before diagonal shifts, and counted in
// SolveReport::projected_iterations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "framesim/solve/newton.hpp"
#include "framesim/solve/sparse_patterns.hpp"

namespace framesim {
namespace {

using solve::Tangent;

/// E(x, y) = ¼ (x² − 1)² + 3/2 (y − ½)², minimised at (1, ½) from x > 0. Exact Hessian diag(3x² − 1, 3) (with
/// explicit zeros off the diagonal: a full 2×2 pattern), indefinite for |x| < 1/√3; the projected Hessian clamps
/// 3x² − 1 to at least ½, so it is positive definite everywhere and exact near the minimiser (3x² − 1 > ½ for
/// |x| > 1/√2). Counts the Hessians asked for with each tangent.
class ConcaveStart final : public solve::Objective {
public:
  [[nodiscard]] Eigen::Index size() const override { return 2; }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override {
    return 0.25 * std::pow(q[0] * q[0] - 1.0, 2) + 1.5 * std::pow(q[1] - 0.5, 2);
  }
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override {
    return Eigen::Vector2d(q[0] * (q[0] * q[0] - 1.0), 3.0 * (q[1] - 0.5));
  }
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override {
    Eigen::SparseMatrix<double> H = hessian_pattern();
    fill(q, Tangent::CONFIGURED, solve::values_of(H));
    return H;
  }
  [[nodiscard]] Eigen::SparseMatrix<double> hessian_pattern() const override {
    Eigen::SparseMatrix<double> P(2, 2);
    for (int c = 0; c < 2; ++c)
      for (int r = 0; r < 2; ++r)
        P.insert(r, c) = 0.0;
    P.makeCompressed();
    return P;
  }
  void add_hessian_values(const Eigen::VectorXd& q, Tangent tangent, double weight, std::span<const std::int32_t> slots,
                          std::span<double> values) const override {
    std::vector<double> h(4, 0.0);
    fill(q, tangent, h);
    solve::scatter_add(h, weight, slots, values);
  }
  void hessian_into(const Eigen::VectorXd& q, Tangent tangent, Eigen::SparseMatrix<double>& H) const override {
    (tangent == Tangent::PROJECTED ? projected_calls : configured_calls)++;
    const Eigen::SparseMatrix<double> pattern = hessian_pattern();
    if (!solve::same_pattern(H, pattern))
      H = pattern;
    fill(q, tangent, solve::values_of(H));
  }

  mutable int configured_calls = 0;
  mutable int projected_calls = 0;

private:
  /// Column-major 2×2: (0,0), (1,0), (0,1), (1,1).
  static void fill(const Eigen::VectorXd& q, Tangent tangent, std::span<double> values) {
    const double curvature = 3.0 * q[0] * q[0] - 1.0;
    values[0] = tangent == Tangent::PROJECTED ? std::max(curvature, 0.5) : curvature;
    values[1] = values[2] = 0.0;
    values[3] = 3.0;
  }
};

/// The same function with only value, gradient and hessian (the exact one): an objective without a projection,
/// whose PROJECTED Hessian is the configured one (the Objective defaults).
class ConcaveStartWithoutProjection final : public solve::Objective {
public:
  [[nodiscard]] Eigen::Index size() const override { return 2; }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override { return m_f.value(q); }
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override { return m_f.gradient(q); }
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override { return m_f.hessian(q); }

private:
  ConcaveStart m_f;
};

const Eigen::Vector2d MINIMISER(1.0, 0.5);

solve::NewtonOptions tight(bool fallback) {
  solve::NewtonOptions options;
  options.gradient_tolerance = 1e-12;
  options.projected_fallback = fallback;
  return options;
}

TEST(NewtonFallback, ProjectedHessianIsTakenWhereTheConfiguredOneIsIndefinite) {
  const ConcaveStart f;
  Eigen::VectorXd q = Eigen::Vector2d(0.3, -1.0); // 3·0.09 − 1 < 0: indefinite at the start
  ASSERT_LT(Eigen::MatrixXd(f.hessian(q)).diagonal().minCoeff(), 0.0);
  const solve::SolveReport r = solve::newton(f, q, tight(true));
  ASSERT_TRUE(r.converged()) << r.summary();
  EXPECT_LT((q - MINIMISER).norm(), 1e-10) << q.transpose();
  EXPECT_GE(r.projected_iterations, 1);
  EXPECT_LT(r.projected_iterations, r.iterations) << "near the minimiser the exact Hessian is positive definite";
  EXPECT_EQ(r.regularisations, 0) << r.summary();
  // An iteration asks for the configured Hessian first and for the projected one where that failed (a
  // fallback: two calls); after a fallback the next 4 iterations ask for the projected one only (a streak). Each
  // projected try succeeded here, so each was counted.
  EXPECT_EQ(f.projected_calls, r.projected_iterations);
  const int fallbacks = f.configured_calls + f.projected_calls - r.iterations;
  const int streak = r.projected_iterations - fallbacks;
  EXPECT_GE(fallbacks, 1);
  EXPECT_GE(streak, 1) << "the projected Hessian was not kept after the fallback";
  EXPECT_LE(streak, 4 * fallbacks);
  EXPECT_GE(f.configured_calls, 2) << "the configured Hessian was not tried again after the streak";
}

TEST(NewtonFallback, WithoutTheFallbackTheDiagonalIsShifted) {
  const ConcaveStart f;
  Eigen::VectorXd q = Eigen::Vector2d(0.3, -1.0);
  const solve::SolveReport r = solve::newton(f, q, tight(false));
  EXPECT_TRUE(r.converged()) << r.summary();
  EXPECT_LT((q - MINIMISER).norm(), 1e-10) << q.transpose();
  EXPECT_GE(r.regularisations, 1) << r.summary();
  EXPECT_EQ(r.projected_iterations, 0);
  EXPECT_EQ(f.projected_calls, 0) << "the projected Hessian was asked for with the fallback off";
  EXPECT_EQ(f.configured_calls, r.iterations);
}

TEST(NewtonFallback, PositiveDefiniteHessianNeverTakesTheProjectedOne) {
  // From x = 2 the Newton iterates of x³ − x = 0 decrease monotonically to 1 (f' convex for x > 0): 3x² − 1 > 0
  // all the way, so the configured Hessian always factorises.
  const ConcaveStart f;
  Eigen::VectorXd q = Eigen::Vector2d(2.0, -1.0);
  const solve::SolveReport r = solve::newton(f, q, tight(true));
  ASSERT_TRUE(r.converged()) << r.summary();
  EXPECT_LT((q - MINIMISER).norm(), 1e-10) << q.transpose();
  EXPECT_GT(r.iterations, 1);
  EXPECT_EQ(r.projected_iterations, 0);
  EXPECT_EQ(r.regularisations, 0);
  EXPECT_EQ(f.projected_calls, 0);
}

TEST(NewtonFallback, PositiveDefiniteQuadraticConvergesInOneStepWithoutTheFallback) {
  // E = ½ qᵀ A q − bᵀ q with A SPD (the Objective defaults: PROJECTED is the configured Hessian anyway).
  class Quadratic final : public solve::Objective {
  public:
    [[nodiscard]] Eigen::Index size() const override { return 3; }
    [[nodiscard]] double value(const Eigen::VectorXd& q) const override {
      return 0.5 * q.dot(dense() * q) - b().dot(q);
    }
    [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override { return dense() * q - b(); }
    [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& /*q*/) const override {
      return dense().sparseView();
    }
    static Eigen::Matrix3d dense() { return (Eigen::Matrix3d() << 4, 1, 0, 1, 3, -1, 0, -1, 2).finished(); }
    static Eigen::Vector3d b() { return {1.0, -2.0, 0.5}; }
  } quadratic;
  Eigen::VectorXd q = Eigen::Vector3d::Zero();
  const solve::SolveReport r = solve::newton(quadratic, q, tight(true));
  ASSERT_TRUE(r.converged()) << r.summary();
  EXPECT_EQ(r.iterations, 1);
  EXPECT_EQ(r.projected_iterations, 0);
  EXPECT_EQ(r.regularisations, 0);
  EXPECT_LT((q - Quadratic::dense().ldlt().solve(Quadratic::b())).norm(), 1e-12);
}

TEST(NewtonFallback, AnObjectiveWithoutProjectionFallsThroughToShiftsUncounted) {
  // Its PROJECTED Hessian is the indefinite configured one: the fallback fails, the shifts take over, and the
  // failed projected try is not counted as a projected iteration.
  const ConcaveStartWithoutProjection f;
  Eigen::VectorXd q = Eigen::Vector2d(0.3, -1.0);
  const solve::SolveReport r = solve::newton(f, q, tight(true));
  EXPECT_TRUE(r.converged()) << r.summary();
  EXPECT_LT((q - MINIMISER).norm(), 1e-10) << q.transpose();
  EXPECT_EQ(r.projected_iterations, 0);
  EXPECT_GE(r.regularisations, 1);
}

TEST(NewtonFallback, EachLinearSolverKindTakesTheFallback) {
  // The fallback is decided by factorize() failing: every kind must report the indefinite 2×2 as failed.
  for (const solve::LinearSolverKind kind :
       {solve::LinearSolverKind::DENSE_LDLT, solve::LinearSolverKind::SIMPLICIAL_LDLT,
        solve::LinearSolverKind::SUPERNODAL_LLT}) {
    SCOPED_TRACE(std::string(solve::to_string(kind)));
    const ConcaveStart f;
    Eigen::VectorXd q = Eigen::Vector2d(0.3, -1.0);
    solve::NewtonOptions options = tight(true);
    options.linear_solver = kind;
    const solve::SolveReport r = solve::newton(f, q, options);
    EXPECT_TRUE(r.converged()) << r.summary();
    EXPECT_LT((q - MINIMISER).norm(), 1e-10) << q.transpose();
    EXPECT_GE(r.projected_iterations, 1);
    EXPECT_EQ(r.regularisations, 0);
  }
}

} // namespace
} // namespace framesim

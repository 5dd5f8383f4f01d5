#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <limits>
#include <vector>

#include "framesim/solve/newton.hpp"

namespace framesim {
namespace {

// E(q) = Σ_i a (q_i² − 1)² + b/2 Σ_i (q_{i+1} − q_i)² − f·q : nonconvex, bounded below, sparse Hessian.
class DoubleWellChain : public solve::Objective {
public:
  explicit DoubleWellChain(int n, double a = 1.0, double b = 3.0, double f = 0.3) : m_n(n), m_a(a), m_b(b), m_f(f) {}
  Eigen::Index size() const override { return m_n; }
  double value(const Eigen::VectorXd& q) const override {
    double e = 0.0;
    for (int i = 0; i < m_n; ++i) {
      e += m_a * std::pow(q[i] * q[i] - 1.0, 2) - m_f * q[i];
      if (i + 1 < m_n)
        e += 0.5 * m_b * std::pow(q[i + 1] - q[i], 2);
    }
    values.push_back(e);
    return e;
  }
  Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override {
    Eigen::VectorXd g(m_n);
    for (int i = 0; i < m_n; ++i) {
      g[i] = 4.0 * m_a * q[i] * (q[i] * q[i] - 1.0) - m_f;
      if (i + 1 < m_n)
        g[i] -= m_b * (q[i + 1] - q[i]);
      if (i > 0)
        g[i] += m_b * (q[i] - q[i - 1]);
    }
    return g;
  }
  Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override {
    std::vector<Eigen::Triplet<double>> t;
    for (int i = 0; i < m_n; ++i) {
      double d = m_a * (12.0 * q[i] * q[i] - 4.0);
      if (i + 1 < m_n) {
        d += m_b;
        t.emplace_back(i, i + 1, -m_b);
        t.emplace_back(i + 1, i, -m_b);
      }
      if (i > 0)
        d += m_b;
      t.emplace_back(i, i, d);
    }
    Eigen::SparseMatrix<double> H(m_n, m_n);
    H.setFromTriplets(t.begin(), t.end());
    return H;
  }
  mutable std::vector<double> values;

private:
  int m_n;
  double m_a, m_b, m_f;
};

TEST(Newton, ConvergesWithMonotoneEnergyOnANonconvexProblem) {
  DoubleWellChain chain(300);
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(300, -0.2, 0.25); // starts where the Hessian is indefinite
  solve::NewtonOptions options;
  options.gradient_tolerance = 1e-10;
  options.max_iterations = 500;
  const solve::SolveReport r = solve::newton(chain, q, options);
  ASSERT_TRUE(r.converged()) << r.summary();
  EXPECT_LT(r.gradient_norm, 1e-9);
  std::cout << r.summary() << "\n"; // domain walls make this a slow, many-iteration problem
  EXPECT_GT(r.regularisations, 0) << "the start is in the concave region; a shift must have been needed";
  EXPECT_LT(r.energy, r.initial_energy);
  // Every accepted iterate lowers the energy: the accepted values, in order, are decreasing.
  double accepted = r.initial_energy;
  int decreases = 0;
  for (double e : chain.values)
    if (e <= accepted) {
      accepted = e;
      ++decreases;
    }
  EXPECT_GE(decreases, r.iterations);
  EXPECT_NEAR(accepted, r.energy, 1e-12 * std::abs(r.energy));
}

TEST(Newton, QuadraticConvergesInOneStep) {
  DoubleWellChain chain(50, 0.0, 2.0, 0.5); // a = 0: quadratic (singular only through the f term: add pinning)
  class Pinned : public solve::Objective {
  public:
    explicit Pinned(const DoubleWellChain& c) : m_c(c) {}
    Eigen::Index size() const override { return m_c.size(); }
    double value(const Eigen::VectorXd& q) const override { return m_c.value(q) + 0.5 * q.squaredNorm(); }
    Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override { return m_c.gradient(q) + q; }
    Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override {
      Eigen::SparseMatrix<double> I(q.size(), q.size());
      I.setIdentity();
      return m_c.hessian(q) + I;
    }

  private:
    const DoubleWellChain& m_c;
  } pinned(chain);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(50);
  const solve::SolveReport r = solve::newton(pinned, q, {});
  ASSERT_TRUE(r.converged()) << r.summary();
  EXPECT_EQ(r.iterations, 1);
}

TEST(Newton, FailuresAreReportedNotThrown) {
  // NaN at the start.
  class NanObjective : public solve::Objective {
  public:
    Eigen::Index size() const override { return 2; }
    double value(const Eigen::VectorXd&) const override { return std::numeric_limits<double>::quiet_NaN(); }
    Eigen::VectorXd gradient(const Eigen::VectorXd&) const override { return Eigen::Vector2d(1, 1); }
    Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd&) const override {
      Eigen::SparseMatrix<double> I(2, 2);
      I.setIdentity();
      return I;
    }
  } nan_objective;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(2);
  EXPECT_EQ(solve::newton(nan_objective, q, {}).status, solve::SolveStatus::NOT_FINITE);

  // A gradient inconsistent with the energy: no step decreases it.
  class Liar : public solve::Objective {
  public:
    Eigen::Index size() const override { return 1; }
    double value(const Eigen::VectorXd& q) const override { return q[0] * q[0]; }
    Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override {
      return Eigen::VectorXd::Constant(1, -2.0 * q[0] - 1.0);
    }
    Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd&) const override {
      Eigen::SparseMatrix<double> I(1, 1);
      I.setIdentity();
      return I;
    }
  } liar;
  q = Eigen::VectorXd::Constant(1, 1.0);
  const auto r = solve::newton(liar, q, {});
  EXPECT_EQ(r.status, solve::SolveStatus::LINE_SEARCH_FAILED) << r.summary();
  EXPECT_FALSE(r.converged());
  EXPECT_EQ(q[0], 1.0) << "a failed search leaves the last accepted iterate";

  // The iteration cap.
  DoubleWellChain chain(20);
  q = Eigen::VectorXd::Constant(20, 3.0);
  solve::NewtonOptions one;
  one.max_iterations = 1;
  const auto capped = solve::newton(chain, q, one);
  EXPECT_EQ(capped.status, solve::SolveStatus::MAX_ITERATIONS);
  EXPECT_NE(capped.summary().find("iteration cap"), std::string::npos);
}

// E(q) = C + noise + ½ (q − 1)ᵀ diag(d) (q − 1) with a huge constant C: the energy decrease of the last iterations is
// far below the round-off of C, so Armijo alone cannot be decided; Newton must still converge (on the gradient).
class OffsetQuadratic : public solve::Objective {
public:
  Eigen::Index size() const override { return 4; }
  double value(const Eigen::VectorXd& q) const override {
    // A round-off bump of ~8 ulps of C next to the minimiser, as sums of many terms produce: the exact Newton
    // step then "raises" the energy and Armijo rejects it.
    const double noise = (q.array() - 1.0).abs().maxCoeff() < 1e-9 ? 1e-3 : 0.0;
    return 1e12 + noise + 0.5 * (q.array() - 1.0).square().matrix().dot(m_d);
  }
  Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override {
    return m_d.cwiseProduct((q.array() - 1.0).matrix());
  }
  Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& /*q*/) const override {
    Eigen::SparseMatrix<double> H(4, 4);
    for (int i = 0; i < 4; ++i)
      H.insert(i, i) = m_d[i];
    return H;
  }

private:
  Eigen::Vector4d m_d{1e6, 2e6, 1.0, 3.0};
};

TEST(Newton, ConvergesWhenTheEnergyChangeIsBelowRoundOff) {
  OffsetQuadratic objective;
  Eigen::VectorXd q = Eigen::VectorXd::Constant(4, 1.0 + 1e-7);
  solve::NewtonOptions options;
  options.gradient_tolerance = 1e-12;
  const solve::SolveReport report = solve::newton(objective, q, options);
  EXPECT_TRUE(report.converged()) << report.summary();
  EXPECT_LT((q.array() - 1.0).abs().maxCoeff(), 1e-12);
  // Full steps are taken (one to the minimiser, one to confirm): without the round-off rule the line search
  // halves every step and needs ~25 iterations.
  EXPECT_LE(report.iterations, 3) << report.summary();
}

/// A solve stuck at round-off: the gradient is floored at `floor` (as round-off in very stiff samples floors it),
/// the Hessian is 2, and the energy (≈ 1e6 J, so 1e-7 J is its round-off) goes up for any move but one below
/// 1e-13 m, which lowers it by 1e-9 J. So Newton's step −floor/2 is only ever accepted at α ≈ 1.2e-7.
class RoundOffFloor : public solve::Objective {
public:
  explicit RoundOffFloor(double floor) : m_floor(floor) {}
  Eigen::Index size() const override { return 1; }
  double value(const Eigen::VectorXd& q) const override {
    if (q[0] == m_current)
      return m_energy;
    m_trial = q[0];
    m_trial_energy = std::abs(q[0] - m_current) <= 1e-13 ? m_energy - 1e-9 : m_energy + 1.0;
    return m_trial_energy;
  }
  Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override {
    if (q[0] != m_current && q[0] == m_trial) { // Newton moved to the accepted trial point
      m_current = q[0];
      m_energy = m_trial_energy;
    }
    return Eigen::VectorXd::Constant(1, m_floor);
  }
  Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& /*q*/) const override {
    Eigen::SparseMatrix<double> H(1, 1);
    H.insert(0, 0) = 2.0;
    return H;
  }

private:
  double m_floor;
  mutable double m_current = 1.0, m_energy = 1e6, m_trial = 0.0, m_trial_energy = 0.0;
};

TEST(Newton, StallAtRoundOffEndsAsConvergedAfterThreeIterations) {
  // |Δq| = 5e-7 <= 1e-6 max(1, |q|), −½ g·Δq = 2.5e-13 J below the energy's round-off, α < 1e-6: the solve is at
  // round-off, and three such iterations in a row end it as CONVERGED_ROUNDOFF instead of crawling to the cap.
  RoundOffFloor stuck(1e-6);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 1.0);
  const solve::SolveReport report = solve::newton(stuck, q, {});
  EXPECT_EQ(report.status, solve::SolveStatus::CONVERGED_ROUNDOFF) << report.summary();
  EXPECT_TRUE(report.converged());
  EXPECT_EQ(report.iterations, 3) << report.summary();
  EXPECT_LT(std::abs(q[0] - 1.0), 1e-12);
}

TEST(Newton, LargeStepsWithTinyProgressAreNotCalledConverged) {
  // The same, with a Newton step of 5e-6 (> 1e-6): the iterate is not at round-off, so the solve must report the
  // iteration cap rather than convergence.
  RoundOffFloor far(1e-5);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 1.0);
  solve::NewtonOptions options;
  options.max_iterations = 10;
  const solve::SolveReport report = solve::newton(far, q, options);
  EXPECT_EQ(report.status, solve::SolveStatus::MAX_ITERATIONS) << report.summary();
  EXPECT_FALSE(report.converged());
}

/// E(q) = ½ Σ a_i q_i², exact, with a gradient carrying deterministic pseudo-random noise of size `noise` that
/// changes with q, as round-off in the force sums of stiff samples does. The noise is far above the gradient
/// tolerance, so |g| cannot reach it; the energy, computed exactly, shows that the iterate cannot be improved.
class NoisyGradient : public solve::Objective {
public:
  explicit NoisyGradient(double noise) : m_noise(noise) {}
  Eigen::Index size() const override { return 5; }
  double value(const Eigen::VectorXd& q) const override {
    double e = 0.0;
    for (int i = 0; i < 5; ++i)
      e += 0.5 * a(i) * q[i] * q[i];
    return e;
  }
  Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override {
    Eigen::VectorXd g(5);
    for (int i = 0; i < 5; ++i) {
      // A hash of q's bits in [-1, 1]: any move changes the noise, as round-off does.
      std::uint64_t bits = 0;
      std::memcpy(&bits, &q[i], sizeof bits);
      bits = (bits ^ (bits >> 29) ^ static_cast<std::uint64_t>(i + 1)) * 0x9E3779B97F4A7C15ULL;
      const double unit = static_cast<double>(bits >> 11) / static_cast<double>(1ULL << 53);
      g[i] = a(i) * q[i] + m_noise * (2.0 * unit - 1.0);
    }
    return g;
  }
  Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& /*q*/) const override {
    Eigen::SparseMatrix<double> H(5, 5);
    for (int i = 0; i < 5; ++i)
      H.insert(i, i) = a(i);
    return H;
  }

private:
  static double a(int i) { return 1.0 + 2.0 * i; }
  double m_noise;
};

TEST(Newton, GradientAtItsRoundOffFloorEndsAsConvergedRoundOff) {
  NoisyGradient noisy(1e-6);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(5, 1.0);
  const solve::SolveReport report = solve::newton(noisy, q, {});
  EXPECT_EQ(report.status, solve::SolveStatus::CONVERGED_ROUNDOFF) << report.summary();
  EXPECT_LE(report.iterations, 10) << report.summary();
  // The iterate is as close to the minimiser (0) as the noise allows: |q_i| <= noise / a_i, up to a few times.
  EXPECT_LT(q.cwiseAbs().maxCoeff(), 5e-6) << q.transpose();
  EXPECT_GT(report.gradient_norm, 1e-8 * report.initial_gradient_norm) << report.summary();
  EXPECT_EQ(solve::to_string(report.status), "converged (round-off)");
}

TEST(Newton, NoiseAboveTheRoundOffGoalIsNotCalledConverged) {
  // The same noise, 1e-2, is above √tol · |∇E(q₀)| = 1e-4 · 10.2: not round-off of a finished solve.
  NoisyGradient noisy(1e-2);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(5, 1.0);
  solve::NewtonOptions options;
  options.max_iterations = 30;
  const solve::SolveReport report = solve::newton(noisy, q, options);
  EXPECT_FALSE(report.converged()) << report.summary();
}

} // namespace
} // namespace framesim

// The IPC barrier and the friction smoothing: derivatives against central differences, the C² join at d̂ and the
// limits that make them what the contact model needs.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "framesim/contact/barrier.hpp"
#include "framesim/contact/friction_smoothing.hpp"

namespace framesim::contact {
namespace {

// Central differences with h = 1e-7·d̂ on functions of scale d̂²: truncation O(h²) and round-off O(eps/h) both
// stay below 1e-6 relative away from d → 0, where the tolerance is stated per check.
double central(double (*f)(double, double), double x, double p, double h) {
  return (f(x + h, p) - f(x - h, p)) / (2.0 * h);
}

TEST(Barrier, DerivativesMatchCentralDifferences) {
  const double dhat = 2e-3;
  for (double t : {0.01, 0.1, 0.3, 0.5, 0.8, 0.99}) {
    const double d = t * dhat;
    const double h = 1e-6 * d;
    SCOPED_TRACE(d);
    EXPECT_NEAR(barrier_first_derivative(d, dhat), central(barrier, d, dhat, h),
                1e-6 * std::abs(barrier_first_derivative(d, dhat)) + 1e-14);
    EXPECT_NEAR(barrier_second_derivative(d, dhat), central(barrier_first_derivative, d, dhat, h),
                1e-5 * std::abs(barrier_second_derivative(d, dhat)) + 1e-10);
  }
}

TEST(Barrier, IsC2AtDhatAndInfiniteAtContact) {
  const double dhat = 1e-3;
  EXPECT_EQ(barrier(dhat, dhat), 0.0);
  EXPECT_EQ(barrier(2 * dhat, dhat), 0.0);
  const double below = dhat * (1 - 1e-6);
  EXPECT_LT(barrier(below, dhat), 1e-20);
  EXPECT_LT(std::abs(barrier_first_derivative(below, dhat)), 1e-14);
  EXPECT_LT(std::abs(barrier_second_derivative(below, dhat)), 1e-5);
  EXPECT_EQ(barrier(0.0, dhat), std::numeric_limits<double>::infinity());
  EXPECT_EQ(barrier(-1e-9, dhat), std::numeric_limits<double>::infinity());
  EXPECT_GT(barrier(1e-12, dhat), barrier(1e-9, dhat));
}

TEST(Barrier, DecreasesAndIsConvexInsideTheActiveZone) {
  const double dhat = 1.0;
  for (double d = 1e-4; d < dhat; d += 0.01) {
    EXPECT_LT(barrier_first_derivative(d, dhat), 0.0) << d;
    EXPECT_GT(barrier_second_derivative(d, dhat), 0.0) << d;
  }
}

TEST(FrictionSmoothing, DerivativesMatchCentralDifferences) {
  const double eps = 1e-4;
  for (double t : {0.05, 0.3, 0.7, 0.95, 1.5, 4.0}) {
    const double y = t * eps;
    const double h = 1e-6 * eps;
    SCOPED_TRACE(y);
    EXPECT_NEAR(friction_f1(y, eps), central(friction_f0, y, eps, h), 1e-7);
    EXPECT_NEAR(friction_f1_over_y(y, eps) * y, friction_f1(y, eps), 1e-14);
    // (f₁' y − f₁)/y³ from f₁' by differences.
    const double f1_prime = central(friction_f1, y, eps, h);
    EXPECT_NEAR(friction_f2_over_y3(y, eps), (f1_prime * y - friction_f1(y, eps)) / (y * y * y),
                1e-5 * std::abs(friction_f2_over_y3(y, eps)));
  }
}

TEST(FrictionSmoothing, IsC1AtEpsilonAndReachesCoulomb) {
  const double eps = 1e-3;
  EXPECT_NEAR(friction_f0(eps * (1 - 1e-9), eps), friction_f0(eps, eps), 1e-12);
  EXPECT_NEAR(friction_f1(eps * (1 - 1e-9), eps), 1.0, 1e-8);
  EXPECT_EQ(friction_f1(10 * eps, eps), 1.0);
  EXPECT_EQ(friction_f1(0.0, eps), 0.0);
  EXPECT_DOUBLE_EQ(friction_f1_over_y(0.0, eps), 2.0 / eps); // a spring of stiffness 2μλ/ε at rest
  for (double y = 0.0; y < 2 * eps; y += 0.01 * eps)
    EXPECT_LE(friction_f1(y, eps), 1.0 + 1e-15); // never more than μλ
}

} // namespace
} // namespace framesim::contact

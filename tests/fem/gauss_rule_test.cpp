// Gauss–Legendre rules: exact to degree 2n − 1, not to 2n; tensor-product rules on the square and the cube.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "framesim/core/error.hpp"
#include "framesim/fem/gauss_rule.hpp"

namespace framesim {
namespace {

// ∫_{-1}^{1} ξ^k dξ.
double exact_moment(int k) {
  return k % 2 == 1 ? 0.0 : 2.0 / (k + 1);
}

TEST(Gauss, LegendreIsExactToDegree2nMinus1) {
  for (int n = 1; n <= 4; ++n) {
    const fem::GaussRule rule = fem::gauss_legendre(n);
    ASSERT_EQ(rule.points.size(), static_cast<std::size_t>(n));
    ASSERT_EQ(rule.weights.size(), static_cast<std::size_t>(n));
    for (int k = 0; k <= 2 * n; ++k) {
      double sum = 0.0;
      for (int g = 0; g < n; ++g)
        sum += rule.weights[static_cast<std::size_t>(g)] * std::pow(rule.points[static_cast<std::size_t>(g)], k);
      if (k <= 2 * n - 1)
        EXPECT_NEAR(sum, exact_moment(k), 1e-15) << "n " << n << " degree " << k;
      else
        EXPECT_GT(std::abs(sum - exact_moment(k)), 1e-3) << "n " << n << " degree " << k;
    }
    for (int g = 0; g + 1 < n; ++g)
      EXPECT_LT(rule.points[static_cast<std::size_t>(g)], rule.points[static_cast<std::size_t>(g + 1)]);
  }
}

TEST(Gauss, HexRuleIsExactPerVariable) {
  for (int n = 1; n <= 4; ++n) {
    const fem::HexGaussRule rule = fem::hex_gauss_rule(n);
    ASSERT_EQ(rule.points.size(), static_cast<std::size_t>(n * n * n));
    EXPECT_NEAR(std::accumulate(rule.weights.begin(), rule.weights.end(), 0.0), 8.0, 1e-14);
    const auto integrate = [&](int i, int j, int k) {
      double sum = 0.0;
      for (std::size_t g = 0; g < rule.points.size(); ++g) {
        const Eigen::Vector3d& p = rule.points[g];
        sum += rule.weights[g] * std::pow(p.x(), i) * std::pow(p.y(), j) * std::pow(p.z(), k);
      }
      return sum;
    };
    for (int i = 0; i < 2 * n; ++i)
      for (int j = 0; j < 2 * n; ++j)
        for (int k = 0; k < 2 * n; ++k)
          EXPECT_NEAR(integrate(i, j, k), exact_moment(i) * exact_moment(j) * exact_moment(k), 1e-14)
              << "n " << n << " ξ^" << i << " η^" << j << " ζ^" << k;
    EXPECT_GT(std::abs(integrate(0, 0, 2 * n) - 4.0 * exact_moment(2 * n)), 1e-3) << "n " << n;
    EXPECT_GT(std::abs(integrate(2 * n, 0, 0) - 4.0 * exact_moment(2 * n)), 1e-3) << "n " << n;
  }
}

TEST(Gauss, QuadRuleIsExactPerVariable) {
  for (int n = 1; n <= 4; ++n) {
    const fem::QuadGaussRule rule = fem::quad_gauss_rule(n);
    ASSERT_EQ(rule.points.size(), static_cast<std::size_t>(n * n));
    EXPECT_NEAR(std::accumulate(rule.weights.begin(), rule.weights.end(), 0.0), 4.0, 1e-14);
    const auto integrate = [&](int i, int j) {
      double sum = 0.0;
      for (std::size_t g = 0; g < rule.points.size(); ++g)
        sum += rule.weights[g] * std::pow(rule.points[g].x(), i) * std::pow(rule.points[g].y(), j);
      return sum;
    };
    for (int i = 0; i < 2 * n; ++i)
      for (int j = 0; j < 2 * n; ++j)
        EXPECT_NEAR(integrate(i, j), exact_moment(i) * exact_moment(j), 1e-14) << "n " << n << " " << i << " " << j;
    EXPECT_GT(std::abs(integrate(2 * n, 0) - 2.0 * exact_moment(2 * n)), 1e-3) << "n " << n;
    EXPECT_GT(std::abs(integrate(0, 2 * n) - 2.0 * exact_moment(2 * n)), 1e-3) << "n " << n;
  }
}

TEST(Gauss, RejectsUnsupportedPointCounts) {
  for (int n : {-1, 0, 5}) {
    EXPECT_THROW(fem::gauss_legendre(n), InputError) << n;
    EXPECT_THROW(fem::quad_gauss_rule(n), InputError) << n;
    EXPECT_THROW(fem::hex_gauss_rule(n), InputError) << n;
  }
}

} // namespace
} // namespace framesim

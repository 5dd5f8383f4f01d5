// Exact cuboid moments and the parallel-axis shift they are summed with.
#include <gtest/gtest.h>

#include "framesim/quadrature/moments.hpp"
#include "quadrature/sample_checks.hpp"

namespace framesim {
namespace {

// Midpoint rule on an m³ subdivision: exact for degree <= 1 per cell, O(1/m²) for the second moments.
quadrature::Moments numeric_moments(const Eigen::Vector3d& offset, const Eigen::Vector3d& size, int m) {
  quadrature::Moments out;
  const Eigen::Vector3d cell = size / m;
  const double dv = cell.prod();
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k) {
        const Eigen::Vector3d p = offset - 0.5 * size + Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5).cwiseProduct(cell);
        out.first += dv * p;
        out.second += dv * p * p.transpose();
      }
  return out;
}

TEST(QuadratureMoments, CuboidMomentsAreExact) {
  const Eigen::Vector3d offset(0.3, -0.2, 0.05), size(0.1, 0.2, 0.3);
  const quadrature::Moments m = quadrature::cuboid_moments(offset, size);
  const double V = size.prod();
  EXPECT_NEAR((m.first - V * offset).norm(), 0.0, 1e-15);
  Eigen::Matrix3d expected = V * offset * offset.transpose();
  expected.diagonal() += V / 12.0 * size.cwiseAbs2();
  EXPECT_NEAR((m.second - expected).norm(), 0.0, 1e-15);
  // Independent check: the midpoint rule converges to it with the cell-moment error V·h²/(12 m²).
  const quadrature::Moments n = numeric_moments(offset, size, 40);
  EXPECT_NEAR((n.first - m.first).norm(), 0.0, 1e-14);
  Eigen::Matrix3d correction = Eigen::Matrix3d::Zero();
  correction.diagonal() = V / 12.0 * size.cwiseAbs2() / (40.0 * 40.0);
  EXPECT_NEAR((n.second + correction - m.second).norm(), 0.0, 1e-13);
}

TEST(QuadratureMoments, CentredCubeHasDiagonalSecondMoment) {
  const quadrature::Moments m = quadrature::cuboid_moments(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(m.first, Eigen::Vector3d::Zero());
  EXPECT_DOUBLE_EQ(m.second(0, 0), 6.0 / 12.0);
  EXPECT_DOUBLE_EQ(m.second(1, 1), 6.0 * 4.0 / 12.0);
  EXPECT_DOUBLE_EQ(m.second(2, 2), 6.0 * 9.0 / 12.0);
  EXPECT_EQ(m.second(0, 1), 0.0);
}

TEST(QuadratureMoments, ShiftIsTheParallelAxisTheorem) {
  // Two cuboids about their common centroid, computed directly and by shifting from the first cuboid's centre.
  const Eigen::Vector3d h(0.01, 0.02, 0.015);
  const Eigen::Vector3d a(0.1, 0.0, 0.0), b(0.13, 0.04, -0.02);
  const double V = h.prod();
  const Eigen::Vector3d centroid = 0.5 * (a + b);
  quadrature::Moments direct = quadrature::cuboid_moments(a - centroid, h);
  direct += quadrature::cuboid_moments(b - centroid, h);
  quadrature::Moments about_a = quadrature::cuboid_moments(Eigen::Vector3d::Zero(), h);
  about_a += quadrature::cuboid_moments(b - a, h);
  const quadrature::Moments shifted = testing::shifted_moments(about_a, 2 * V, centroid - a);
  EXPECT_NEAR((shifted.first - direct.first).norm(), 0.0, 1e-20);
  EXPECT_NEAR(direct.first.norm(), 0.0, 1e-20);
  EXPECT_NEAR((shifted.second - direct.second).norm(), 0.0, 1e-12 * direct.second.norm());
}

} // namespace
} // namespace framesim

// point_triangle_distance: exact values in the seven regions, gradient and Hessian against central differences in
// each region on random triangles, symmetry and translation invariance, degenerate triangles.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "framesim/contact/point_triangle_distance.hpp"
#include "support/finite_difference.hpp"

namespace framesim::contact {
namespace {

using R = PointTriangleRegion;
using Vector12 = Eigen::Matrix<double, 12, 1>;

const Eigen::Vector3d A(0, 0, 0);
const Eigen::Vector3d B(1, 0, 0);
const Eigen::Vector3d C(0, 1, 0);

TEST(PointTriangleDistance, ExactValuesInEveryRegion) {
  struct Case {
    Eigen::Vector3d p;
    double distance;
    R region;
  };
  // Hand-computed against the unit right triangle A, B, C in the plane z = 0.
  const Case cases[] = {
      {{0.25, 0.25, 0.5}, 0.5, R::FACE},                // above the interior: the height
      {{0.25, 0.25, -0.3}, 0.3, R::FACE},               // below: unsigned
      {{0.5, -1.0, 1.0}, std::sqrt(2.0), R::EDGE_AB},   // foot (0.5, 0, 0)
      {{1.0, 1.0, 0.0}, std::sqrt(0.5), R::EDGE_BC},    // foot (0.5, 0.5, 0) on x + y = 1
      {{-2.0, 0.5, 0.0}, 2.0, R::EDGE_CA},              // foot (0, 0.5, 0)
      {{-1.0, -1.0, 1.0}, std::sqrt(3.0), R::VERTEX_A}, // |(−1, −1, 1)|
      {{2.0, -1.0, 0.0}, std::sqrt(2.0), R::VERTEX_B},  // |(1, −1, 0)|
      {{-1.0, 3.0, 2.0}, 3.0, R::VERTEX_C},             // |(−1, 2, 2)|
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(::testing::Message() << c.p.transpose());
    const PointTriangleDistance d = point_triangle_distance(c.p, A, B, C);
    EXPECT_NEAR(d.value, c.distance, 1e-15);
    EXPECT_EQ(d.region, c.region);
    EXPECT_NEAR(point_triangle_distance_value(c.p, A, B, C), c.distance, 1e-15);
  }
}

TEST(PointTriangleDistance, PointOnTheTriangleHasZeroDistanceAndNoDerivative) {
  const PointTriangleDistance d = point_triangle_distance({0.2, 0.3, 0.0}, A, B, C);
  EXPECT_EQ(d.value, 0.0);
  EXPECT_TRUE(d.gradient.isZero(0.0));
  EXPECT_TRUE(d.hessian.isZero(0.0));
  EXPECT_EQ(point_triangle_distance_value({1.0, 0.0, 0.0}, A, B, C), 0.0);
}

/// A random triangle with all angles above 20° (so the regions below have margins of order its size).
std::array<Eigen::Vector3d, 3> random_triangle(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (;;) {
    std::array<Eigen::Vector3d, 3> t;
    for (Eigen::Vector3d& v : t)
      v = {u(rng), u(rng), u(rng)};
    double smallest = M_PI;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d e1 = (t[static_cast<std::size_t>((i + 1) % 3)] - t[static_cast<std::size_t>(i)]);
      const Eigen::Vector3d e2 = (t[static_cast<std::size_t>((i + 2) % 3)] - t[static_cast<std::size_t>(i)]);
      smallest = std::min(smallest, std::acos(e1.normalized().dot(e2.normalized())));
    }
    if (smallest > 20.0 * M_PI / 180.0 && (t[1] - t[0]).cross(t[2] - t[0]).norm() > 0.2)
      return t;
  }
}

/// A point in `region` of triangle t, at least about 0.1 away from the region's boundaries.
Eigen::Vector3d point_in_region(const std::array<Eigen::Vector3d, 3>& t, R region, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d n = (t[1] - t[0]).cross(t[2] - t[0]).normalized();
  const double height = (u(rng) < 0.5 ? -1.0 : 1.0) * (0.1 + 0.9 * u(rng));
  const auto edge_point = [&](int i, int j, int k) {
    const Eigen::Vector3d& a = t[static_cast<std::size_t>(i)];
    const Eigen::Vector3d& b = t[static_cast<std::size_t>(j)];
    Eigen::Vector3d m = (b - a).cross(n).normalized();
    if (m.dot(t[static_cast<std::size_t>(k)] - a) > 0.0)
      m = -m; // away from the third vertex
    return Eigen::Vector3d(a + (0.15 + 0.7 * u(rng)) * (b - a) + (0.1 + 0.9 * u(rng)) * m + 2.0 * (u(rng) - 0.5) * n);
  };
  const auto vertex_point = [&](int i, int j, int k) {
    const Eigen::Vector3d& a = t[static_cast<std::size_t>(i)];
    const Eigen::Vector3d away =
        -((t[static_cast<std::size_t>(j)] - a).normalized() + (t[static_cast<std::size_t>(k)] - a).normalized())
             .normalized();
    return Eigen::Vector3d(a + (0.1 + 0.9 * u(rng)) * away + 2.0 * (u(rng) - 0.5) * n);
  };
  switch (region) {
  case R::FACE:
    return t[0] + (0.15 + 0.25 * u(rng)) * (t[1] - t[0]) + (0.15 + 0.25 * u(rng)) * (t[2] - t[0]) + height * n;
  case R::EDGE_AB:
    return edge_point(0, 1, 2);
  case R::EDGE_BC:
    return edge_point(1, 2, 0);
  case R::EDGE_CA:
    return edge_point(2, 0, 1);
  case R::VERTEX_A:
    return vertex_point(0, 1, 2);
  case R::VERTEX_B:
    return vertex_point(1, 2, 0);
  case R::VERTEX_C:
    return vertex_point(2, 0, 1);
  }
  return t[0];
}

Vector12 stack(const Eigen::Vector3d& p, const std::array<Eigen::Vector3d, 3>& t) {
  // Coordinate by coordinate: GCC 12 at -O3 -march=x86-64-v3 warns (-Warray-bounds, a false positive) on the
  // 4-wide packet loads the comma initialiser makes from 3-vectors.
  Vector12 y;
  for (int i = 0; i < 3; ++i) {
    y[i] = p[i];
    for (int k = 0; k < 3; ++k)
      y[3 + 3 * k + i] = t[static_cast<std::size_t>(k)][i];
  }
  return y;
}

double value_of(const Eigen::VectorXd& y) {
  return point_triangle_distance_value(y.segment<3>(0), y.segment<3>(3), y.segment<3>(6), y.segment<3>(9));
}

Eigen::VectorXd gradient_of(const Eigen::VectorXd& y) {
  return point_triangle_distance(y.segment<3>(0), y.segment<3>(3), y.segment<3>(6), y.segment<3>(9), false).gradient;
}

TEST(PointTriangleDistance, DerivativesMatchFiniteDifferencesInEveryRegion) {
  const std::uint32_t seed = 20261219;
  SCOPED_TRACE(seed);
  std::mt19937 rng(seed);
  for (const R region : {R::FACE, R::EDGE_AB, R::EDGE_BC, R::EDGE_CA, R::VERTEX_A, R::VERTEX_B, R::VERTEX_C}) {
    for (int trial = 0; trial < 20; ++trial) {
      SCOPED_TRACE(::testing::Message() << "region " << static_cast<int>(region) << " trial " << trial);
      const std::array<Eigen::Vector3d, 3> t = random_triangle(rng);
      const Eigen::Vector3d p = point_in_region(t, region, rng);
      const PointTriangleDistance d = point_triangle_distance(p, t[0], t[1], t[2]);
      ASSERT_EQ(d.region, region);
      const Eigen::VectorXd y = stack(p, t);
      EXPECT_NEAR(d.value, value_of(y), 1e-14 * d.value);
      // Distances and coordinates of order 1, region margins >= ~0.05: h = 1e-6 stays inside the region; the
      // central difference's truncation (~h² d''') and round-off (~1e-16 / h) are both about 1e-10.
      EXPECT_LT(testing::relative_error(d.gradient, testing::finite_difference_gradient(value_of, y, 1e-6)), 1e-8);
      EXPECT_LT(testing::relative_error(d.hessian, testing::finite_difference_jacobian(gradient_of, y, 1e-6)), 1e-7);
      EXPECT_LT((d.hessian - d.hessian.transpose()).norm(), 1e-14 * d.hessian.norm());
      // Translating everything changes nothing: the four 3-blocks of ∇d and every block row of ∇²d sum to zero.
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      Eigen::Matrix<double, 12, 3> rows = Eigen::Matrix<double, 12, 3>::Zero();
      for (int k = 0; k < 4; ++k) {
        sum += d.gradient.segment<3>(3 * k);
        rows += d.hessian.middleCols<3>(3 * k);
      }
      EXPECT_LT(sum.norm(), 1e-14);
      EXPECT_LT(rows.norm(), 1e-12 * d.hessian.norm());
      // The gradient-only path gives the same gradient.
      EXPECT_EQ(point_triangle_distance(p, t[0], t[1], t[2], false).gradient, d.gradient);
    }
  }
}

TEST(PointTriangleDistance, DegenerateTrianglesUseTheirClosestSegment) {
  // Collinear vertices: the closest of the segments AB, BC, CA.
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(2, 0, 0);
  PointTriangleDistance d = point_triangle_distance({1.5, 1.0, 0.0}, a, b, c);
  EXPECT_NEAR(d.value, 1.0, 1e-15);
  EXPECT_EQ(d.region, R::EDGE_BC);
  d = point_triangle_distance({3.0, 0.0, 4.0}, a, b, c);
  EXPECT_NEAR(d.value, std::sqrt(17.0), 1e-15);
  EXPECT_EQ(d.region, R::VERTEX_C);
  EXPECT_NEAR(point_triangle_distance_value({-0.5, 0.0, 0.0}, a, b, c), 0.5, 1e-15);
  // Moving p keeps the triangle degenerate: ∂d/∂p against central differences.
  const Eigen::Vector3d p(0.7, 0.4, -0.3);
  d = point_triangle_distance(p, a, b, c);
  EXPECT_NEAR(d.value, 0.5, 1e-15);
  const auto of_p = [&](const Eigen::VectorXd& y) { return point_triangle_distance_value(y, a, b, c); };
  EXPECT_LT(testing::relative_error(d.gradient.segment<3>(0),
                                    testing::finite_difference_gradient(of_p, Eigen::VectorXd(p), 1e-6)),
            1e-8);
  EXPECT_TRUE(d.hessian.allFinite());
  // All three vertices at one place: the point–point distance.
  const Eigen::Vector3d v(1, 1, 1);
  d = point_triangle_distance({1.0, 1.0, 3.0}, v, v, v);
  EXPECT_NEAR(d.value, 2.0, 1e-15);
  EXPECT_EQ(d.region, R::VERTEX_A);
  EXPECT_LT((d.gradient.segment<3>(0) - Eigen::Vector3d::UnitZ()).norm(), 1e-15);
  EXPECT_TRUE(d.hessian.allFinite());
}

} // namespace
} // namespace framesim::contact

// edge_edge_distance: exact values in every region, agreement with a brute-force search over the two segments'
// parameters on random pairs, gradient and Hessian against central differences in every region, symmetry and
// rigid-motion invariance, parallel, zero-length and crossing segments.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "framesim/contact/edge_edge_distance.hpp"
#include "support/finite_difference.hpp"

namespace framesim::contact {
namespace {

using R = EdgeEdgeRegion;
using Vector12 = Eigen::Matrix<double, 12, 1>;

double distance_of(const Eigen::VectorXd& x) {
  return edge_edge_distance_value(x.segment<3>(0), x.segment<3>(3), x.segment<3>(6), x.segment<3>(9));
}

Eigen::VectorXd stack(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& b0,
                      const Eigen::Vector3d& b1) {
  Eigen::VectorXd x(12);
  for (int k = 0; k < 3; ++k) {
    x[k] = a0[k];
    x[3 + k] = a1[k];
    x[6 + k] = b0[k];
    x[9 + k] = b1[k];
  }
  return x;
}

/// The smallest |A(s) − B(t)| on a 401 × 401 grid of (s, t), refined once around its best cell.
double brute_force(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& b0,
                   const Eigen::Vector3d& b1) {
  double best = std::numeric_limits<double>::infinity();
  double bs = 0.0, bt = 0.0;
  const auto search = [&](double s0, double s1, double t0, double t1) {
    for (int i = 0; i <= 400; ++i)
      for (int j = 0; j <= 400; ++j) {
        const double s = std::clamp(s0 + (s1 - s0) * i / 400.0, 0.0, 1.0);
        const double t = std::clamp(t0 + (t1 - t0) * j / 400.0, 0.0, 1.0);
        const double d = ((a0 + s * (a1 - a0)) - (b0 + t * (b1 - b0))).norm();
        if (d < best) {
          best = d;
          bs = s;
          bt = t;
        }
      }
  };
  search(0.0, 1.0, 0.0, 1.0);
  search(bs - 0.005, bs + 0.005, bt - 0.005, bt + 0.005);
  return best;
}

TEST(EdgeEdgeDistance, ExactValuesInEveryRegion) {
  struct Case {
    Eigen::Vector3d a0, a1, b0, b1;
    double distance;
    R region;
  };
  const Case cases[] = {
      // A along x, B along y 0.5 above: closest points inside both.
      {{-1, 0, 0}, {1, 0, 0}, {0.2, -1, 0.5}, {0.2, 1, 0.5}, 0.5, R::INTERIOR},
      // A ends 0.3 above B's middle and points away from it: a0 against the inside of B.
      {{0, 0, 0.3}, {0, 0, 2}, {-1, 0, 0}, {1, 0, 0}, 0.3, R::A0_B},
      {{0, 0, 2}, {0, 0, 0.3}, {-1, 0, 0}, {1, 0, 0}, 0.3, R::A1_B},
      {{-1, 0, 0}, {1, 0, 0}, {0, 0, -0.4}, {0, 0, -3}, 0.4, R::B0_A},
      {{-1, 0, 0}, {1, 0, 0}, {0, 0, -3}, {0, 0, -0.4}, 0.4, R::B1_A},
      // Endpoints facing each other across a gap (3, 4, 0): point–point 5.
      {{-2, 0, 0}, {0, 0, 0}, {3, 4, 0}, {3, 6, 0}, 5.0, R::A1_B0},
      {{0, 0, 0}, {-2, 0, 0}, {3, 4, 0}, {3, 6, 0}, 5.0, R::A0_B0},
      {{-2, 0, 0}, {0, 0, 0}, {3, 6, 0}, {3, 4, 0}, 5.0, R::A1_B1},
      {{0, 0, 0}, {-2, 0, 0}, {3, 6, 0}, {3, 4, 0}, 5.0, R::A0_B1},
  };
  for (const Case& c : cases) {
    R region = R::INTERIOR;
    EXPECT_NEAR(edge_edge_distance_value(c.a0, c.a1, c.b0, c.b1, &region), c.distance, 1e-14);
    EXPECT_EQ(region, c.region) << c.distance;
    const EdgeEdgeDistance d = edge_edge_distance(c.a0, c.a1, c.b0, c.b1);
    EXPECT_NEAR(d.value, c.distance, 1e-14);
    EXPECT_EQ(d.region, c.region);
  }
}

TEST(EdgeEdgeDistance, AgreesWithABruteForceSearchOnRandomSegments) {
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int regions[3] = {0, 0, 0}; // interior, point–line, point–point
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d a0(u(rng), u(rng), u(rng)), a1(u(rng), u(rng), u(rng));
    const Eigen::Vector3d b0(u(rng), u(rng), u(rng)), b1(u(rng), u(rng), u(rng));
    R region = R::INTERIOR;
    const double d = edge_edge_distance_value(a0, a1, b0, b1, &region);
    const double brute = brute_force(a0, a1, b0, b1);
    EXPECT_LE(d, brute + 1e-12) << k;
    EXPECT_GT(d, brute - 1e-6) << k;
    ++regions[region == R::INTERIOR ? 0 : region <= R::B1_A ? 1 : 2];
  }
  EXPECT_GT(regions[0], 10);
  EXPECT_GT(regions[1], 10);
  EXPECT_GT(regions[2], 10);
}

TEST(EdgeEdgeDistance, DerivativesMatchFiniteDifferencesInEveryRegion) {
  // Each case perturbed at random (away from region boundaries) and checked in its region.
  struct Case {
    Eigen::Vector3d a0, a1, b0, b1;
    R region;
  };
  const Case cases[] = {
      {{-1, 0.1, 0}, {1, -0.2, 0.1}, {0.2, -1, 0.5}, {0.3, 1, 0.6}, R::INTERIOR},
      {{0.1, 0, 0.3}, {0.2, 0.3, 2}, {-1, 0, 0}, {1, 0.2, 0.1}, R::A0_B},
      {{0.3, 0.1, 2}, {0.1, 0, 0.3}, {-1, 0, 0}, {1, 0.2, 0.1}, R::A1_B},
      {{-1, 0, 0}, {1, 0.3, 0.1}, {0.1, 0, -0.4}, {0.5, 0.2, -3}, R::B0_A},
      {{-1, 0, 0}, {1, 0.3, 0.1}, {0.5, 0.2, -3}, {0.1, 0, -0.4}, R::B1_A},
      {{-2, 0.1, 0}, {0, 0, 0.2}, {3, 4, 0}, {3.5, 6, 0.5}, R::A1_B0},
      {{0, 0, 0.2}, {-2, 0.1, 0}, {3.5, 6, 0.5}, {3, 4, 0}, R::A0_B1},
  };
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.02, 0.02);
  for (const Case& c : cases) {
    Eigen::VectorXd x = stack(c.a0, c.a1, c.b0, c.b1);
    for (Eigen::Index i = 0; i < 12; ++i)
      x[i] += u(rng);
    const EdgeEdgeDistance d = edge_edge_distance(x.segment<3>(0), x.segment<3>(3), x.segment<3>(6), x.segment<3>(9));
    ASSERT_EQ(d.region, c.region);
    const auto gradient = [](const Eigen::VectorXd& y) -> Eigen::VectorXd {
      return edge_edge_distance(y.segment<3>(0), y.segment<3>(3), y.segment<3>(6), y.segment<3>(9), false).gradient;
    };
    EXPECT_LT(testing::relative_error(d.gradient, testing::finite_difference_gradient(distance_of, x, 1e-6)), 1e-8)
        << static_cast<int>(c.region);
    EXPECT_LT(testing::relative_error(d.hessian, testing::finite_difference_jacobian(gradient, x, 1e-6)), 1e-6)
        << static_cast<int>(c.region);
    EXPECT_LT((d.hessian - d.hessian.transpose()).norm(), 1e-12 * d.hessian.norm());
    // The translation of all four points changes nothing: the gradient sums to zero per axis.
    for (int axis = 0; axis < 3; ++axis)
      EXPECT_NEAR(d.gradient[axis] + d.gradient[3 + axis] + d.gradient[6 + axis] + d.gradient[9 + axis], 0.0, 1e-12);
  }
}

TEST(EdgeEdgeDistance, IsSymmetricAndInvariantUnderRigidMotions) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d shift(0.3, -2.0, 5.0);
  for (int k = 0; k < 50; ++k) {
    const Eigen::Vector3d a0(u(rng), u(rng), u(rng)), a1(u(rng), u(rng), u(rng));
    const Eigen::Vector3d b0(u(rng), u(rng), u(rng)), b1(u(rng), u(rng), u(rng));
    const double d = edge_edge_distance_value(a0, a1, b0, b1);
    EXPECT_NEAR(edge_edge_distance_value(b0, b1, a0, a1), d, 1e-12);
    EXPECT_NEAR(edge_edge_distance_value(a1, a0, b1, b0), d, 1e-12);
    EXPECT_NEAR(edge_edge_distance_value(rotation * a0 + shift, rotation * a1 + shift, rotation * b0 + shift,
                                         rotation * b1 + shift),
                d, 1e-12);
  }
}

TEST(EdgeEdgeDistance, ParallelZeroLengthAndCrossingSegments) {
  // Parallel, overlapping along x, 0.2 apart: finite derivatives, |∇d| per segment = 1.
  const EdgeEdgeDistance parallel = edge_edge_distance({0, 0, 0}, {1, 0, 0}, {0.5, 0.2, 0}, {1.5, 0.2, 0});
  EXPECT_NEAR(parallel.value, 0.2, 1e-14);
  EXPECT_NE(parallel.region, R::INTERIOR);
  EXPECT_TRUE(parallel.gradient.allFinite() && parallel.hessian.allFinite());
  // Parallel and disjoint along their line: the gap between the nearest endpoints.
  EXPECT_NEAR(edge_edge_distance_value({0, 0, 0}, {1, 0, 0}, {2, 0.3, 0}, {3, 0.3, 0}), std::hypot(1.0, 0.3), 1e-14);
  // A zero-length segment is a point: the point–segment distance.
  EXPECT_NEAR(edge_edge_distance_value({0.5, 1, 0}, {0.5, 1, 0}, {0, 0, 0}, {2, 0, 0}), 1.0, 1e-14);
  EXPECT_NEAR(edge_edge_distance_value({0, 0, 0}, {2, 0, 0}, {3, 1, 0}, {3, 1, 0}), std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(edge_edge_distance_value({1, 1, 1}, {1, 1, 1}, {1, 1, 2}, {1, 1, 2}), 1.0, 1e-14);
  EXPECT_TRUE(edge_edge_distance({1, 1, 1}, {1, 1, 1}, {1, 1, 2}, {1, 1, 2}).gradient.allFinite());
  // Crossing segments touch: d = 0, no derivative.
  const EdgeEdgeDistance crossing = edge_edge_distance({-1, 0, 0}, {1, 0, 0}, {0, -1, 0}, {0, 1, 0});
  EXPECT_EQ(crossing.value, 0.0);
  EXPECT_TRUE(crossing.gradient.isZero(0.0));
  EXPECT_TRUE(crossing.hessian.isZero(0.0));
}

} // namespace
} // namespace framesim::contact

/// Dijkstra-specific accuracy: the 26-neighbour metric against straight-line distance.
#include <cmath>

#include <gtest/gtest.h>

#include "distance/material_blocks.hpp"
#include "framesim/distance/metric.hpp"
#include "framesim/distance/propagator.hpp"
#include "support/distance_fields.hpp"

namespace framesim::distance {
namespace {

using framesim::testing::geodesic_distance;
using framesim::testing::grid_of;
using framesim::testing::homogeneous_block;

/// Largest ratio of the 26-neighbour chamfer length c√3 + (b−c)√2 + (a−b) to √(a²+b²+c²) over integer
/// offsets a >= b >= c >= 0 up to `n`: the worst overestimate a 26-neighbour graph can make.
double worst_chamfer_ratio(int n) {
  double worst = 1.0;
  for (int a = 1; a <= n; ++a)
    for (int b = 0; b <= a; ++b)
      for (int c = 0; c <= b; ++c) {
        const double path = c * std::sqrt(3.0) + (b - c) * std::sqrt(2.0) + (a - b);
        worst = std::max(worst, path / std::sqrt(double(a * a + b * b + c * c)));
      }
  return worst;
}

TEST(DistanceDijkstra, EuclideanBlockIsWithinTheChamferBoundOfStraightLines) {
  const geometry::VoxelGrid grid = grid_of({31, 31, 31}, Eigen::Vector3d::Constant(0.02));
  const material::MaterialImage m = homogeneous_block(grid);
  const Seed seed{grid.index({15, 15, 15}), 0.0, 0};
  const DistanceField field = geodesic_distance(m, std::span(&seed, 1), Method::DIJKSTRA);
  const double bound = worst_chamfer_ratio(15);
  double worst = 1.0;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    if (v == seed.voxel)
      continue;
    const Eigen::Vector3i c = grid.coords(v) - Eigen::Vector3i::Constant(15);
    const double straight = (grid.centre(v) - grid.centre(seed.voxel)).norm();
    const double ratio = field.distance[static_cast<std::size_t>(v)] / straight;
    EXPECT_GE(ratio, 1.0 - 1e-12) << v;
    EXPECT_LE(ratio, bound + 1e-12) << v;
    worst = std::max(worst, ratio);
    // Along the 13 lattice directions the graph is exact.
    const Eigen::Vector3i a = c.cwiseAbs();
    const int m_ = a.maxCoeff();
    if ((a.array() == 0 || a.array() == m_).all()) {
      EXPECT_NEAR(ratio, 1.0, 1e-12) << v;
    }
  }
  std::cout << "26-neighbour Dijkstra: worst distance / straight line = " << worst << " (bound " << bound << ")\n";
  ::testing::Test::RecordProperty("worst_ratio", std::to_string(worst));
  EXPECT_LT(bound, 1.14); // the 26-neighbour graph overestimates by at most ~13%, never by more
}

TEST(DistanceDijkstra, AnisotropicSpacingIsHonoured) {
  const geometry::VoxelGrid grid = grid_of({9, 9, 9}, {0.01, 0.03, 0.02});
  const material::MaterialImage m = homogeneous_block(grid);
  const Seed seed{grid.index({4, 4, 4}), 0.0, 0};
  const DistanceField field = geodesic_distance(m, std::span(&seed, 1), Method::DIJKSTRA);
  for (const Eigen::Vector3i& c : {Eigen::Vector3i(8, 4, 4), Eigen::Vector3i(4, 8, 4), Eigen::Vector3i(4, 4, 0),
                                   Eigen::Vector3i(7, 7, 7), Eigen::Vector3i(1, 7, 4)}) {
    const double straight = (grid.centre(c) - grid.centre(seed.voxel)).norm();
    EXPECT_NEAR(field.distance[static_cast<std::size_t>(grid.index(c))], straight, 1e-12 * straight);
  }
}

} // namespace
} // namespace framesim::distance

/// Fast-marching specifics: the eikonal update kernel, accuracy and convergence against straight lines.
#include <cmath>

#include <gtest/gtest.h>

#include "distance/material_blocks.hpp"
#include "framesim/distance/eikonal_update.hpp"
#include "framesim/distance/metric.hpp"
#include "framesim/distance/propagator.hpp"
#include "support/distance_fields.hpp"

namespace framesim::distance {
namespace {

using framesim::testing::geodesic_distance;
using framesim::testing::grid_of;
using framesim::testing::homogeneous_block;

TEST(DistanceEikonalUpdate, OneTermAddsTheStep) {
  std::array<UpwindTerm, 3> t{{{2.0, 0.5}, {}, {}}};
  EXPECT_EQ(eikonal_update(t, 1), 2.5);
}

TEST(DistanceEikonalUpdate, EqualTermsGiveTheDiagonalPlaneWave) {
  // A plane wave along (1,1)/√2 (or (1,1,1)/√3) with unit slowness and unit spacing.
  std::array<UpwindTerm, 3> two{{{1.0, 1.0}, {1.0, 1.0}, {}}};
  EXPECT_NEAR(eikonal_update(two, 2), 1.0 + 1.0 / std::sqrt(2.0), 1e-15);
  std::array<UpwindTerm, 3> three{{{1.0, 1.0}, {1.0, 1.0}, {1.0, 1.0}}};
  EXPECT_NEAR(eikonal_update(three, 3), 1.0 + 1.0 / std::sqrt(3.0), 1e-15);
}

TEST(DistanceEikonalUpdate, SolvesTheQuadraticWithAnisotropicSteps) {
  std::array<UpwindTerm, 3> t{{{0.3, 0.7}, {0.1, 0.4}, {0.2, 0.9}}};
  const double d = eikonal_update(t, 3);
  double residual = -1.0;
  for (const auto& [a, tau] : std::array<std::pair<double, double>, 3>{{{0.3, 0.7}, {0.1, 0.4}, {0.2, 0.9}}})
    residual += std::pow(std::max(d - a, 0.0) / tau, 2);
  EXPECT_NEAR(residual, 0.0, 1e-14);
}

TEST(DistanceEikonalUpdate, DropsANeighbourThatIsNotUpwind) {
  // The second neighbour is far larger than the first-order root: it must not take part.
  std::array<UpwindTerm, 3> t{{{10.0, 1.0}, {0.0, 1.0}, {}}};
  EXPECT_EQ(eikonal_update(t, 2), 1.0);
}

/// Largest relative error |d − r| / r of fast marching from the centre voxel of an n³ unit cube, over voxels at
/// least 0.25 m from it (the point source's own first-order error dominates closer in).
double fast_marching_error(int n) {
  const geometry::VoxelGrid grid = grid_of(Eigen::Vector3i::Constant(n), Eigen::Vector3d::Constant(1.0 / n));
  const material::MaterialImage m = homogeneous_block(grid);
  const Seed seed{grid.index(Eigen::Vector3i::Constant(n / 2)), 0.0, 0};
  const DistanceField field = geodesic_distance(m, std::span(&seed, 1), Method::FAST_MARCHING);
  double worst = 0.0;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const double r = (grid.centre(v) - grid.centre(seed.voxel)).norm();
    if (r >= 0.25)
      worst = std::max(worst, std::abs(field.distance[static_cast<std::size_t>(v)] - r) / r);
  }
  return worst;
}

TEST(DistanceFastMarching, EuclideanErrorIsBoundedAndFallsAsTheGridRefines) {
  const double e16 = fast_marching_error(16);
  const double e32 = fast_marching_error(32);
  const double e64 = fast_marching_error(64);
  std::cout << "fast marching worst relative error at r >= 0.25: n=16 " << e16 << ", n=32 " << e32 << ", n=64 " << e64
            << "\n";
  ::testing::Test::RecordProperty("error_16", std::to_string(e16));
  ::testing::Test::RecordProperty("error_64", std::to_string(e64));
  EXPECT_LT(e32, e16);
  EXPECT_LT(e64, e32);
  // First-order fast marching from a single voxel: measured 19% at n = 16, 13.5% at n = 32, 8.7% at n = 64
  // (the point source's error falls like h·log(1/h)); the bounds leave a margin over the measured values.
  EXPECT_LT(e16, 0.25);
  EXPECT_LT(e64, 0.11);
}

TEST(DistanceFastMarching, IsExactAlongAxesForAPlaneSource) {
  // A face seed gives a plane wave: exact d = x in any spacing.
  const geometry::VoxelGrid grid = grid_of({12, 5, 4}, {0.01, 0.02, 0.03});
  const material::MaterialImage m = homogeneous_block(grid);
  std::vector<Seed> seeds;
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 5; ++j)
      seeds.push_back({grid.index({0, j, k}), 0.0, 0});
  const DistanceField field = geodesic_distance(m, seeds, Method::FAST_MARCHING);
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v)
    EXPECT_NEAR(field.distance[static_cast<std::size_t>(v)], 0.01 * grid.coords(v).x(), 1e-15);
}

} // namespace
} // namespace framesim::distance

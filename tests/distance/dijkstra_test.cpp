/// Dijkstra-specific accuracy: the 26-neighbour metric against straight-line distance.
#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <random>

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

/// Textbook Dijkstra with a binary heap over the same 26-neighbour graph and edge costs ℓ·½(s_a + s_b), for
/// comparison with the propagator's bucket queue.
std::vector<double> reference_dijkstra(const geometry::VoxelGrid& grid, const std::vector<double>& s,
                                       const std::vector<Seed>& seeds, double max_distance) {
  std::vector<double> d(static_cast<std::size_t>(grid.voxel_count()), INFINITE_DISTANCE);
  using Entry = std::pair<double, std::int64_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> queue;
  for (const Seed& seed : seeds)
    if (s[static_cast<std::size_t>(seed.voxel)] > 0.0 && seed.distance <= max_distance &&
        seed.distance < d[static_cast<std::size_t>(seed.voxel)]) {
      d[static_cast<std::size_t>(seed.voxel)] = seed.distance;
      queue.push({seed.distance, seed.voxel});
    }
  while (!queue.empty()) {
    const auto [dv, v] = queue.top();
    queue.pop();
    if (dv > d[static_cast<std::size_t>(v)])
      continue;
    const Eigen::Vector3i c = grid.coords(v);
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const Eigen::Vector3i n = c + Eigen::Vector3i(di, dj, dk);
          if ((di == 0 && dj == 0 && dk == 0) || !grid.contains(n))
            continue;
          const auto w = static_cast<std::size_t>(grid.index(n));
          if (s[w] <= 0.0)
            continue;
          const double half_length = 0.5 * Eigen::Vector3d(di, dj, dk).cwiseProduct(grid.spacing).norm();
          const double dw = dv + half_length * (s[static_cast<std::size_t>(v)] + s[w]);
          if (dw < d[w] && dw <= max_distance) {
            d[w] = dw;
            queue.push({dw, static_cast<std::int64_t>(w)});
          }
        }
  }
  return d;
}

TEST(DistanceDijkstra, EqualsABinaryHeapDijkstraBitForBitOnRandomMaterial) {
  // Moduli spread over four decades, holes, anisotropic voxels, seeds at sub-voxel distances and a cutoff: the
  // bucket queue pops voxels of one bucket in any order, which must not change a single distance.
  const std::uint64_t seed = 20261224;
  std::cout << "seed " << seed << "\n";
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> decades(0.0, 4.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const geometry::VoxelGrid grid = grid_of({23, 19, 17}, {0.01, 0.013, 0.008});
  const material::MaterialImage m = framesim::testing::material_of(
      grid, [&](const Eigen::Vector3i&) { return unit(rng) < 0.1 ? 0.0 : 1e3 * std::pow(10.0, decades(rng)); });
  const Slowness slow = slowness(m, Metric::COMPLIANCE);
  Propagator propagator(grid, slow.values, Method::DIJKSTRA);
  for (const double cutoff : {INFINITE_DISTANCE, 0.5}) {
    std::vector<Seed> seeds;
    for (int i = 0; i < 6; ++i)
      seeds.push_back({static_cast<std::int64_t>(rng() % static_cast<std::uint64_t>(grid.voxel_count())),
                       i % 2 == 0 ? 0.0 : 0.05 * unit(rng), i});
    propagator.run(seeds, cutoff);
    const std::vector<double> expected = reference_dijkstra(grid, slow.values, seeds, cutoff);
    std::size_t reached = 0;
    for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
      ASSERT_EQ(propagator.distance(v), expected[static_cast<std::size_t>(v)]) << "voxel " << v;
      reached += std::isfinite(expected[static_cast<std::size_t>(v)]) ? 1 : 0;
    }
    EXPECT_GT(reached, std::size_t{100});
    if (std::isfinite(cutoff)) {
      EXPECT_LT(reached, static_cast<std::size_t>(0.9 * static_cast<double>(grid.voxel_count())));
    }
  }
}

TEST(DistanceDijkstra, ExactTiesGoToALabelThatReachesTheVoxelFirst) {
  // Three seeds on a homogeneous block, placed symmetrically: many voxels are equidistant from two of them (the
  // mirrored paths sum the same steps). The bucket queue pops such voxels in no particular order; each still has
  // the distance of the nearest seed and the label of a seed at that distance.
  const geometry::VoxelGrid grid = grid_of({21, 11, 9}, Eigen::Vector3d::Constant(0.01));
  const material::MaterialImage m = homogeneous_block(grid);
  const Slowness slow = slowness(m, Metric::EUCLIDEAN);
  const std::vector<Seed> seeds{
      {grid.index({2, 5, 4}), 0.0, 2}, {grid.index({18, 5, 4}), 0.0, 0}, {grid.index({10, 5, 4}), 0.0, 1}};
  Propagator all(grid, slow.values, Method::DIJKSTRA);
  all.run(seeds);
  const auto n = static_cast<std::size_t>(grid.voxel_count());
  std::vector<double> from(3 * n);
  Propagator single(grid, slow.values, Method::DIJKSTRA);
  for (const Seed& seed : seeds) {
    single.run(std::span(&seed, 1));
    for (std::size_t v = 0; v < n; ++v)
      from[static_cast<std::size_t>(seed.label) * n + v] = single.distance(static_cast<std::int64_t>(v));
  }
  int tied = 0;
  for (std::size_t v = 0; v < n; ++v) {
    const double best = std::min({from[v], from[n + v], from[2 * n + v]});
    const auto label = static_cast<std::size_t>(all.label(static_cast<std::int64_t>(v)));
    ASSERT_EQ(all.distance(static_cast<std::int64_t>(v)), best) << v;
    ASSERT_LT(label, 3U) << v;
    EXPECT_EQ(from[label * n + v], best) << v;
    tied += (from[v] == best) + (from[n + v] == best) + (from[2 * n + v] == best) > 1 ? 1 : 0;
  }
  EXPECT_GT(tied, 50); // the case has ties to resolve
}

} // namespace
} // namespace framesim::distance

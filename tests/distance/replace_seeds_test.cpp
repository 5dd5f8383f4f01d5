#include <gtest/gtest.h>

#include "distance/material_blocks.hpp"
#include "framesim/core/error.hpp"
#include "framesim/distance/metric.hpp"
#include "framesim/distance/propagator.hpp"

namespace framesim::distance {
namespace {

using framesim::testing::grid_of;
using framesim::testing::material_of;

TEST(PropagatorReplaceSeeds, EqualsAFreshRunWithTheNewSeedSet) {
  const geometry::VoxelGrid grid = grid_of({20, 18, 16}, {0.01, 0.012, 0.011});
  // Two materials and a hole, so cells and paths are irregular.
  const material::MaterialImage m = material_of(grid, [](const Eigen::Vector3i& c) {
    if (c.x() > 8 && c.x() < 12 && c.y() < 12)
      return 0.0;
    return c.z() < 8 ? 1e6 : 7e4;
  });
  const Slowness s = slowness(m, Metric::COMPLIANCE);
  std::vector<Seed> seeds{{grid.index({2, 2, 2}), 0.0, 0},
                          {grid.index({17, 3, 4}), 0.0, 1},
                          {grid.index({5, 15, 12}), 0.0, 2},
                          {grid.index({15, 14, 14}), 0.0, 3}};
  Propagator incremental(grid, s.values, Method::DIJKSTRA);
  incremental.run(seeds);
  // Move seeds 1 and 3.
  const std::vector<Seed> moved{{grid.index({14, 2, 9}), 0.0, 1}, {grid.index({10, 16, 3}), 0.0, 3}};
  seeds[1] = moved[0];
  seeds[3] = moved[1];
  const std::vector<std::int32_t> dropped{1, 3};
  incremental.replace_seeds(dropped, moved);
  Propagator fresh(grid, s.values, Method::DIJKSTRA);
  fresh.run(seeds);
  int differing_labels = 0;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const double d = fresh.distance(v);
    if (d == INFINITE_DISTANCE) {
      EXPECT_EQ(incremental.distance(v), INFINITE_DISTANCE);
      continue;
    }
    EXPECT_EQ(incremental.distance(v), d) << v;
    differing_labels += incremental.label(v) != fresh.label(v);
  }
  EXPECT_LE(differing_labels, 10); // only exact ties may differ
}

TEST(PropagatorReplaceSeeds, RefusesFastMarching) {
  const geometry::VoxelGrid grid = grid_of({4, 4, 4});
  const material::MaterialImage m = material_of(grid, [](const Eigen::Vector3i&) { return 1.0; });
  const Slowness s = slowness(m, Metric::EUCLIDEAN);
  Propagator p(grid, s.values, Method::FAST_MARCHING);
  const std::vector<std::int32_t> dropped{0};
  EXPECT_THROW(p.replace_seeds(dropped, {}), InternalError);
}

} // namespace
} // namespace framesim::distance

/// Farthest-point insertion with block maxima against the plain scan, and Lloyd steps independent of threads.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "distance/material_blocks.hpp"
#include "framesim/distance/metric.hpp"
#include "framesim/distance/propagator.hpp"
#include "framesim/placement/farthest_point_insertion.hpp"
#include "framesim/placement/frame_placement.hpp"
#include "framesim/placement/lloyd_relaxation.hpp"

namespace framesim::placement {
namespace {

using framesim::testing::grid_of;

std::vector<std::int64_t> inside_of(const material::MaterialImage& m) {
  std::vector<std::int64_t> inside;
  for (std::int64_t v = 0; v < m.grid.voxel_count(); ++v)
    if (m.inside[static_cast<std::size_t>(v)] != 0)
      inside.push_back(v);
  return inside;
}

/// Inserts `count` frames after `start` with the plain definition: a full scan for the farthest voxel, then an
/// extension of the propagation, each time.
std::vector<std::int64_t> plain_insertion(const material::MaterialImage& m, const distance::Slowness& s,
                                          std::int64_t start, int count) {
  distance::Propagator propagator(m.grid, s.values, distance::Method::DIJKSTRA);
  const distance::Seed first{start, 0.0, 0};
  propagator.run(std::span(&first, 1));
  const std::vector<std::int64_t> inside = inside_of(m);
  std::vector<std::int64_t> chosen;
  for (int n = 0; n < count; ++n) {
    const std::int64_t v = farthest_voxel(propagator, inside);
    chosen.push_back(v);
    const distance::Seed seed{v, 0.0, n + 1};
    propagator.extend(std::span(&seed, 1));
  }
  return chosen;
}

std::vector<std::int64_t> tracked_insertion(const material::MaterialImage& m, const distance::Slowness& s,
                                            std::int64_t start, int count) {
  distance::Propagator propagator(m.grid, s.values, distance::Method::DIJKSTRA);
  std::vector<Frame> frames(1);
  frames[0].seed_voxels = {start};
  frames[0].rest_position = m.grid.centre(start);
  propagator.run(frame_seeds(frames));
  insert_farthest_points(propagator, inside_of(m), count, frames);
  std::vector<std::int64_t> chosen;
  for (std::size_t f = 1; f < frames.size(); ++f)
    chosen.push_back(frames[f].seed_voxels.front());
  return chosen;
}

TEST(FarthestPoint, BlockMaximaChooseWhatAFullScanChoosesOnAHeterogeneousObject) {
  // 36,000 voxels: 9 blocks of the tracker; moduli over three decades and 15% holes.
  const std::uint64_t seed = 7;
  std::cout << "seed " << seed << "\n";
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const geometry::VoxelGrid grid = grid_of({40, 30, 30}, Eigen::Vector3d::Constant(0.01));
  const material::MaterialImage m = framesim::testing::material_of(grid, [&](const Eigen::Vector3i& c) {
    if (c.x() == 0)
      return 1e5; // one connected wall, so every inside voxel is reached
    return unit(rng) < 0.15 ? 0.0 : 1e4 * std::pow(10.0, 3.0 * unit(rng));
  });
  const distance::Slowness s = distance::slowness(m, distance::Metric::COMPLIANCE);
  EXPECT_EQ(tracked_insertion(m, s, 0, 60), plain_insertion(m, s, 0, 60));
}

TEST(FarthestPoint, TiesGoToTheLowestIndexAsInAFullScan) {
  // A homogeneous block from a corner: the Euclidean distances tie everywhere by symmetry.
  const material::MaterialImage m =
      framesim::testing::homogeneous_block(grid_of({20, 20, 20}, Eigen::Vector3d::Constant(0.01)));
  const distance::Slowness s = distance::slowness(m, distance::Metric::EUCLIDEAN);
  EXPECT_EQ(tracked_insertion(m, s, 0, 40), plain_insertion(m, s, 0, 40));
}

TEST(Lloyd, StepDoesNotDependOnTheNumberOfThreads) {
  // 125,000 inside voxels: the step cuts them into two chunks of its parallel passes.
  const material::MaterialImage m =
      framesim::testing::material_of(grid_of({50, 50, 50}, Eigen::Vector3d::Constant(0.01)),
                                     [](const Eigen::Vector3i& c) { return c.x() < 20 ? 1e4 : 1e6; });
  const distance::Slowness s = distance::slowness(m, distance::Metric::COMPLIANCE);
  std::vector<Frame> frames(1);
  frames[0].seed_voxels = {0};
  frames[0].rest_position = m.grid.centre(std::int64_t{0});
  distance::Propagator propagator(m.grid, s.values, distance::Method::DIJKSTRA);
  propagator.run(frame_seeds(frames));
  const std::vector<std::int64_t> inside = inside_of(m);
  insert_farthest_points(propagator, inside, 24, frames);
  std::vector<Frame> serial = frames;
  std::vector<Frame> parallel = frames;
  LloydStep one;
  {
    const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
    one = lloyd_step(m.grid, propagator.labels(), inside, serial);
  }
  const LloydStep all = lloyd_step(m.grid, propagator.labels(), inside, parallel);
  EXPECT_GT(one.moved, 0);
  EXPECT_EQ(one.moved_frames, all.moved_frames);
  EXPECT_EQ(one.max_move, all.max_move);
  for (std::size_t f = 0; f < frames.size(); ++f)
    EXPECT_EQ(serial[f].seed_voxels, parallel[f].seed_voxels) << "frame " << f;
}

} // namespace
} // namespace framesim::placement

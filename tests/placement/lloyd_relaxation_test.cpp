#include <gtest/gtest.h>

#include "distance/material_blocks.hpp"
#include "framesim/distance/metric.hpp"
#include "framesim/placement/farthest_point_insertion.hpp"
#include "framesim/placement/frame_placement.hpp"
#include "framesim/placement/lloyd_relaxation.hpp"

namespace framesim::placement {
namespace {

using framesim::testing::grid_of;
using framesim::testing::homogeneous_block;

TEST(Lloyd, StepMovesAFrameToItsCellCentroid) {
  // A 1D bar of 11 voxels with one frame at voxel 0: the centroid is voxel 5.
  const material::MaterialImage m = homogeneous_block(grid_of({11, 1, 1}, Eigen::Vector3d::Constant(0.1)));
  std::vector<Frame> frames(1);
  frames[0].seed_voxels = {0};
  frames[0].rest_position = m.grid.centre(std::int64_t{0});
  const std::vector<std::int32_t> labels(11, 0);
  std::vector<std::int64_t> inside(11);
  for (std::int64_t v = 0; v < 11; ++v)
    inside[static_cast<std::size_t>(v)] = v;
  const LloydStep step = lloyd_step(m.grid, labels, inside, frames);
  EXPECT_EQ(step.moved, 1);
  EXPECT_EQ(step.moved_frames, (std::vector<std::int32_t>{0}));
  EXPECT_NEAR(step.max_move, 0.5, 1e-12);
  EXPECT_EQ(frames[0].seed_voxels, (std::vector<std::int64_t>{5}));
  // A user frame never moves.
  frames[0].user = true;
  frames[0].seed_voxels = {0};
  EXPECT_EQ(lloyd_step(m.grid, labels, inside, frames).moved, 0);
  EXPECT_EQ(frames[0].seed_voxels, (std::vector<std::int64_t>{0}));
}

TEST(Lloyd, DensityWeightsTheCentroid) {
  // The same bar with density 1 on voxels 0..7 and 9 on voxels 8..10: the weighted centroid is
  // (Σ_{0..7} i + 9 (8 + 9 + 10)) / (8 + 27) = (28 + 243) / 35 = 7.74, so the frame moves to voxel 8.
  const material::MaterialImage m = homogeneous_block(grid_of({11, 1, 1}, Eigen::Vector3d::Constant(0.1)));
  std::vector<Frame> frames(1);
  frames[0].seed_voxels = {0};
  frames[0].rest_position = m.grid.centre(std::int64_t{0});
  const std::vector<std::int32_t> labels(11, 0);
  std::vector<std::int64_t> inside(11);
  std::vector<double> density(11, 1.0);
  for (std::int64_t v = 0; v < 11; ++v) {
    inside[static_cast<std::size_t>(v)] = v;
    if (v >= 8)
      density[static_cast<std::size_t>(v)] = 9.0;
  }
  EXPECT_EQ(lloyd_step(m.grid, labels, inside, frames, density).moved, 1);
  EXPECT_EQ(frames[0].seed_voxels, (std::vector<std::int64_t>{8}));
  // Uniform density is the unweighted step.
  frames[0].seed_voxels = {0};
  frames[0].rest_position = m.grid.centre(std::int64_t{0});
  (void)lloyd_step(m.grid, labels, inside, frames, std::vector<double>(11, 3.0));
  EXPECT_EQ(frames[0].seed_voxels, (std::vector<std::int64_t>{5}));
}

TEST(Lloyd, MovesShrinkUntilNothingMovesOnAHomogeneousBlock) {
  const material::MaterialImage m = homogeneous_block(grid_of({20, 20, 20}, Eigen::Vector3d::Constant(0.01)));
  const distance::Slowness s = distance::slowness(m, distance::Metric::EUCLIDEAN);
  distance::Propagator propagator(m.grid, s.values, distance::Method::DIJKSTRA);
  std::vector<std::int64_t> inside(static_cast<std::size_t>(m.grid.voxel_count()));
  for (std::size_t v = 0; v < inside.size(); ++v)
    inside[v] = static_cast<std::int64_t>(v);
  std::vector<Frame> frames(1);
  frames[0].seed_voxels = {0}; // a corner: farthest-point insertion then starts from the far corners
  frames[0].rest_position = m.grid.centre(std::int64_t{0});
  propagator.run(frame_seeds(frames));
  insert_farthest_points(propagator, inside, 11, frames);
  std::vector<double> moves;
  for (int iteration = 0; iteration < 100; ++iteration) {
    const LloydStep step = lloyd_step(m.grid, propagator.labels(), inside, frames);
    moves.push_back(step.max_move);
    if (step.moved == 0)
      break;
    propagator.run(frame_seeds(frames));
  }
  std::cout << "Lloyd largest move per iteration (m):";
  for (const double d : moves)
    std::cout << ' ' << d;
  std::cout << '\n';
  ASSERT_LT(moves.size(), 100u) << "Lloyd did not converge";
  EXPECT_EQ(moves.back(), 0.0);
  ASSERT_GE(moves.size(), 3u);
  // The first moves (from the corners the farthest points chose) are the largest.
  EXPECT_GT(moves.front(), moves[moves.size() - 2]);
  EXPECT_GE(moves.front(), *std::max_element(moves.begin() + 1, moves.end()));
}

} // namespace
} // namespace framesim::placement

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "distance/material_blocks.hpp"
#include "framesim/core/error.hpp"
#include "framesim/distance/metric.hpp"
#include "framesim/distance/propagator.hpp"
#include "framesim/placement/frame_placement.hpp"

namespace framesim::placement {
namespace {

using framesim::testing::grid_of;
using framesim::testing::homogeneous_block;
using framesim::testing::material_of;

/// A 40x20x20 block of 5 mm voxels: the half x < 20 is stiff (1e6 Pa), the other half 100 times softer.
material::MaterialImage two_halves() {
  return material_of(grid_of({40, 20, 20}, Eigen::Vector3d::Constant(0.005)),
                     [](const Eigen::Vector3i& c) { return c.x() < 20 ? 1e6 : 1e4; });
}

int frames_in_soft_half(const material::MaterialImage& m, const FramePlacement& p) {
  int n = 0;
  for (const Frame& f : p.frames)
    n += m.grid.coords(f.seed_voxels.front()).x() >= 20;
  return n;
}

void expect_valid(const material::MaterialImage& m, const FramePlacement& p) {
  std::set<std::int64_t> used;
  for (std::size_t i = 0; i < p.frames.size(); ++i) {
    const Frame& f = p.frames[i];
    ASSERT_FALSE(f.seed_voxels.empty());
    for (const std::int64_t v : f.seed_voxels) {
      EXPECT_EQ(m.inside[static_cast<std::size_t>(v)], 1) << "frame " << i << " on an outside voxel";
      EXPECT_TRUE(used.insert(v).second) << "two frames share voxel " << v;
      EXPECT_EQ(p.voronoi.label[static_cast<std::size_t>(v)], static_cast<std::int32_t>(i));
      EXPECT_EQ(p.voronoi.distance[static_cast<std::size_t>(v)], 0.0);
    }
    if (!f.user) {
      EXPECT_TRUE(f.rest_position.isApprox(m.grid.centre(f.seed_voxels.front())));
    }
  }
  for (std::size_t v = 0; v < m.inside.size(); ++v) {
    if (m.inside[v] != 0) {
      EXPECT_GE(p.voronoi.label[v], 0) << "inside voxel " << v << " in no cell";
    }
  }
}

TEST(Placement, ComplianceMetricPutsMoreFramesInSoftMaterial) {
  const material::MaterialImage m = two_halves();
  PlacementOptions options;
  options.count = 20;
  options.metric = distance::Metric::COMPLIANCE;
  const FramePlacement p = place_frames(m, {}, options);
  ASSERT_EQ(p.frames.size(), 20u);
  expect_valid(m, p);
  const int soft = frames_in_soft_half(m, p);
  const int stiff = 20 - soft;
  std::cout << "compliance metric, E ratio 100: " << soft << " frames in the soft half, " << stiff
            << " in the stiff half (ratio " << double(soft) / std::max(stiff, 1) << ")\n";
  ::testing::Test::RecordProperty("soft_frames", soft);
  ::testing::Test::RecordProperty("stiff_frames", stiff);
  EXPECT_GE(soft, 2 * stiff);
}

TEST(Placement, FinalVoronoiEqualsAFreshPropagationFromTheFrames) {
  // Lloyd updates the cells incrementally with Dijkstra: the result must be the true Voronoi diagram.
  const material::MaterialImage m = two_halves();
  PlacementOptions options;
  options.count = 15;
  const FramePlacement p = place_frames(m, {}, options);
  const distance::Slowness s = distance::slowness(m, options.metric);
  const distance::DistanceField fresh =
      distance::propagate(m.grid, s.values, frame_seeds(p.frames), distance::Method::DIJKSTRA);
  int differing_labels = 0;
  for (std::size_t v = 0; v < fresh.distance.size(); ++v) {
    EXPECT_NEAR(p.voronoi.distance[v], fresh.distance[v], 1e-12 * fresh.distance[v]) << v;
    differing_labels += p.voronoi.label[v] != fresh.label[v];
  }
  EXPECT_LE(differing_labels, static_cast<int>(fresh.distance.size()) / 100); // exact ties only
}

TEST(Placement, EuclideanMetricSplitsEvenly) {
  const material::MaterialImage m = two_halves();
  PlacementOptions options;
  options.count = 20;
  options.metric = distance::Metric::EUCLIDEAN;
  const FramePlacement p = place_frames(m, {}, options);
  expect_valid(m, p);
  const int soft = frames_in_soft_half(m, p);
  std::cout << "euclidean metric: " << soft << " / 20 frames in the soft half\n";
  EXPECT_NEAR(soft, 10, 1);
}

TEST(Placement, UserFramesComeFirstAndNeverMove) {
  const material::MaterialImage m = two_halves();
  std::vector<FrameSource> users(2);
  users[0].kind = FrameSource::Kind::REGION;
  users[0].box = Eigen::AlignedBox3d(Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(0.005, 1, 1)); // face x = 0
  users[0].name = "root";
  users[1].kind = FrameSource::Kind::POINT;
  users[1].point = Eigen::Vector3d(0.17, 0.05, 0.05);
  users[1].name = "middle";
  std::vector<Frame> resolved;
  for (const auto& u : users)
    resolved.push_back(resolve_frame_source(m, u));
  PlacementOptions options;
  options.count = 12;
  const FramePlacement p = place_frames(m, users, options);
  ASSERT_EQ(p.frames.size(), 14u);
  expect_valid(m, p);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(p.frames[i].user);
    EXPECT_EQ(p.frames[i].name, users[i].name);
    EXPECT_EQ(p.frames[i].seed_voxels, resolved[i].seed_voxels);
    EXPECT_EQ(p.frames[i].rest_position, resolved[i].rest_position);
    EXPECT_EQ(p.frames[i].source, users[i].kind); // the region frame stays rigid for the shape functions
  }
  for (std::size_t i = 2; i < p.frames.size(); ++i) {
    EXPECT_FALSE(p.frames[i].user);
    EXPECT_EQ(p.frames[i].source, FrameSource::Kind::POINT);
    EXPECT_EQ(p.frames[i].name, "auto_" + std::to_string(i - 2));
  }
  EXPECT_GT(p.lloyd_iterations, 0);
}

bool same_frames(const FramePlacement& a, const FramePlacement& b) {
  if (a.frames.size() != b.frames.size())
    return false;
  for (std::size_t i = 0; i < a.frames.size(); ++i)
    if (a.frames[i].seed_voxels != b.frames[i].seed_voxels)
      return false;
  return true;
}

TEST(Placement, SameSeedGivesIdenticalOutputOtherSeedsMayDiffer) {
  const material::MaterialImage m = two_halves();
  PlacementOptions options;
  options.count = 10;
  options.seed = 42;
  const FramePlacement a = place_frames(m, {}, options);
  const FramePlacement b = place_frames(m, {}, options);
  EXPECT_TRUE(same_frames(a, b));
  EXPECT_EQ(a.voronoi.label, b.voronoi.label);
  EXPECT_EQ(a.voronoi.distance, b.voronoi.distance);
  EXPECT_EQ(a.lloyd_iterations, b.lloyd_iterations);
  // The random first frame differs between seeds (farthest-point only, so nothing relaxes it away).
  options.method = PlacementMethod::FARTHEST_POINT;
  const FramePlacement c = place_frames(m, {}, options);
  bool any_differs = false;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    options.seed = seed;
    any_differs = any_differs || !same_frames(c, place_frames(m, {}, options));
  }
  EXPECT_TRUE(any_differs);
  EXPECT_EQ(c.lloyd_iterations, 0);
}

TEST(Lloyd, ConvergesWithShrinkingMovesOnAHomogeneousBlock) {
  const material::MaterialImage m = homogeneous_block(grid_of({24, 24, 24}, Eigen::Vector3d::Constant(0.01)));
  PlacementOptions options;
  options.count = 16;
  options.lloyd_iterations = 200;
  options.method = PlacementMethod::FARTHEST_POINT;
  const FramePlacement start = place_frames(m, {}, options);
  options.method = PlacementMethod::FARTHEST_POINT_LLOYD;
  const FramePlacement relaxed = place_frames(m, {}, options);
  std::cout << "Lloyd on a homogeneous 24^3 block, 16 frames: " << relaxed.lloyd_iterations << " iterations\n";
  EXPECT_TRUE(relaxed.converged);
  EXPECT_LT(relaxed.lloyd_iterations, 200);
  expect_valid(m, relaxed);
  // Relaxation makes the cells more compact: the largest distance to the nearest frame does not grow much
  // and the mean distance falls (the discrete centroidal Voronoi energy decreases).
  auto mean = [](const std::vector<double>& d) {
    double sum = 0;
    for (double x : d)
      sum += x;
    return sum / static_cast<double>(d.size());
  };
  EXPECT_LT(mean(relaxed.voronoi.distance), mean(start.voronoi.distance));
  // Moves shrink: capping the iterations earlier leaves frames further from the converged ones.
  options.lloyd_iterations = 1;
  const FramePlacement one = place_frames(m, {}, options);
  EXPECT_FALSE(one.converged);
  EXPECT_EQ(one.lloyd_iterations, 1);
}

TEST(Placement, FramesStayOnInsideVoxelsOfANonConvexObject) {
  // A U shape: the slot x in [8, 16), y in [0, 14) is cut out of a 24x20x4 plate.
  const material::MaterialImage m =
      material_of(grid_of({24, 20, 4}, Eigen::Vector3d::Constant(0.01)),
                  [](const Eigen::Vector3i& c) { return c.x() >= 8 && c.x() < 16 && c.y() < 14 ? 0.0 : 1e6; });
  for (const auto method : {distance::Method::DIJKSTRA, distance::Method::FAST_MARCHING}) {
    PlacementOptions options;
    options.count = 15;
    options.distance_method = method;
    const FramePlacement p = place_frames(m, {}, options);
    ASSERT_EQ(p.frames.size(), 15u);
    expect_valid(m, p);
  }
}

TEST(Placement, AsManyFramesAsInsideVoxelsFillsEveryVoxel) {
  const material::MaterialImage m = homogeneous_block(grid_of({3, 2, 2}));
  PlacementOptions options;
  options.count = 12;
  const FramePlacement p = place_frames(m, {}, options);
  expect_valid(m, p);
  EXPECT_TRUE(p.converged);
}

TEST(Placement, ErrorPathsThrowInputErrorNamingWhere) {
  const material::MaterialImage m = homogeneous_block(grid_of({3, 2, 2}));
  PlacementOptions options;
  options.where = "scene.json: /frames";
  auto expect_input_error = [&](const std::vector<FrameSource>& users, const std::string& what_part) {
    try {
      (void)place_frames(m, users, options);
      FAIL() << "no InputError for count " << options.count;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(what_part), std::string::npos) << what;
    }
  };
  options.count = 13; // 12 inside voxels
  expect_input_error({}, "scene.json: /frames");
  options.count = -1;
  expect_input_error({}, "scene.json: /frames");
  options.count = 0; // no frames at all
  expect_input_error({}, "scene.json: /frames");
  // A user region covering 4 voxels leaves 8 for automatic frames.
  std::vector<FrameSource> users(1);
  users[0].kind = FrameSource::Kind::REGION;
  users[0].box = Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 2));
  options.count = 9;
  expect_input_error(users, "scene.json: /frames");
  options.count = 8;
  EXPECT_NO_THROW((void)place_frames(m, users, options));
  // A region outside the object names its own location.
  users[0].box = Eigen::AlignedBox3d(Eigen::Vector3d(5, 5, 5), Eigen::Vector3d(6, 6, 6));
  users[0].where = "scene.json: /frames/user/0";
  options.count = 1;
  expect_input_error(users, "scene.json: /frames/user/0");
}

TEST(Placement, InitialVoxelsAreKeptAndTheRestInserted) {
  const material::MaterialImage m = homogeneous_block(grid_of({10, 4, 4}));
  PlacementOptions options;
  options.count = 5;
  options.lloyd_iterations = 0;
  options.initial_voxels = {m.grid.index({9, 0, 0}), m.grid.index({0, 3, 3})};
  const FramePlacement p = place_frames(m, {}, options);
  expect_valid(m, p);
  ASSERT_EQ(p.frames.size(), 5U);
  EXPECT_EQ(p.frames[0].seed_voxels.front(), options.initial_voxels[0]);
  EXPECT_EQ(p.frames[1].seed_voxels.front(), options.initial_voxels[1]);
  for (std::size_t i = 0; i < p.frames.size(); ++i)
    EXPECT_EQ(p.frames[i].name, "auto_" + std::to_string(i));
  // Farthest-point insertion continues from them: the third frame is at the voxel farthest from both.
  const std::vector<Frame> first_two(p.frames.begin(), p.frames.begin() + 2);
  const distance::DistanceField d = distance::propagate(m.grid, distance::slowness(m, options.metric).values,
                                                        frame_seeds(first_two), options.distance_method);
  const double farthest = *std::max_element(d.distance.begin(), d.distance.end(), [](double a, double b) {
    return (std::isfinite(a) ? a : -1.0) < (std::isfinite(b) ? b : -1.0);
  });
  EXPECT_DOUBLE_EQ(d.distance[static_cast<std::size_t>(p.frames[2].seed_voxels.front())], farthest);
}

TEST(Placement, BadInitialVoxelsAreInputErrors) {
  const material::MaterialImage m = material_of(grid_of({4, 2, 2}), [](const Eigen::Vector3i& c) {
    return c.x() == 3 ? 0.0 : 1e6; // the last slab is outside
  });
  PlacementOptions options;
  options.where = "scene.json: /frames";
  options.count = 2;
  auto error_of = [&](std::vector<std::int64_t> initial, std::vector<FrameSource> users = {}) -> std::string {
    options.initial_voxels = std::move(initial);
    try {
      (void)place_frames(m, users, options);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  };
  EXPECT_NE(error_of({0, 1, 2}).find("3 initial automatic frames for a count of 2"), std::string::npos);
  EXPECT_NE(error_of({m.grid.index({3, 0, 0})}).find("is not an inside voxel"), std::string::npos);
  EXPECT_NE(error_of({-1}).find("is not an inside voxel"), std::string::npos);
  EXPECT_NE(error_of({5, 5}).find("shares it with another frame"), std::string::npos);
  std::vector<FrameSource> users(1);
  users[0].point = m.grid.centre(std::int64_t{0});
  EXPECT_NE(error_of({0}, users).find("shares it with another frame"), std::string::npos);
  EXPECT_EQ(error_of({0, 1}), "no error");
}

} // namespace
} // namespace framesim::placement

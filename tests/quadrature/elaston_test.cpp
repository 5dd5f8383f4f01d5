// ELASTON mode: greedy bisection of the least linear regions up to a target count.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include "framesim/quadrature/build_samples.hpp"
#include "framesim/quadrature/region_bisector.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "quadrature/sample_checks.hpp"
#include "shape_functions/shape_test_scenes.hpp"

namespace framesim {
namespace {

using quadrature::SampleMode;

struct Scene {
  testing::RandomScene scene;
  shape_functions::ShapeFunctions sf;
};

Scene scene(std::uint64_t seed) {
  Scene s;
  s.scene = testing::random_scene(seed);
  shape_functions::ShapeFunctionOptions o;
  o.hessians = true;
  s.sf = shape_functions::build_shape_functions(s.scene.material, s.scene.frames, o);
  return s;
}

quadrature::Samples elastons(const Scene& s, int target, bool geodesic = true) {
  quadrature::SampleOptions o;
  o.mode = SampleMode::ELASTON;
  o.target_count = target;
  o.geodesic_split = geodesic;
  return quadrature::build_samples(s.scene.material, s.sf, o);
}

TEST(ElastonSplit, CountReachesTheTargetAndMaxErrorNeverGrows) {
  const Scene s = scene(3);
  const int regions = elastons(s, 0).region_count;
  ASSERT_GT(regions, 3);
  double previous_max = std::numeric_limits<double>::infinity();
  for (int target : {0, regions / 2, regions, regions + 1, regions + 7, regions + 40, regions + 150, regions + 400}) {
    const quadrature::Samples e = elastons(s, target);
    SCOPED_TRACE(::testing::Message() << "target " << target);
    EXPECT_EQ(e.region_count, regions);
    // Regions are never merged: below the REGION count the REGION partition is returned.
    EXPECT_EQ(static_cast<int>(e.size()), std::max(target, regions));
    EXPECT_LE(e.max_fit_error(), previous_max);
    previous_max = e.max_fit_error();
    testing::expect_partition(s.scene.material, e);
    testing::expect_exact_moments(s.scene.material, e);
    testing::expect_partition_of_unity(e);
  }
}

TEST(ElastonSplit, IsDeterministic) {
  const Scene s = scene(2);
  const int target = elastons(s, 0).region_count + 50;
  for (bool geodesic : {true, false}) {
    const quadrature::Samples a = elastons(s, target, geodesic);
    const quadrature::Samples b = elastons(s, target, geodesic);
    ASSERT_EQ(a.size(), b.size());
    EXPECT_EQ(a.voxel_sample, b.voxel_sample);
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a.samples[i].position, b.samples[i].position);
      EXPECT_EQ(a.samples[i].fit_error, b.samples[i].fit_error);
      EXPECT_EQ(a.samples[i].influences.size(), b.samples[i].influences.size());
    }
  }
}

TEST(ElastonSplit, HugeTargetStopsWhenNothingCanBeSplit) {
  const Scene s = scene(1);
  quadrature::SampleOptions o;
  o.mode = SampleMode::ELASTON;
  o.target_count = 1 << 30;
  const quadrature::Samples e = quadrature::build_samples(s.scene.material, s.sf, o);
  EXPECT_LE(static_cast<std::int64_t>(e.size()), s.scene.material.inside_count());
  for (const quadrature::Sample& x : e.samples)
    EXPECT_TRUE(x.voxel_count == 1 || x.fit_error <= o.linear_tolerance * x.volume)
        << x.voxel_count << " voxels, error " << x.fit_error;
  testing::expect_partition(s.scene.material, e);
  testing::expect_exact_moments(s.scene.material, e);
  testing::expect_partition_of_unity(e);
}

TEST(ElastonSplit, AffineWeightsAreNeverSplit) {
  // Euclidean weights on a bar with end frames are affine in x: every region is exact, elastons = regions.
  const auto m = testing::bar(
      30, 2, 2, 0.01, [](int) { return 1e6; }, [](int) { return 0; });
  const std::vector<placement::Frame> frames = {testing::column_frame(m, 0), testing::column_frame(m, 29)};
  shape_functions::ShapeFunctionOptions sfo;
  sfo.metric = distance::Metric::EUCLIDEAN;
  const auto sf = shape_functions::build_shape_functions(m, frames, sfo);
  quadrature::SampleOptions o;
  o.mode = SampleMode::ELASTON;
  o.target_count = 20;
  const quadrature::Samples e = quadrature::build_samples(m, sf, o);
  EXPECT_EQ(e.size(), 3u);
  EXPECT_EQ(e.splits, 0);
}

TEST(ElastonSplit, KinkedWeightsOnABarSplitIntoIntervals) {
  // Voronoi weights of three frames on a bar bend where a support ends: splitting lowers the worst error, and in
  // 1D every half is an interval.
  const auto m = testing::bar(
      40, 1, 1, 0.01, [](int) { return 1e6; }, [](int) { return 0; });
  const std::vector<placement::Frame> frames = {testing::column_frame(m, 0), testing::column_frame(m, 13),
                                                testing::column_frame(m, 39)};
  const auto sf = shape_functions::build_shape_functions(m, frames, {});
  quadrature::SampleOptions o;
  o.mode = SampleMode::ELASTON;
  o.target_count = 0;
  const quadrature::Samples r = quadrature::build_samples(m, sf, o);
  o.target_count = static_cast<int>(r.size()) + 6;
  const quadrature::Samples e = quadrature::build_samples(m, sf, o);
  EXPECT_LE(e.max_fit_error(), r.max_fit_error());
  testing::expect_partition(m, e);
  testing::expect_exact_moments(m, e);
  testing::expect_partition_of_unity(e);
  // 1D regions split into contiguous intervals.
  for (std::int32_t i = 0; i < static_cast<std::int32_t>(e.size()); ++i) {
    const std::vector<std::int64_t> voxels = e.voxels_of(i);
    EXPECT_EQ(voxels.back() - voxels.front() + 1, static_cast<std::int64_t>(voxels.size())) << "sample " << i;
  }
}

TEST(RegionBisector, HalvesPartitionTheRegion) {
  geometry::VoxelGrid grid;
  grid.dims = {8, 6, 5};
  grid.spacing = Eigen::Vector3d::Constant(0.01);
  std::vector<std::int64_t> region;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v)
    if (grid.coords(v).z() >= 1 && grid.coords(v).x() >= 2)
      region.push_back(v);
  for (bool geodesic : {true, false}) {
    quadrature::RegionBisector bisector(grid, geodesic);
    for (int iterations : {0, 1, 10}) {
      quadrature::Bisection b = bisector.split(region, iterations);
      EXPECT_FALSE(b.first.empty());
      EXPECT_FALSE(b.second.empty());
      std::vector<std::int64_t> all = b.first;
      all.insert(all.end(), b.second.begin(), b.second.end());
      std::sort(all.begin(), all.end());
      EXPECT_EQ(all, region);
      EXPECT_LE(b.lloyd_iterations, iterations);
      if (iterations == 10) { // after Lloyd, balanced enough for a box: neither half below a third
        EXPECT_GT(b.first.size(), region.size() / 3);
        EXPECT_GT(b.second.size(), region.size() / 3);
      }
    }
    const std::int64_t two[] = {3, 4};
    const quadrature::Bisection pair = bisector.split(two, 5);
    ASSERT_EQ(pair.first.size(), 1u);
    ASSERT_EQ(pair.second.size(), 1u);
    EXPECT_NE(pair.first[0], pair.second[0]);
  }
}

TEST(RegionBisector, GeodesicHalvesOfAUShapeFollowTheShape) {
  // A U: two prongs joined at the bottom. Euclidean halves may cut across the gap; geodesic halves are
  // connected through the region and each half is 26-connected.
  geometry::VoxelGrid grid;
  grid.dims = {9, 12, 1};
  grid.spacing = Eigen::Vector3d::Constant(0.01);
  std::vector<std::int64_t> region;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const Eigen::Vector3i ijk = grid.coords(v);
    if (!(ijk.y() >= 3 && ijk.x() >= 3 && ijk.x() <= 5))
      region.push_back(v);
  }
  quadrature::RegionBisector bisector(grid, true);
  const quadrature::Bisection b = bisector.split(region, 10);
  for (const std::vector<std::int64_t>* half : {&b.first, &b.second}) {
    // Flood fill from the first voxel within the half reaches all of it.
    std::vector<std::int64_t> stack = {half->front()}, seen = {half->front()};
    while (!stack.empty()) {
      const Eigen::Vector3i ijk = grid.coords(stack.back());
      stack.pop_back();
      for (std::int64_t u : *half) {
        const Eigen::Vector3i d = grid.coords(u) - ijk;
        if (d.cwiseAbs().maxCoeff() == 1 && std::find(seen.begin(), seen.end(), u) == seen.end()) {
          seen.push_back(u);
          stack.push_back(u);
        }
      }
    }
    EXPECT_EQ(seen.size(), half->size());
  }
}

} // namespace
} // namespace framesim

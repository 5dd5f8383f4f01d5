// Partition-of-unity invariants of every shape-function kind on random heterogeneous objects.
#include <gtest/gtest.h>

#include <cmath>

#include "framesim/core/error.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "shape_functions/shape_test_scenes.hpp"

namespace framesim {
namespace {

struct InvariantCase {
  shape_functions::ShapeFunctionKind kind;
  distance::Metric metric;
  int influences;
  bool hessians;
  distance::Method method = distance::Method::DIJKSTRA;
  bool regions = false; ///< grow each frame into a small REGION source (rigid voxels)
};

/// Turns every frame of `scene` into a REGION source: its voxel plus the inside face neighbours that no frame
/// has claimed yet (so no voxel seeds two frames).
void grow_region_frames(testing::RandomScene& scene) {
  const geometry::VoxelGrid& grid = scene.material.grid;
  std::vector<std::uint8_t> claimed(static_cast<std::size_t>(grid.voxel_count()), 0);
  for (const placement::Frame& f : scene.frames)
    for (const std::int64_t v : f.seed_voxels)
      claimed[static_cast<std::size_t>(v)] = 1;
  for (placement::Frame& f : scene.frames) {
    f.source = placement::FrameSource::Kind::REGION;
    const Eigen::Vector3i c = grid.coords(f.seed_voxels.front());
    for (int a = 0; a < 3; ++a)
      for (const int step : {-1, 1}) {
        Eigen::Vector3i u = c;
        u[a] += step;
        if (!grid.contains(u))
          continue;
        const std::int64_t w = grid.index(u);
        if (scene.material.inside[static_cast<std::size_t>(w)] && !claimed[static_cast<std::size_t>(w)]) {
          claimed[static_cast<std::size_t>(w)] = 1;
          f.seed_voxels.push_back(w);
        }
      }
  }
}

class ShapeFunctionInvariants : public ::testing::TestWithParam<std::tuple<InvariantCase, std::uint64_t>> {};

TEST_P(ShapeFunctionInvariants, PartitionOfUnityPositivityAndInterpolation) {
  const auto [c, seed] = GetParam();
  SCOPED_TRACE(::testing::Message() << "seed " << seed << " kind " << shape_functions::to_string(c.kind));
  testing::RandomScene scene = testing::random_scene(seed);
  if (c.regions)
    grow_region_frames(scene);
  shape_functions::ShapeFunctionOptions options;
  options.kind = c.kind;
  options.metric = c.metric;
  options.influences = c.influences;
  options.hessians = c.hessians;
  options.distance_method = c.method;
  distance::DistanceField cells;
  const shape_functions::ShapeFunctions sf =
      shape_functions::build_shape_functions(scene.material, scene.frames, options, &cells);
  const auto& m = scene.material;
  double max_gradient = 0.0;
  for (std::size_t g = 0; g < sf.gradients.size(); ++g)
    max_gradient = std::max(max_gradient, sf.gradients[g].norm());
  ASSERT_GT(max_gradient, 0.0);

  for (std::int64_t v = 0; v < m.grid.voxel_count(); ++v) {
    const int count = sf.count(v);
    if (!m.inside[static_cast<std::size_t>(v)]) {
      EXPECT_EQ(count, 0);
      continue;
    }
    ASSERT_GE(count, 1) << "voxel " << v;
    ASSERT_LE(count, c.influences);
    double sum = 0.0;
    Eigen::Vector3d gsum = Eigen::Vector3d::Zero();
    Eigen::Matrix3d hsum = Eigen::Matrix3d::Zero();
    for (int s = 0; s < count; ++s) {
      const std::size_t i = sf.slot(v, s);
      EXPECT_GE(sf.weights[i], 0.0);
      EXPECT_LE(sf.weights[i], 1.0 + 1e-12);
      EXPECT_TRUE(std::isfinite(sf.weights[i]));
      if (s > 0) {
        EXPECT_GE(sf.weights[sf.slot(v, s - 1)], sf.weights[i]) << "slots sorted by decreasing weight";
      }
      sum += sf.weights[i];
      gsum += sf.gradients[i];
      if (c.hessians)
        hsum += sf.hessians[i];
      for (int t = 0; t < s; ++t) {
        EXPECT_NE(sf.frames[sf.slot(v, t)], sf.frames[i]) << "frame listed twice";
      }
    }
    EXPECT_NEAR(sum, 1.0, 1e-12) << "voxel " << v;
    EXPECT_LT(gsum.norm(), 1e-9 * max_gradient) << "voxel " << v;
    if (c.hessians) {
      EXPECT_LT(hsum.norm(), 1e-6 * max_gradient / m.grid.spacing.minCoeff()) << "voxel " << v;
    }
  }

  // Interpolation: w = 1 at each frame's own voxel; a rigid region's voxels have a constant weight, ∇w = 0.
  for (std::size_t i = 0; i < scene.frames.size(); ++i) {
    for (std::int64_t v : scene.frames[i].seed_voxels) {
      EXPECT_NEAR(sf.weight_of(v, static_cast<std::int32_t>(i)), 1.0, 1e-12) << "frame " << i;
      if (c.regions && shape_functions::voxel_sampled(c.kind)) {
        ASSERT_EQ(sf.count(v), 1) << "frame " << i;
        EXPECT_EQ(sf.gradients[sf.slot(v, 0)], Eigen::Vector3d::Zero()) << "frame " << i;
      }
    }
  }

  // Each inside voxel belongs to one Voronoi cell.
  for (std::int64_t v = 0; v < m.grid.voxel_count(); ++v) {
    if (m.inside[static_cast<std::size_t>(v)]) {
      EXPECT_GE(cells.label[static_cast<std::size_t>(v)], 0);
    }
  }
}

const InvariantCase CASES[] = {
    {shape_functions::ShapeFunctionKind::VORONOI, distance::Metric::COMPLIANCE, 4, false},
    {shape_functions::ShapeFunctionKind::VORONOI, distance::Metric::EUCLIDEAN, 3, true},
    {shape_functions::ShapeFunctionKind::VORONOI, distance::Metric::COMPLIANCE, 2, true},
    {shape_functions::ShapeFunctionKind::VORONOI, distance::Metric::COMPLIANCE, 4, true,
     distance::Method::FAST_MARCHING},
    {shape_functions::ShapeFunctionKind::SHEPARD, distance::Metric::EUCLIDEAN, 4, true},
    {shape_functions::ShapeFunctionKind::HAT, distance::Metric::EUCLIDEAN, 4, true},
    {shape_functions::ShapeFunctionKind::VORONOI, distance::Metric::COMPLIANCE, 4, true, distance::Method::DIJKSTRA,
     true},
    {shape_functions::ShapeFunctionKind::VORONOI, distance::Metric::EUCLIDEAN, 3, false,
     distance::Method::FAST_MARCHING, true},
    {shape_functions::ShapeFunctionKind::HARMONIC, distance::Metric::COMPLIANCE, 4, true},
    {shape_functions::ShapeFunctionKind::HARMONIC, distance::Metric::COMPLIANCE, 3, true, distance::Method::DIJKSTRA,
     true},
};

INSTANTIATE_TEST_SUITE_P(RandomScenes, ShapeFunctionInvariants,
                         ::testing::Combine(::testing::ValuesIn(CASES), ::testing::Values(1u, 2u, 3u)));

TEST(VoronoiBorder, OwnWeightIsAboutHalfOnTheCellBorderAndOneAtTheFrame) {
  // Two frames in a homogeneous block: the raw weights sum to one, so the normalised weights are the raw ones.
  auto m = testing::bar(
      30, 8, 6, 0.01, [](int) { return 1e5; }, [](int) { return 0; });
  const std::vector<placement::Frame> frames{testing::voxel_frame(m, m.grid.index({5, 4, 3})),
                                             testing::voxel_frame(m, m.grid.index({24, 4, 3}))};
  distance::DistanceField cells;
  const shape_functions::ShapeFunctions sf = shape_functions::build_shape_functions(m, frames, {}, &cells);
  double worst = 0.0;
  int border = 0;
  for (std::int64_t v = 0; v < m.grid.voxel_count(); ++v) {
    const Eigen::Vector3i ijk = m.grid.coords(v);
    const std::int32_t own = cells.label[static_cast<std::size_t>(v)];
    bool on_border = false;
    for (int a = 0; a < 3; ++a)
      for (int step : {-1, 1}) {
        Eigen::Vector3i u = ijk;
        u[a] += step;
        if (m.grid.contains(u) && cells.label[static_cast<std::size_t>(m.grid.index(u))] != own)
          on_border = true;
      }
    const double w = sf.weight_of(v, own);
    EXPECT_GE(w, 0.5 - 1e-12) << "a frame's weight is at least 1/2 in its own cell";
    if (on_border) {
      ++border;
      worst = std::max(worst, std::abs(w - 0.5));
    }
  }
  ASSERT_GT(border, 0);
  // Within the half-voxel step of the weight across the border (slope ≈ 1/(2·cell radius)).
  EXPECT_LT(worst, 0.06) << border << " border voxels";
}

TEST(ShapeFunctionErrors, RejectBadOptionsAndFramelessParts) {
  auto m = testing::bar(
      10, 2, 2, 0.01, [](int) { return 1e5; }, [](int) { return 0; });
  const std::vector<placement::Frame> frames{testing::column_frame(m, 0)};
  shape_functions::ShapeFunctionOptions bad;
  bad.influences = 0;
  EXPECT_THROW(shape_functions::build_shape_functions(m, frames, bad), InputError);
  bad = {};
  bad.shepard_power = -1.0;
  EXPECT_THROW(shape_functions::build_shape_functions(m, frames, bad), InputError);
  EXPECT_THROW(shape_functions::build_shape_functions(m, std::vector<placement::Frame>{}, {}), InputError);

  // Cut the bar in two: the right part has no frame.
  for (std::int64_t v = 0; v < m.grid.voxel_count(); ++v)
    if (m.grid.coords(v).x() == 5) {
      m.inside[static_cast<std::size_t>(v)] = 0;
      m.youngs_modulus[static_cast<std::size_t>(v)] = 0.0;
      m.label[static_cast<std::size_t>(v)] = -1;
    }
  try {
    shape_functions::build_shape_functions(m, frames, {});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not connected to any frame"), std::string::npos) << e.what();
  }
}

} // namespace
} // namespace framesim

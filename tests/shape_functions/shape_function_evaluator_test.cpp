// Shape functions evaluated at arbitrary points: agreement with voxel values, continuity, outside behaviour.
#include <gtest/gtest.h>

#include <random>

#include "framesim/shape_functions/build_shape_functions.hpp"
#include "framesim/shape_functions/shape_function_evaluator.hpp"
#include "shape_functions/shape_test_scenes.hpp"

namespace framesim {
namespace {

double weight_of(const std::vector<shape_functions::Influence>& list, std::int32_t frame) {
  for (const auto& f : list)
    if (f.frame == frame)
      return f.weight;
  return 0.0;
}

TEST(ShapeFunctionEvaluator, MatchesVoxelValuesAtCentresAndSumsToOneEverywhere) {
  const testing::RandomScene scene = testing::random_scene(5);
  const shape_functions::ShapeFunctions sf = shape_functions::build_shape_functions(scene.material, scene.frames, {});
  const shape_functions::ShapeFunctionEvaluator evaluator(sf, scene.material);
  const auto& grid = scene.material.grid;
  for (std::int64_t v = 0; v < grid.voxel_count(); v += 7) {
    if (!scene.material.inside[static_cast<std::size_t>(v)])
      continue;
    const auto p = evaluator.evaluate(grid.centre(v));
    EXPECT_EQ(p.location, shape_functions::PointLocation::INSIDE);
    for (const auto& f : sf.at(v)) {
      EXPECT_NEAR(weight_of(p.influences, f.frame), f.weight, 1e-12);
    }
  }
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-0.1, 1.1); // includes points just outside the grid
  for (int trial = 0; trial < 500; ++trial) {
    const Eigen::Vector3d x =
        grid.origin + Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).cwiseProduct(grid.upper() - grid.origin);
    const auto p = evaluator.evaluate(x);
    ASSERT_FALSE(p.influences.empty());
    ASSERT_LE(static_cast<int>(p.influences.size()), sf.influences);
    double sum = 0.0;
    Eigen::Vector3d gsum = Eigen::Vector3d::Zero();
    for (const auto& f : p.influences) {
      EXPECT_GE(f.weight, 0.0);
      sum += f.weight;
      gsum += f.gradient;
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    EXPECT_LT(gsum.norm(), 1e-8);
  }
}

TEST(ShapeFunctionEvaluator, ContinuousAlongAPathThroughVoxels) {
  auto m = testing::bar(
      30, 6, 5, 0.01, [](int i) { return i < 15 ? 1e4 : 1e6; }, [](int i) { return i < 15 ? 0 : 1; });
  const std::vector<placement::Frame> frames{testing::voxel_frame(m, m.grid.index({2, 3, 2})),
                                             testing::voxel_frame(m, m.grid.index({14, 1, 1})),
                                             testing::voxel_frame(m, m.grid.index({27, 4, 3}))};
  const shape_functions::ShapeFunctions sf = shape_functions::build_shape_functions(m, frames, {});
  const shape_functions::ShapeFunctionEvaluator evaluator(sf, m);
  const Eigen::Vector3d a(0.006, 0.013, 0.011), b(0.294, 0.047, 0.038);
  std::vector<shape_functions::Influence> previous = evaluator.evaluate(a).influences;
  const int steps = 6000;
  for (int s = 1; s <= steps; ++s) {
    const Eigen::Vector3d x = a + (b - a) * (double(s) / steps);
    const auto now = evaluator.evaluate(x).influences;
    for (std::int32_t f = 0; f < 3; ++f)
      EXPECT_NEAR(weight_of(now, f), weight_of(previous, f), 5e-3) << "jump at " << x.transpose();
    previous = now;
  }
}

TEST(ShapeFunctionEvaluator, OutsideBehaviour) {
  auto m = testing::bar(
      12, 4, 4, 0.01, [](int) { return 1e5; }, [](int) { return 0; });
  // Pad: make the outer shell of voxels outside, so there is room just outside the object inside the grid.
  for (std::int64_t v = 0; v < m.grid.voxel_count(); ++v) {
    const Eigen::Vector3i ijk = m.grid.coords(v);
    if (ijk.y() == 0 || ijk.y() == 3 || ijk.z() == 0 || ijk.z() == 3) {
      m.inside[static_cast<std::size_t>(v)] = 0;
      m.label[static_cast<std::size_t>(v)] = -1;
      m.youngs_modulus[static_cast<std::size_t>(v)] = 0.0;
    }
  }
  const std::vector<placement::Frame> frames{testing::voxel_frame(m, m.grid.index({0, 1, 1})),
                                             testing::voxel_frame(m, m.grid.index({11, 2, 2}))};
  const shape_functions::ShapeFunctions sf = shape_functions::build_shape_functions(m, frames, {});
  const shape_functions::ShapeFunctionEvaluator evaluator(sf, m);
  // Just outside the object's surface (in an outside voxel, half a voxel from inside centres).
  const auto near = evaluator.evaluate(Eigen::Vector3d(0.055, 0.008, 0.02));
  EXPECT_EQ(near.location, shape_functions::PointLocation::NEAR_SURFACE);
  // Far outside the grid: weights of the nearest inside voxel, no derivatives.
  const auto far = evaluator.evaluate(Eigen::Vector3d(0.115, 2.0, 0.02));
  EXPECT_EQ(far.location, shape_functions::PointLocation::FAR_OUTSIDE);
  ASSERT_GE(far.nearest_inside_voxel, 0);
  EXPECT_TRUE(m.inside[static_cast<std::size_t>(far.nearest_inside_voxel)]);
  EXPECT_EQ(m.grid.coords(far.nearest_inside_voxel).x(), 11);
  for (const auto& f : far.influences) {
    EXPECT_EQ(f.gradient.norm(), 0.0);
    EXPECT_NEAR(f.weight, sf.weight_of(far.nearest_inside_voxel, f.frame), 1e-15);
  }
}

} // namespace
} // namespace framesim

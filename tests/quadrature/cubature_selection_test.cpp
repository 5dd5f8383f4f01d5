// quadrature::cubature_samples: which voxel samples take the moment cubature (frames dense relative to voxels).
#include <gtest/gtest.h>

#include <vector>

#include "framesim/quadrature/build_samples.hpp"
#include "framesim/quadrature/cubature_selection.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "shape_functions/shape_test_scenes.hpp"

namespace framesim {
namespace {

TEST(CubatureSelection, DenseFramesTakeTheCubatureSparseFramesOnePoint) {
  // A 40 × 4 × 4 bar: one frame alone in the left half (a cell of ~240 voxels), six frames crowded in the right
  // part, 3 columns apart (cells of ~48 voxels).
  const material::MaterialImage m = testing::bar(
      40, 4, 4, 0.01, [](int) { return 1e6; }, [](int) { return 0; });
  std::vector<placement::Frame> frames = {testing::voxel_frame(m, m.grid.index(Eigen::Vector3i(5, 2, 2)))};
  for (const int i : {24, 27, 30, 33, 36, 39})
    frames.push_back(testing::voxel_frame(m, m.grid.index(Eigen::Vector3i(i, 2, 2))));
  const shape_functions::ShapeFunctions sf = shape_functions::build_shape_functions(m, frames, {});
  quadrature::SampleOptions voxel;
  voxel.mode = quadrature::SampleMode::VOXEL;
  const quadrature::Samples samples = quadrature::build_samples(m, sf, voxel);
  const std::vector<std::uint8_t> flags = quadrature::cubature_samples(samples.samples, sf, 64);
  ASSERT_EQ(flags.size(), samples.size());
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const int i = m.grid.coords(samples.samples[s].voxel).x();
    if (i < 10) {
      EXPECT_EQ(flags[s], 0) << "column " << i; // frame 0's cell: one point
    }
    if (i >= 26) {
      EXPECT_EQ(flags[s], 1) << "column " << i; // the crowded frames: cubature
    }
  }
  // Everything takes one point above a threshold no cell reaches... and the cubature below one every cell reaches.
  for (const std::uint8_t f : quadrature::cubature_samples(samples.samples, sf, 1))
    EXPECT_EQ(f, 0);
  for (const std::uint8_t f : quadrature::cubature_samples(samples.samples, sf, 100000))
    EXPECT_EQ(f, 1);
}

TEST(CubatureSelection, RegionSamplesAlwaysTakeTheCubature) {
  const material::MaterialImage m = testing::bar(
      20, 3, 3, 0.01, [](int) { return 1e6; }, [](int) { return 0; });
  const std::vector<placement::Frame> frames = {testing::voxel_frame(m, m.grid.index(Eigen::Vector3i(2, 1, 1))),
                                                testing::voxel_frame(m, m.grid.index(Eigen::Vector3i(17, 1, 1)))};
  const shape_functions::ShapeFunctions sf = shape_functions::build_shape_functions(m, frames, {});
  quadrature::SampleOptions region;
  region.mode = quadrature::SampleMode::REGION;
  const quadrature::Samples samples = quadrature::build_samples(m, sf, region);
  const std::vector<std::uint8_t> flags = quadrature::cubature_samples(samples.samples, sf, 1);
  for (std::size_t s = 0; s < samples.size(); ++s)
    EXPECT_EQ(flags[s], samples.samples[s].voxel_count == 1 ? 0 : 1) << "sample " << s;
}

} // namespace
} // namespace framesim

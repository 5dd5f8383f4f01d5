// REGION and ELASTON samples on random heterogeneous objects: an exact partition of the voxels, exact volume
// and moments, one material per sample and the partition of unity of the fitted weights.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "framesim/core/error.hpp"
#include "framesim/quadrature/build_samples.hpp"
#include "framesim/quadrature/region_sample.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "quadrature/sample_checks.hpp"
#include "shape_functions/shape_test_scenes.hpp"

namespace framesim {
namespace {

using quadrature::SampleMode;

// (mode, scene seed, fit order, split_disconnected)
class SampleInvariants : public ::testing::TestWithParam<std::tuple<SampleMode, int, int, bool>> {};

TEST_P(SampleInvariants, PartitionMomentsMaterialAndPartitionOfUnity) {
  const auto [mode, seed, order, connected] = GetParam();
  SCOPED_TRACE(::testing::Message() << "seed " << seed);
  const testing::RandomScene scene = testing::random_scene(static_cast<std::uint64_t>(seed));
  shape_functions::ShapeFunctionOptions sfo;
  sfo.hessians = true;
  const auto sf = shape_functions::build_shape_functions(scene.material, scene.frames, sfo);
  quadrature::SampleOptions o;
  o.mode = mode;
  o.fit_order = order;
  o.split_disconnected = connected;
  o.target_count = 0;
  if (mode == SampleMode::ELASTON) {
    quadrature::SampleOptions region = o;
    region.mode = SampleMode::REGION;
    o.target_count = static_cast<int>(quadrature::build_samples(scene.material, sf, region).size()) + 60;
  }
  const quadrature::Samples samples = quadrature::build_samples(scene.material, sf, o);
  EXPECT_EQ(samples.mode, mode);
  EXPECT_GT(samples.size(), 1u);
  if (mode == SampleMode::ELASTON) {
    EXPECT_EQ(static_cast<int>(samples.size()), o.target_count);
    EXPECT_EQ(samples.splits, o.target_count - samples.region_count);
  }
  testing::expect_partition(scene.material, samples);
  testing::expect_exact_moments(scene.material, samples);
  testing::expect_partition_of_unity(samples);
  int quadratic = 0;
  for (const quadrature::Sample& s : samples.samples) {
    EXPECT_LE(s.fit_order, order);
    quadratic += s.fit_order == 2;
    EXPECT_GE(s.fit_error, 0.0);
    EXPECT_GT(s.youngs_modulus, 0.0);
  }
  if (order == 2) {
    EXPECT_GT(quadratic, 0) << "no region was fitted with a quadratic";
  }
}

INSTANTIATE_TEST_SUITE_P(Sample, SampleInvariants,
                         ::testing::Combine(::testing::Values(SampleMode::REGION, SampleMode::ELASTON),
                                            ::testing::Values(1, 2, 3), ::testing::Values(1, 2),
                                            ::testing::Values(true, false)));

TEST(SampleInvariants, DisconnectedGroupsSplitIntoComponents) {
  // Two disjoint bars (columns 0-2 and 6-9 of a 10-voxel line) with the same two frames and linear weights:
  // one influence set and label, two components.
  geometry::VoxelGrid grid;
  grid.dims = {10, 1, 1};
  grid.spacing = Eigen::Vector3d::Constant(0.01);
  auto m = material::MaterialImage::empty(grid);
  auto sf = shape_functions::allocate_shape_functions(grid, shape_functions::ShapeFunctionKind::VORONOI, 2, false,
                                                      {grid.centre(std::int64_t{0}), grid.centre(std::int64_t{9})});
  for (std::int64_t v = 0; v < 10; ++v) {
    if (v >= 3 && v <= 5)
      continue;
    const auto u = static_cast<std::size_t>(v);
    m.inside[u] = 1;
    m.youngs_modulus[u] = 1e5;
    m.poisson_ratio[u] = 0.3;
    m.density[u] = 1000;
    m.label[u] = 0;
    const double w1 = (static_cast<double>(v) + 0.5) / 10.0;
    sf.frames[sf.slot(v, 0)] = 0;
    sf.frames[sf.slot(v, 1)] = 1;
    sf.weights[sf.slot(v, 0)] = 1.0 - w1;
    sf.weights[sf.slot(v, 1)] = w1;
    sf.gradients[sf.slot(v, 0)] = Eigen::Vector3d(-10.0, 0, 0);
    sf.gradients[sf.slot(v, 1)] = Eigen::Vector3d(10.0, 0, 0);
  }
  quadrature::SampleOptions o;
  o.mode = SampleMode::REGION;
  const quadrature::Samples split = quadrature::build_samples(m, sf, o);
  ASSERT_EQ(split.size(), 2u);
  EXPECT_EQ(split.samples[0].voxel_count, 3);
  EXPECT_EQ(split.samples[1].voxel_count, 4);
  o.split_disconnected = false;
  const quadrature::Samples joined = quadrature::build_samples(m, sf, o);
  ASSERT_EQ(joined.size(), 1u);
  // The centroid of the joined pieces lies in the gap, outside the object: the affine fit is still exact there,
  // and the representative voxel is the nearest voxel of the region.
  const quadrature::Sample& s = joined.samples[0];
  EXPECT_FALSE(m.inside[static_cast<std::size_t>(*grid.find_voxel(s.position))]);
  EXPECT_EQ(s.voxel, 6);
  const auto w1 = std::find_if(s.influences.begin(), s.influences.end(), [](auto& f) { return f.frame == 1; });
  ASSERT_NE(w1, s.influences.end());
  EXPECT_NEAR(w1->weight, s.position.x() / 0.1, 1e-12);
  EXPECT_NEAR(w1->gradient.x(), 10.0, 1e-10);
  EXPECT_NEAR(s.fit_error, 0.0, 1e-25);
  for (const quadrature::Samples* p : {&split, &joined}) {
    testing::expect_partition(m, *p);
    testing::expect_exact_moments(m, *p);
    testing::expect_partition_of_unity(*p);
  }
}

TEST(RegionSample, GradedModulusIsVolumeAveragedWithExactStiffnessMoments) {
  // One label whose E grows linearly along x (a graded field): the region sample stores the mean E, and its
  // E-weighted moments carry the gradient of E exactly: ∫E (x − x_s) dV = Σ E_i (x_i − x_s) V.
  const auto m = testing::bar(
      12, 2, 1, 0.01, [](int i) { return 1e5 * (1.0 + i); }, [](int) { return 0; });
  const std::vector<placement::Frame> frames = {testing::column_frame(m, 0), testing::column_frame(m, 11)};
  const auto sf = shape_functions::build_shape_functions(m, frames, {});
  quadrature::SampleOptions o;
  o.mode = SampleMode::REGION;
  const quadrature::Samples samples = quadrature::build_samples(m, sf, o);
  testing::expect_partition(m, samples);
  testing::expect_exact_moments(m, samples);
  for (const quadrature::Sample& s : samples.samples) {
    double mean = 0.0, first = 0.0;
    for (std::int64_t v : samples.voxels_of(static_cast<std::int32_t>(&s - samples.samples.data()))) {
      const double E = m.youngs_modulus[static_cast<std::size_t>(v)];
      mean += E;
      first += E * (m.grid.centre(v).x() - s.position.x()) * m.grid.voxel_volume();
    }
    mean /= static_cast<double>(s.voxel_count);
    EXPECT_NEAR(s.youngs_modulus, mean, 1e-9 * mean);
    EXPECT_NEAR(s.youngs_modulus_moments.first.x(), first, 1e-12 * std::abs(first) + 1e-20);
    if (s.voxel_count > 2) {
      EXPECT_GT(s.youngs_modulus_moments.first.x(), 0.0); // stiffer towards +x
    }
  }
}

TEST(RegionSample, MixedLabelsAreRejected) {
  const auto m = testing::bar(
      4, 1, 1, 0.01, [](int) { return 1e5; }, [](int i) { return i < 2 ? 0 : 1; });
  const std::vector<placement::Frame> frames = {testing::column_frame(m, 0), testing::column_frame(m, 3)};
  const auto sf = shape_functions::build_shape_functions(m, frames, {});
  const std::int64_t voxels[] = {1, 2};
  EXPECT_THROW(quadrature::region_sample(m, sf, voxels, 1), InternalError);
}

} // namespace
} // namespace framesim

// VOXEL mode: one sample per inside voxel, equal to the voxel (the reference quadrature).
#include <gtest/gtest.h>

#include "framesim/quadrature/build_samples.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "quadrature/sample_checks.hpp"
#include "shape_functions/shape_test_scenes.hpp"

namespace framesim {
namespace {

TEST(SampleVoxel, EachSampleIsItsVoxel) {
  const testing::RandomScene scene = testing::random_scene(11);
  shape_functions::ShapeFunctionOptions sfo;
  sfo.hessians = true;
  const auto sf = shape_functions::build_shape_functions(scene.material, scene.frames, sfo);
  // The voxel's own fitted data; the default smoothed ∇w is tests/quadrature/smoothed_gradient_test.cpp's.
  quadrature::SampleOptions options;
  options.gradients = quadrature::GradientMode::FITTED;
  const quadrature::Samples samples = quadrature::build_samples(scene.material, sf, options);
  const material::MaterialImage& m = scene.material;
  ASSERT_EQ(samples.mode, quadrature::SampleMode::VOXEL);
  ASSERT_EQ(static_cast<std::int64_t>(samples.size()), m.inside_count());
  EXPECT_EQ(samples.region_count, static_cast<int>(samples.size()));
  const Eigen::Vector3d h = m.grid.spacing;
  std::size_t next = 0;
  for (std::int64_t v = 0; v < m.grid.voxel_count(); ++v) {
    const auto u = static_cast<std::size_t>(v);
    if (!m.inside[u])
      continue;
    const quadrature::Sample& s = samples.samples[next];
    ASSERT_EQ(samples.voxel_sample[u], static_cast<std::int32_t>(next));
    ++next;
    EXPECT_EQ(s.voxel, v);
    EXPECT_EQ(s.voxel_count, 1);
    EXPECT_EQ(s.position, m.grid.centre(v));
    EXPECT_EQ(s.volume, m.grid.voxel_volume());
    EXPECT_EQ(s.moments.first, Eigen::Vector3d::Zero());
    for (int a = 0; a < 3; ++a)
      EXPECT_DOUBLE_EQ(s.moments.second(a, a), h[a] * h[a] / 12.0 * s.volume);
    EXPECT_EQ(s.moments.second(0, 1), 0.0);
    EXPECT_EQ(s.youngs_modulus, m.youngs_modulus[u]);
    EXPECT_EQ(s.poisson_ratio, m.poisson_ratio[u]);
    EXPECT_EQ(s.density, m.density[u]);
    EXPECT_EQ(s.label, m.label[u]);
    EXPECT_EQ(s.fit_error, 0.0);
    EXPECT_DOUBLE_EQ(s.youngs_modulus_moments.second(2, 2), s.youngs_modulus * s.moments.second(2, 2));
    ASSERT_EQ(static_cast<int>(s.influences.size()), sf.count(v));
    for (int k = 0; k < sf.count(v); ++k) {
      const shape_functions::Influence& f = s.influences[static_cast<std::size_t>(k)];
      const std::size_t slot = sf.slot(v, k);
      EXPECT_EQ(f.frame, sf.frames[slot]);
      EXPECT_EQ(f.weight, sf.weights[slot]);
      EXPECT_EQ(f.gradient, sf.gradients[slot]);
      EXPECT_EQ(f.hessian, sf.hessians[slot]);
    }
  }
  // Σ of #voxels equal volumes: exact up to the round-off of the running sum.
  EXPECT_NEAR(samples.total_volume(), static_cast<double>(m.inside_count()) * m.grid.voxel_volume(),
              1e-13 * samples.total_volume());
  testing::expect_partition(m, samples);
  testing::expect_exact_moments(m, samples);
  testing::expect_partition_of_unity(samples);
}

} // namespace
} // namespace framesim

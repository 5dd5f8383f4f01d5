// Smoothed (SCNI) weight gradients of the samples (quadrature/smoothed_gradients.hpp): the integration constraint
// Σ_s V_s ∇̃w_i,s = ∮_∂Ω w_i n dA in every sample mode, the partition Σ_i ∇̃w_i = 0, exactness in 1D with piecewise E,
// ∇̃w = 0 in rigid regions, and the FITTED option giving the fits unchanged.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "framesim/quadrature/build_samples.hpp"
#include "framesim/quadrature/region_sample.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "shape_functions/shape_test_scenes.hpp"

namespace framesim {
namespace {

/// The random heterogeneous scene plus one REGION frame on the inside voxels of column x = 0 (a rigid body).
testing::RandomScene scene_with_region(std::uint64_t seed) {
  testing::RandomScene s = testing::random_scene(seed);
  const geometry::VoxelGrid& grid = s.material.grid;
  std::erase_if(s.frames, [&](const placement::Frame& f) { return grid.coords(f.seed_voxels.front()).x() == 0; });
  placement::Frame region;
  region.user = true;
  region.source = placement::FrameSource::Kind::REGION;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v)
    if (s.material.inside[static_cast<std::size_t>(v)] && grid.coords(v).x() == 0) {
      region.seed_voxels.push_back(v);
      sum += grid.centre(v);
    }
  region.rest_position = sum / static_cast<double>(region.seed_voxels.size());
  s.frames.push_back(region);
  return s;
}

/// ∮_∂Ω w_i n dA per frame from the object's boundary faces alone (each inside voxel's faces towards an outside
/// voxel or the grid border), with the face value w_a + ∇w_a·(½h n) of the voxel's fitted gradient.
std::map<std::int32_t, Eigen::Vector3d> boundary_integral(const material::MaterialImage& m,
                                                          const shape_functions::ShapeFunctions& sf, bool extrapolate) {
  std::map<std::int32_t, Eigen::Vector3d> out;
  const geometry::VoxelGrid& grid = m.grid;
  const Eigen::Vector3d h = grid.spacing;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    if (!m.inside[static_cast<std::size_t>(v)])
      continue;
    for (int axis = 0; axis < 3; ++axis)
      for (const int side : {-1, 1}) {
        Eigen::Vector3i u = grid.coords(v);
        u[axis] += side;
        if (grid.contains(u) && m.inside[static_cast<std::size_t>(grid.index(u))])
          continue;
        const double area = h.prod() / h[axis];
        for (int t = 0; t < sf.count(v); ++t) {
          const std::size_t slot = sf.slot(v, t);
          const double w = sf.weights[slot] + (extrapolate ? 0.5 * side * h[axis] * sf.gradients[slot][axis] : 0.0);
          auto [it, added] = out.try_emplace(sf.frames[slot], Eigen::Vector3d::Zero());
          it->second[axis] += side * area * w;
        }
      }
  }
  return out;
}

struct Case {
  quadrature::SampleMode mode;
  bool extrapolate;
};

class SmoothedGradients : public ::testing::TestWithParam<std::tuple<int, Case>> {};

TEST_P(SmoothedGradients, IntegrationConstraintAndPartitionOfUnity) {
  const auto [seed, c] = GetParam();
  SCOPED_TRACE("seed " + std::to_string(seed));
  const testing::RandomScene scene = scene_with_region(static_cast<std::uint64_t>(seed));
  shape_functions::ShapeFunctionOptions shape_options;
  shape_options.hessians = true;
  const shape_functions::ShapeFunctions sf =
      shape_functions::build_shape_functions(scene.material, scene.frames, shape_options);
  ASSERT_FALSE(sf.rigid_owner.empty());
  quadrature::SampleOptions options;
  options.mode = c.mode;
  options.target_count = 120;
  options.boundary_extrapolation = c.extrapolate;
  const quadrature::Samples samples = quadrature::build_samples(scene.material, sf, options);

  std::map<std::int32_t, Eigen::Vector3d> volume_sum;
  double scale = 0.0; // Σ_s V_s |∇̃w| over all entries: the size of the terms whose round-off the sums carry
  int rigid = 0;
  for (const quadrature::Sample& s : samples.samples) {
    Eigen::Vector3d partition = Eigen::Vector3d::Zero();
    double weight_sum = 0.0, gradient_size = 0.0;
    for (std::size_t a = 0; a < s.influences.size(); ++a) {
      const shape_functions::Influence& f = s.influences[a];
      auto [it, added] = volume_sum.try_emplace(f.frame, Eigen::Vector3d::Zero());
      it->second += s.volume * f.gradient;
      scale += s.volume * f.gradient.norm();
      partition += f.gradient;
      gradient_size = std::max(gradient_size, f.gradient.norm());
      weight_sum += f.weight;
      if (a > 0) {
        EXPECT_GE(s.influences[a - 1].weight, f.weight); // sorted by decreasing weight
      }
      for (std::size_t b = 0; b < a; ++b)
        EXPECT_NE(s.influences[b].frame, f.frame); // no frame twice
    }
    EXPECT_NEAR(weight_sum, 1.0, 1e-12);
    // Σ_i w_i(f) = 1 on every face, so Σ_i ∇̃w_i is the closed-surface sum Σ_f n_f A_f / V_s = 0 up to round-off
    // of terms of size |∇̃w| (at most ~1/h·#faces).
    EXPECT_LT(partition.norm(), 1e-13 * std::max(1.0, gradient_size) * 100.0) << "sample at " << s.position.transpose();
    if (s.rigid_frame >= 0) {
      ++rigid;
      ASSERT_EQ(s.influences.size(), 1u);
      EXPECT_EQ(s.influences[0].frame, s.rigid_frame);
      EXPECT_EQ(s.influences[0].weight, 1.0);
      EXPECT_EQ(s.influences[0].gradient, Eigen::Vector3d::Zero()); // exactly: 1·Σ n A over a closed surface
    }
  }
  EXPECT_GT(rigid, 0);
  const std::map<std::int32_t, Eigen::Vector3d> boundary = boundary_integral(scene.material, sf, c.extrapolate);
  for (std::int32_t i = 0; i < sf.frame_count(); ++i) {
    const Eigen::Vector3d lhs = volume_sum.count(i) ? volume_sum.at(i) : Eigen::Vector3d::Zero();
    const Eigen::Vector3d rhs = boundary.count(i) ? boundary.at(i) : Eigen::Vector3d::Zero();
    // Telescoping is exact up to the round-off of summing terms of total size `scale` (m²).
    EXPECT_LT((lhs - rhs).norm(), 1e-12 * scale)
        << "frame " << i << ": Σ V ∇̃w = " << lhs.transpose() << ", ∮ w n dA = " << rhs.transpose();
  }
}

INSTANTIATE_TEST_SUITE_P(Sample, SmoothedGradients,
                         ::testing::Combine(::testing::Values(3, 17),
                                            ::testing::Values(Case{quadrature::SampleMode::VOXEL, true},
                                                              Case{quadrature::SampleMode::REGION, true},
                                                              Case{quadrature::SampleMode::ELASTON, true},
                                                              Case{quadrature::SampleMode::VOXEL, false},
                                                              Case{quadrature::SampleMode::REGION, false})));

double bar_E(int i) {
  return i < 7 ? 1e5 : (i < 15 ? 3e6 : 2e4);
}
int bar_label(int i) {
  return i < 7 ? 0 : (i < 15 ? 1 : 2);
}
constexpr int BAR_NX = 24;
constexpr double BAR_H = 0.01;

TEST(SmoothedGradients, ExactInAPiecewiseStiffBar) {
  // Two rigid end columns: w_1 = C(x)/C'' with C the compliance ∫dx/E from the left region's inner face, so the
  // slope in voxel v is (1/E_v)/C''. The compliance-weighted face values are the exact w at the faces, so the
  // smoothed gradient of every voxel (and the mean slope of every region: one per segment) is exact.
  const material::MaterialImage m = testing::bar(BAR_NX, 1, 1, BAR_H, bar_E, bar_label);
  const std::vector<placement::Frame> frames = {testing::column_frame(m, 0), testing::column_frame(m, BAR_NX - 1)};
  const shape_functions::ShapeFunctions sf = shape_functions::build_shape_functions(m, frames, {});
  double inner = 0.0;
  for (int j = 1; j < BAR_NX - 1; ++j)
    inner += BAR_H / bar_E(j);
  for (const auto mode : {quadrature::SampleMode::VOXEL, quadrature::SampleMode::REGION}) {
    quadrature::SampleOptions options;
    options.mode = mode;
    const quadrature::Samples samples = quadrature::build_samples(m, sf, options);
    for (const quadrature::Sample& s : samples.samples) {
      const int column = m.grid.coords(s.voxel).x();
      if (column == 0 || column == BAR_NX - 1) {
        EXPECT_EQ(s.rigid_frame, column == 0 ? 0 : 1);
        for (const shape_functions::Influence& f : s.influences)
          EXPECT_EQ(f.gradient, Eigen::Vector3d::Zero());
        continue;
      }
      EXPECT_EQ(s.rigid_frame, -1);
      const double slope = 1.0 / (bar_E(column) * inner);
      ASSERT_EQ(s.influences.size(), 2u);
      for (const shape_functions::Influence& f : s.influences) {
        const double expected = f.frame == 1 ? slope : -slope;
        EXPECT_NEAR(f.gradient.x(), expected, 1e-12 * slope) << to_string(mode) << " column " << column;
        EXPECT_EQ(f.gradient.tail<2>(), Eigen::Vector2d::Zero()) << to_string(mode) << " column " << column;
      }
    }
  }
}

TEST(SmoothedGradients, FittedOptionKeepsTheFits) {
  const testing::RandomScene scene = scene_with_region(5);
  shape_functions::ShapeFunctionOptions shape_options;
  shape_options.hessians = true;
  const shape_functions::ShapeFunctions sf =
      shape_functions::build_shape_functions(scene.material, scene.frames, shape_options);
  for (const auto mode : {quadrature::SampleMode::VOXEL, quadrature::SampleMode::REGION}) {
    quadrature::SampleOptions options;
    options.mode = mode;
    options.gradients = quadrature::GradientMode::FITTED;
    const quadrature::Samples samples = quadrature::build_samples(scene.material, sf, options);
    for (std::size_t s = 0; s < samples.size(); ++s) {
      const std::vector<std::int64_t> voxels = samples.voxels_of(static_cast<std::int32_t>(s));
      const std::vector<shape_functions::Influence> expected =
          mode == quadrature::SampleMode::VOXEL
              ? sf.at(voxels.front())
              : quadrature::region_sample(scene.material, sf, voxels, options.fit_order).influences;
      const std::vector<shape_functions::Influence>& got = samples.samples[s].influences;
      ASSERT_EQ(got.size(), expected.size());
      for (std::size_t a = 0; a < got.size(); ++a) {
        EXPECT_EQ(got[a].frame, expected[a].frame);
        EXPECT_EQ(got[a].weight, expected[a].weight);
        EXPECT_EQ(got[a].gradient, expected[a].gradient);
        EXPECT_EQ(got[a].hessian, expected[a].hessian);
      }
    }
  }
}

TEST(SmoothedGradients, NamesRoundTrip) {
  for (const auto g : {quadrature::GradientMode::FITTED, quadrature::GradientMode::SMOOTHED}) {
    quadrature::GradientMode out =
        g == quadrature::GradientMode::FITTED ? quadrature::GradientMode::SMOOTHED : quadrature::GradientMode::FITTED;
    EXPECT_TRUE(quadrature::parse_gradient_mode(to_string(g), out));
    EXPECT_EQ(out, g);
  }
  quadrature::GradientMode out = quadrature::GradientMode::FITTED;
  EXPECT_FALSE(quadrature::parse_gradient_mode("smooth", out));
  EXPECT_EQ(out, quadrature::GradientMode::FITTED);
}

} // namespace
} // namespace framesim

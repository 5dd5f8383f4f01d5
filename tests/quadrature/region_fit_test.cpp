// Region fits reproduce weights that are affine over a region exactly, and never average across materials:
// the "1D test that catches the wrong way" (docs/derivations/quadrature.md: a fit must not straddle a material
// interface).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "framesim/quadrature/build_samples.hpp"
#include "framesim/quadrature/region_fit.hpp"
#include "framesim/quadrature/region_sample.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "quadrature/sample_checks.hpp"
#include "shape_functions/shape_test_scenes.hpp"

namespace framesim {
namespace {

constexpr int NX = 60;
constexpr double H = 0.01;

double segment_E(int i) {
  return i < 20 ? 1e5 : (i < 40 ? 1e7 : 1e6);
}
int segment_label(int i) {
  return i < 20 ? 0 : (i < 40 ? 1 : 2);
}
// The end columns are the sources of REGION frames, rigid for the shape functions: distances start on their
// inner faces. C'' = compliance distance (E_ref = 1e7) between the two inner faces (x = H and x = (NX − 1)·H).
double inner_compliance() {
  double c = 0.0;
  for (int j = 1; j < NX - 1; ++j)
    c += H * 1e7 / segment_E(j);
  return c;
}
// Compliance distance from the inner face of column 0 to the centre of interior column i (1 <= i <= NX − 2).
double compliance_from_face(int i) {
  double c = 0.5 * H * 1e7 / segment_E(1);
  for (int j = 1; j < i; ++j)
    c += H * 0.5 * (1e7 / segment_E(j) + 1e7 / segment_E(j + 1));
  return c;
}

const shape_functions::Influence& influence_of(const quadrature::Sample& s, std::int32_t frame) {
  const auto it = std::find_if(s.influences.begin(), s.influences.end(),
                               [frame](const shape_functions::Influence& f) { return f.frame == frame; });
  EXPECT_NE(it, s.influences.end()) << "frame " << frame << " missing";
  return *it;
}

struct Bar {
  material::MaterialImage material;
  shape_functions::ShapeFunctions sf;
};

Bar bar(distance::Metric metric, bool piecewise) {
  Bar b;
  b.material = testing::bar(
      NX, 2, 2, H, [piecewise](int i) { return piecewise ? segment_E(i) : 1e6; },
      [piecewise](int i) { return piecewise ? segment_label(i) : 0; });
  const std::vector<placement::Frame> frames = {testing::column_frame(b.material, 0),
                                                testing::column_frame(b.material, NX - 1)};
  shape_functions::ShapeFunctionOptions o;
  o.metric = metric;
  o.hessians = true;
  b.sf = shape_functions::build_shape_functions(b.material, frames, o);
  return b;
}

class RegionFitOrder : public ::testing::TestWithParam<int> {};

TEST_P(RegionFitOrder, EuclideanBarWeightsAreFittedExactly) {
  const Bar b = bar(distance::Metric::EUCLIDEAN, false);
  quadrature::SampleOptions o;
  o.mode = quadrature::SampleMode::REGION;
  o.fit_order = GetParam();
  const quadrature::Samples samples = quadrature::build_samples(b.material, b.sf, o);
  // The frames' own end columns carry one frame each; all other columns share the set {0, 1}.
  ASSERT_EQ(samples.size(), 3u);
  const double x0 = H, length = (NX - 2) * H; // between the rigid end columns' inner faces
  int two_frame = 0;
  for (const quadrature::Sample& s : samples.samples) {
    if (s.influences.size() == 1) {
      EXPECT_EQ(s.influences[0].weight, 1.0);
      EXPECT_NEAR(s.influences[0].gradient.norm(), 0.0, 1e-10);
      continue;
    }
    ++two_frame;
    EXPECT_EQ(s.voxel_count, (NX - 2) * 4);
    const shape_functions::Influence& right = influence_of(s, 1);
    const shape_functions::Influence& left = influence_of(s, 0);
    EXPECT_NEAR(right.weight, (s.position.x() - x0) / length, 1e-10);
    EXPECT_NEAR(left.weight, 1.0 - (s.position.x() - x0) / length, 1e-10);
    EXPECT_NEAR((right.gradient - Eigen::Vector3d(1.0 / length, 0, 0)).norm(), 0.0, 1e-10);
    EXPECT_NEAR((left.gradient + Eigen::Vector3d(1.0 / length, 0, 0)).norm(), 0.0, 1e-10);
    EXPECT_NEAR(right.hessian.norm(), 0.0, 1e-8);
    EXPECT_NEAR(s.fit_error, 0.0, 1e-24);
  }
  EXPECT_EQ(two_frame, 1);
  testing::expect_partition(b.material, samples);
  testing::expect_exact_moments(b.material, samples);
  testing::expect_partition_of_unity(samples);
}

TEST_P(RegionFitOrder, ThreeSegmentBarGivesOneSamplePerSegmentWithSlopeInverseToE) {
  const Bar b = bar(distance::Metric::COMPLIANCE, true);
  quadrature::SampleOptions o;
  o.mode = quadrature::SampleMode::REGION;
  o.fit_order = GetParam();
  const quadrature::Samples samples = quadrature::build_samples(b.material, b.sf, o);
  // 3 two-frame samples, one per material segment, plus the two single-frame end columns (the frames' voxels).
  ASSERT_EQ(samples.size(), 5u);
  const double total = inner_compliance();
  int seen[3] = {0, 0, 0};
  for (const quadrature::Sample& s : samples.samples) {
    if (s.influences.size() == 1) {
      EXPECT_EQ(s.voxel_count, 4);
      continue;
    }
    ASSERT_EQ(s.influences.size(), 2u);
    ASSERT_GE(s.label, 0);
    ASSERT_LT(s.label, 3);
    ++seen[s.label];
    const int first = s.label * 20 + (s.label == 0 ? 1 : 0);
    const int last = s.label * 20 + (s.label == 2 ? 18 : 19);
    EXPECT_EQ(s.voxel_count, (last - first + 1) * 4);
    const double E = segment_E(first);
    EXPECT_EQ(s.youngs_modulus, E);
    // Exact weights are affine in x over the segment, so the value at the centroid is their mean.
    double mean = 0.0;
    for (int i = first; i <= last; ++i)
      mean += compliance_from_face(i) / total;
    mean /= (last - first + 1);
    const double slope = (1e7 / E) / total; // ∝ 1/E
    const shape_functions::Influence& right = influence_of(s, 1);
    EXPECT_NEAR(right.weight, mean, 1e-10) << "segment " << s.label;
    EXPECT_NEAR(right.gradient.x(), slope, 1e-10 * std::max(1.0, slope)) << "segment " << s.label;
    EXPECT_NEAR(right.gradient.y(), 0.0, 1e-10);
    EXPECT_NEAR(right.gradient.z(), 0.0, 1e-10);
    EXPECT_NEAR(influence_of(s, 0).gradient.x(), -slope, 1e-10 * std::max(1.0, slope));
    EXPECT_NEAR(s.fit_error, 0.0, 1e-24);
  }
  EXPECT_EQ(seen[0], 1);
  EXPECT_EQ(seen[1], 1);
  EXPECT_EQ(seen[2], 1);
  testing::expect_partition(b.material, samples);
  testing::expect_exact_moments(b.material, samples);
  testing::expect_partition_of_unity(samples);
}

INSTANTIATE_TEST_SUITE_P(Region, RegionFitOrder, ::testing::Values(1, 2));

TEST(RegionFit, FitAcrossMaterialsGetsTheWrongAverageSlope) {
  // What grouping by label avoids: one fit over all two-frame columns of the 3-segment bar has a slope no
  // segment has, and 10x the stiff segment's true strain.
  const Bar b = bar(distance::Metric::COMPLIANCE, true);
  std::vector<std::int64_t> voxels;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::int64_t v = 0; v < b.material.grid.voxel_count(); ++v) {
    const int i = b.material.grid.coords(v).x();
    if (i > 0 && i < NX - 1) {
      voxels.push_back(v);
      centroid += b.material.grid.centre(v);
    }
  }
  centroid /= static_cast<double>(voxels.size());
  const quadrature::RegionFit fit = quadrature::fit_region(b.sf, voxels, centroid, 1);
  const double total = inner_compliance();
  const double stiff = 1.0 / total;
  const auto right = std::find_if(fit.influences.begin(), fit.influences.end(), [](auto& f) { return f.frame == 1; });
  ASSERT_NE(right, fit.influences.end());
  EXPECT_GT(right->gradient.x(), 10.0 * stiff);
  EXPECT_LT(right->gradient.x(), 0.5 * (1e7 / 1e5) / total);
  EXPECT_GT(fit.linear_error, 1e-6 * static_cast<double>(voxels.size()) * H * H * H);
}

TEST(RegionFit, QuadraticWeightsGiveExactValueGradientAndHessian) {
  // Two frames on a 5×6×7 block with w1 a full quadratic in space: the order-2 fit recovers it at the centroid,
  // the order-1 fit recovers its affine part (whose value at the centroid is the mean of w1).
  geometry::VoxelGrid grid;
  grid.dims = {5, 6, 7};
  grid.spacing = {0.01, 0.02, 0.015};
  grid.origin = {0.1, -0.2, 0.3};
  auto sf = shape_functions::allocate_shape_functions(grid, shape_functions::ShapeFunctionKind::VORONOI, 2, false,
                                                      {grid.origin, grid.upper()});
  const Eigen::Vector3d c = 0.5 * (grid.origin + grid.upper());
  const Eigen::Vector3d g(2.0, -1.0, 0.5);
  Eigen::Matrix3d Hq;
  Hq << 30.0, 5.0, -4.0, 5.0, -12.0, 3.0, -4.0, 3.0, 8.0;
  const auto w1 = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - c;
    return 0.45 + g.dot(d) + 0.5 * d.dot(Hq * d);
  };
  std::vector<std::int64_t> voxels;
  double mean = 0.0;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const double w = w1(grid.centre(v));
    ASSERT_GT(w, 0.0);
    ASSERT_LT(w, 1.0);
    sf.frames[sf.slot(v, 0)] = 0;
    sf.frames[sf.slot(v, 1)] = 1;
    sf.weights[sf.slot(v, 0)] = 1.0 - w;
    sf.weights[sf.slot(v, 1)] = w;
    voxels.push_back(v);
    mean += w;
  }
  mean /= static_cast<double>(voxels.size());
  const quadrature::RegionFit q = quadrature::fit_region(sf, voxels, c, 2);
  ASSERT_EQ(q.order, 2);
  const auto one = [](const quadrature::RegionFit& f) {
    return *std::find_if(f.influences.begin(), f.influences.end(), [](auto& i) { return i.frame == 1; });
  };
  EXPECT_NEAR(one(q).weight, 0.45, 1e-12);
  EXPECT_NEAR((one(q).gradient - g).norm(), 0.0, 1e-10);
  EXPECT_NEAR((one(q).hessian - Hq).norm(), 0.0, 1e-8);
  EXPECT_GT(q.linear_error, 0.0);
  const quadrature::RegionFit l = quadrature::fit_region(sf, voxels, c, 1);
  ASSERT_EQ(l.order, 1);
  EXPECT_NEAR(one(l).weight, mean, 1e-12);
  // On a symmetric box the affine least-squares slope of a quadratic about the centre is its gradient there.
  EXPECT_NEAR((one(l).gradient - g).norm(), 0.0, 1e-10);
  EXPECT_EQ(one(l).hessian, Eigen::Matrix3d::Zero());
  EXPECT_DOUBLE_EQ(l.linear_error, q.linear_error);
}

TEST(RegionFit, SingleVoxelRegionEqualsTheVoxelSample) {
  const testing::RandomScene scene = testing::random_scene(5);
  shape_functions::ShapeFunctionOptions sfo;
  sfo.hessians = true;
  const auto sf = shape_functions::build_shape_functions(scene.material, scene.frames, sfo);
  for (std::int64_t v = 0; v < scene.material.grid.voxel_count(); v += 37) {
    if (!scene.material.inside[static_cast<std::size_t>(v)])
      continue;
    const std::int64_t one[] = {v};
    const quadrature::Sample r = quadrature::region_sample(scene.material, sf, one, 2);
    const quadrature::Sample x = quadrature::voxel_sample(scene.material, sf, v);
    EXPECT_EQ(r.fit_order, 0);
    EXPECT_EQ(r.position, x.position);
    EXPECT_NEAR((r.moments.second - x.moments.second).norm(), 0.0, 1e-12 * x.moments.second.norm());
    ASSERT_EQ(r.influences.size(), x.influences.size());
    for (std::size_t k = 0; k < r.influences.size(); ++k) {
      EXPECT_EQ(r.influences[k].frame, x.influences[k].frame);
      EXPECT_NEAR(r.influences[k].weight, x.influences[k].weight, 1e-14);
      EXPECT_NEAR((r.influences[k].gradient - x.influences[k].gradient).norm(), 0.0, 1e-10);
      EXPECT_NEAR((r.influences[k].hessian - x.influences[k].hessian).norm(), 0.0,
                  1e-10 * std::max(1.0, x.influences[k].hessian.norm()));
    }
  }
}

TEST(RegionFit, PlateTakesTheStoredGradientAcrossItsThickness) {
  // A one-voxel-thick plate does not determine ∂w/∂z: the fit keeps the voxels' mean stored z-gradient there.
  geometry::VoxelGrid grid;
  grid.dims = {4, 4, 1};
  grid.spacing = Eigen::Vector3d::Constant(0.01);
  auto sf = shape_functions::allocate_shape_functions(grid, shape_functions::ShapeFunctionKind::VORONOI, 2, false,
                                                      {grid.origin, grid.upper()});
  std::vector<std::int64_t> voxels;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const Eigen::Vector3d p = grid.centre(v);
    const double w = 0.2 + 5.0 * p.x() + 3.0 * p.y();
    sf.frames[sf.slot(v, 0)] = 0;
    sf.frames[sf.slot(v, 1)] = 1;
    sf.weights[sf.slot(v, 0)] = 1.0 - w;
    sf.weights[sf.slot(v, 1)] = w;
    sf.gradients[sf.slot(v, 1)] = Eigen::Vector3d(5.0, 3.0, 7.0 + 0.1 * static_cast<double>(v));
    sf.gradients[sf.slot(v, 0)] = -sf.gradients[sf.slot(v, 1)];
    voxels.push_back(v);
    centroid += p;
  }
  centroid /= static_cast<double>(voxels.size());
  const quadrature::RegionFit fit = quadrature::fit_region(sf, voxels, centroid, 2);
  EXPECT_EQ(fit.order, 1);
  const auto right = std::find_if(fit.influences.begin(), fit.influences.end(), [](auto& f) { return f.frame == 1; });
  ASSERT_NE(right, fit.influences.end());
  EXPECT_NEAR((right->gradient - Eigen::Vector3d(5.0, 3.0, 7.0 + 0.1 * 7.5)).norm(), 0.0, 1e-10);
  EXPECT_NEAR(right->weight, 0.2 + 5.0 * centroid.x() + 3.0 * centroid.y(), 1e-12);
}

} // namespace
} // namespace framesim

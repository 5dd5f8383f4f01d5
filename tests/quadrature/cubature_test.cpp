// moment_cubature(): the sub-points reproduce every sample's volume, first and second moments (voxel, region and
// elaston samples), integrate quadratic polynomials exactly against the voxel sum, keep the partition of unity of
// the Taylor-shifted weights, give a voxel its six face centres, and fit a linear E from the E-weighted moments;
// cubature_samples(): which voxel samples take the moment cubature (frames dense relative to voxels).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "framesim/quadrature/build_samples.hpp"
#include "framesim/quadrature/cubature.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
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

quadrature::Samples samples(const Scene& s, SampleMode mode, int target = 0) {
  quadrature::SampleOptions o;
  o.mode = mode;
  o.target_count = target;
  return quadrature::build_samples(s.scene.material, s.sf, o);
}

/// A random quadratic f(p) = a + b·p + pᵀ C p.
struct Quadratic {
  double a = 0.0;
  Eigen::Vector3d b;
  Eigen::Matrix3d C;
  [[nodiscard]] double operator()(const Eigen::Vector3d& p) const { return a + b.dot(p) + p.dot(C * p); }
  /// Exact integral over an axis-aligned box of centre c and edge lengths size.
  [[nodiscard]] double box_integral(const Eigen::Vector3d& c, const Eigen::Vector3d& size) const {
    const double V = size.prod();
    double out = V * (*this)(c);
    for (int k = 0; k < 3; ++k)
      out += V * C(k, k) * size[k] * size[k] / 12.0;
    return out;
  }
};

Quadratic random_quadratic(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  Quadratic q;
  q.a = n(rng);
  q.b = Eigen::Vector3d(n(rng), n(rng), n(rng));
  q.C = Eigen::Matrix3d::NullaryExpr([&] { return n(rng); });
  q.C = 0.5 * (q.C + q.C.transpose()).eval();
  return q;
}

void expect_moments_reproduced(const quadrature::Sample& s) {
  const std::vector<quadrature::CubaturePoint> points = quadrature::moment_cubature(s);
  ASSERT_LE(points.size(), 7u);
  double V = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const quadrature::CubaturePoint& p : points) {
    EXPECT_GT(p.volume, 0.0);
    const Eigen::Vector3d d = p.position - s.position;
    V += p.volume;
    first += p.volume * d;
    second += p.volume * d * d.transpose();
  }
  // Sums of ≤ 7 terms of size V·ℓ^k: round-off ~1e-15 relative to the scale of each moment.
  const double ell2 = s.moments.second.trace() / s.volume + 1e-30;
  EXPECT_NEAR(V, s.volume, 1e-14 * s.volume);
  EXPECT_LT((first - s.moments.first).norm(), 1e-12 * s.volume * std::sqrt(ell2));
  EXPECT_LT((second - s.moments.second).norm(), 1e-12 * s.volume * ell2);
}

TEST(QuadratureCubature, ReproducesTheMomentsOfVoxelRegionAndElastonSamples) {
  const Scene s = scene(4);
  const quadrature::Samples voxel = samples(s, SampleMode::VOXEL);
  const quadrature::Samples region = samples(s, SampleMode::REGION);
  const quadrature::Samples elaston = samples(s, SampleMode::ELASTON, region.region_count + 30);
  for (const quadrature::Samples* set : {&voxel, &region, &elaston})
    for (std::size_t i = 0; i < set->size(); ++i) {
      SCOPED_TRACE(::testing::Message() << to_string(set->mode) << " sample " << i);
      expect_moments_reproduced(set->samples[i]);
    }
}

TEST(QuadratureCubature, AVoxelGetsItsSixFaceCentres) {
  const Scene s = scene(1);
  const quadrature::Samples voxel = samples(s, SampleMode::VOXEL);
  const quadrature::Sample& v = voxel.samples.front();
  const std::vector<quadrature::CubaturePoint> points = quadrature::moment_cubature(v);
  ASSERT_EQ(points.size(), 6u);
  const Eigen::Vector3d half = 0.5 * voxel.grid.spacing;
  int found = 0;
  for (int k = 0; k < 3; ++k)
    for (double sign : {-1.0, 1.0}) {
      const Eigen::Vector3d face = v.position + sign * half[k] * Eigen::Vector3d::Unit(k);
      for (const quadrature::CubaturePoint& p : points)
        if ((p.position - face).norm() < 1e-14) {
          ++found;
          EXPECT_NEAR(p.volume, v.volume / 6.0, 1e-18);
        }
    }
  EXPECT_EQ(found, 6);
}

TEST(QuadratureCubature, IntegratesQuadraticPolynomialsExactlyAsTheVoxelSum) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    const Scene s = scene(seed);
    const Quadratic f = random_quadratic(seed);
    const geometry::VoxelGrid& grid = s.scene.material.grid;
    double exact = 0.0, scale = 0.0;
    for (std::int64_t v = 0; v < grid.voxel_count(); ++v)
      if (s.scene.material.inside[static_cast<std::size_t>(v)]) {
        exact += f.box_integral(grid.centre(v), grid.spacing);
        scale += std::abs(f(grid.centre(v))) * grid.voxel_volume();
      }
    const quadrature::Samples region = samples(s, SampleMode::REGION);
    for (const quadrature::Samples& set :
         {region, samples(s, SampleMode::ELASTON, region.region_count + 25), samples(s, SampleMode::VOXEL)}) {
      double cubature = 0.0, centroid = 0.0;
      for (const quadrature::Sample& sample : set.samples) {
        centroid += sample.volume * f(sample.position);
        for (const quadrature::CubaturePoint& p : quadrature::moment_cubature(sample))
          cubature += p.volume * f(p.position);
      }
      // Exact up to the round-off of ~1e3 terms of size |f|·V.
      EXPECT_NEAR(cubature, exact, 1e-12 * scale) << to_string(set.mode);
      // The one-point rule misses the second-moment term (a sanity check that the test can fail).
      EXPECT_GT(std::abs(centroid - exact), 1e-9 * scale) << to_string(set.mode);
    }
  }
}

TEST(QuadratureCubature, ShiftedWeightsKeepThePartitionOfUnityAndMatchTheFittedPolynomial) {
  const Scene s = scene(5);
  const quadrature::Samples elaston = samples(s, SampleMode::ELASTON, 60);
  for (const quadrature::Sample& sample : elaston.samples)
    for (const quadrature::CubaturePoint& p : quadrature::moment_cubature(sample)) {
      ASSERT_EQ(p.influences.size(), sample.influences.size());
      double sum = 0.0;
      Eigen::Vector3d grad = Eigen::Vector3d::Zero();
      const Eigen::Vector3d d = p.position - sample.position;
      for (std::size_t i = 0; i < p.influences.size(); ++i) {
        const shape_functions::Influence& a = sample.influences[i];
        const shape_functions::Influence& b = p.influences[i];
        EXPECT_EQ(a.frame, b.frame);
        EXPECT_NEAR(b.weight, a.weight + a.gradient.dot(d) + 0.5 * d.dot(a.hessian * d), 1e-14);
        EXPECT_LT((b.gradient - a.gradient - a.hessian * d).norm(), 1e-12 * (1.0 + a.gradient.norm()));
        EXPECT_EQ(b.hessian, a.hessian);
        sum += b.weight;
        grad += b.gradient;
      }
      EXPECT_NEAR(sum, 1.0, 1e-12);
      EXPECT_LT(grad.norm(), 1e-10 * (1.0 + sample.influences.front().gradient.norm()));
    }
}

TEST(QuadratureCubature, FitsALinearYoungsModulusFromTheWeightedMoments) {
  // A 4×2×1-voxel slab sample whose E grows linearly along x: E_j reproduces ∫E dV and ∫E (p − p_s) dV.
  quadrature::Sample s;
  const Eigen::Vector3d h(0.1, 0.1, 0.1);
  s.volume = 8 * h.prod();
  s.youngs_modulus = 0.0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 2; ++j) {
      const Eigen::Vector3d c((i - 1.5) * h.x(), (j - 0.5) * h.y(), 0.0);
      const double E = 1e5 * (1.0 + i);
      const quadrature::Moments m = quadrature::cuboid_moments(c, h);
      s.moments += m;
      quadrature::Moments e = m;
      e *= E;
      s.youngs_modulus_moments += e;
      s.youngs_modulus += E / 8.0;
    }
  s.influences = {{0, 1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()}};
  double EV = 0.0;
  Eigen::Vector3d Ed = Eigen::Vector3d::Zero();
  for (const quadrature::CubaturePoint& p : quadrature::moment_cubature(s)) {
    EXPECT_GT(p.youngs_modulus, 0.0);
    EV += p.volume * p.youngs_modulus;
    Ed += p.volume * p.youngs_modulus * (p.position - s.position);
  }
  EXPECT_NEAR(EV, s.youngs_modulus * s.volume, 1e-9 * EV);
  EXPECT_LT((Ed - s.youngs_modulus_moments.first).norm(), 1e-9 * s.youngs_modulus_moments.first.norm());

  // A jump too sharp for a positive linear E: every point falls back to the mean.
  quadrature::Sample jump = s;
  jump.youngs_modulus_moments.first *= 50.0;
  for (const quadrature::CubaturePoint& p : quadrature::moment_cubature(jump))
    EXPECT_EQ(p.youngs_modulus, jump.youngs_modulus);
}

TEST(QuadratureCubature, AFlatSampleMergesItsDegenerateDirectionIntoACentrePoint) {
  // A line of 3 voxels with zero extent in y and z (a degenerate second moment): 2 points along x and one centre
  // point of weight 2V/3.
  quadrature::Sample s;
  s.volume = 3.0;
  s.moments.second = Eigen::Vector3d(2.0, 0.0, 0.0).asDiagonal();
  s.youngs_modulus = 1e5;
  s.youngs_modulus_moments = s.moments;
  s.youngs_modulus_moments *= s.youngs_modulus;
  s.influences = {{0, 1.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero()}};
  const std::vector<quadrature::CubaturePoint> points = quadrature::moment_cubature(s);
  ASSERT_EQ(points.size(), 3u);
  EXPECT_NEAR(points[2].volume, 2.0, 1e-15);
  EXPECT_NEAR(points[2].position.norm(), 0.0, 1e-15);
  expect_moments_reproduced(s);
}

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

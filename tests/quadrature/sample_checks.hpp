#pragma once
// Invariants every set of samples must satisfy, checked against the voxels they integrate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "framesim/material/material_image.hpp"
#include "framesim/quadrature/moments.hpp"
#include "framesim/quadrature/samples.hpp"

namespace framesim::testing {

/// The moments `m` of a volume `volume` (m³) taken about the point p_s + `shift` instead of p_s (parallel axis):
/// first − V·shift and second − first·shiftᵀ − shift·firstᵀ + V·shift·shiftᵀ.
inline quadrature::Moments shifted_moments(const quadrature::Moments& m, double volume, const Eigen::Vector3d& shift) {
  quadrature::Moments out;
  out.first = m.first - volume * shift;
  out.second =
      m.second - m.first * shift.transpose() - shift * m.first.transpose() + volume * (shift * shift.transpose());
  return out;
}

/// Every inside voxel in exactly one sample, outside voxels in none; counts and labels consistent.
inline void expect_partition(const material::MaterialImage& m, const quadrature::Samples& samples) {
  ASSERT_EQ(samples.voxel_sample.size(), static_cast<std::size_t>(m.grid.voxel_count()));
  std::vector<std::int64_t> count(samples.size(), 0);
  for (std::int64_t v = 0; v < m.grid.voxel_count(); ++v) {
    const auto u = static_cast<std::size_t>(v);
    const std::int32_t s = samples.voxel_sample[u];
    if (!m.inside[u]) {
      EXPECT_EQ(s, -1) << "outside voxel " << v;
      continue;
    }
    ASSERT_GE(s, 0) << "inside voxel " << v << " in no sample";
    ASSERT_LT(static_cast<std::size_t>(s), samples.size());
    ++count[static_cast<std::size_t>(s)];
    EXPECT_EQ(samples.samples[static_cast<std::size_t>(s)].label, m.label[u]) << "voxel " << v << " sample " << s;
  }
  for (std::size_t s = 0; s < samples.size(); ++s) {
    EXPECT_EQ(count[s], samples.samples[s].voxel_count) << "sample " << s;
    EXPECT_GT(count[s], 0) << "empty sample " << s;
    const std::int64_t rep = samples.samples[s].voxel;
    ASSERT_GE(rep, 0);
    EXPECT_EQ(samples.voxel_sample[static_cast<std::size_t>(rep)], static_cast<std::int32_t>(s));
  }
}

/// Σ V_s = inside volume; the moments, moved to the object's centroid and summed, equal the voxels' exact ones;
/// the same for the E-weighted moments.
inline void expect_exact_moments(const material::MaterialImage& m, const quadrature::Samples& samples) {
  const geometry::VoxelGrid& grid = m.grid;
  const double vv = grid.voxel_volume();
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double E_volume = 0.0;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v)
    if (m.inside[static_cast<std::size_t>(v)])
      centroid += grid.centre(v);
  const double inside = static_cast<double>(m.inside_count());
  centroid /= inside;
  quadrature::Moments exact, exact_E;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v)
    if (m.inside[static_cast<std::size_t>(v)]) {
      const quadrature::Moments c = quadrature::cuboid_moments(grid.centre(v) - centroid, grid.spacing);
      exact += c;
      quadrature::Moments e = c;
      e *= m.youngs_modulus[static_cast<std::size_t>(v)];
      exact_E += e;
      E_volume += m.youngs_modulus[static_cast<std::size_t>(v)] * vv;
    }
  quadrature::Moments total, total_E;
  double volume = 0.0, sample_E_volume = 0.0;
  for (const quadrature::Sample& s : samples.samples) {
    volume += s.volume;
    total += shifted_moments(s.moments, s.volume, centroid - s.position);
    total_E += shifted_moments(s.youngs_modulus_moments, s.youngs_modulus * s.volume, centroid - s.position);
    sample_E_volume += s.youngs_modulus * s.volume;
    EXPECT_LT(s.moments.first.norm(), 1e-12 * s.volume * grid.spacing.norm()) << "p_s is not the centroid";
    EXPECT_NEAR((s.moments.second - s.moments.second.transpose()).norm(), 0.0, 1e-14 * s.moments.second.norm());
  }
  // Round-off of sums of ~1e3..1e5 terms of similar magnitude: relative 1e-11 is ample.
  EXPECT_NEAR(volume, inside * vv, 1e-12 * inside * vv);
  const double first_scale = inside * vv * (grid.upper() - grid.origin).norm();
  const double second_scale = exact.second.norm();
  EXPECT_NEAR((total.first - exact.first).norm(), 0.0, 1e-11 * first_scale);
  EXPECT_NEAR((total.second - exact.second).norm(), 0.0, 1e-11 * second_scale);
  EXPECT_NEAR(sample_E_volume, E_volume, 1e-11 * E_volume);
  EXPECT_NEAR((total_E.second - exact_E.second).norm(), 0.0, 1e-11 * exact_E.second.norm());
  EXPECT_NEAR((total_E.first - exact_E.first).norm(), 0.0, 1e-11 * E_volume * (grid.upper() - grid.origin).norm());
}

/// Σw = 1, Σ∇w = 0, Σ∇²w = 0 and w >= 0 at every sample.
inline void expect_partition_of_unity(const quadrature::Samples& samples) {
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const quadrature::Sample& s = samples.samples[i];
    ASSERT_FALSE(s.influences.empty()) << "sample " << i;
    double w = 0.0;
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    double H_scale = 0.0;
    for (const shape_functions::Influence& f : s.influences) {
      EXPECT_GE(f.weight, 0.0) << "sample " << i;
      w += f.weight;
      g += f.gradient;
      H += f.hessian;
      H_scale = std::max(H_scale, f.hessian.norm());
    }
    EXPECT_NEAR(w, 1.0, 1e-10) << "sample " << i;
    EXPECT_NEAR(g.norm(), 0.0, 1e-10) << "sample " << i; // |∇w| ~ 1e2 /m: round-off ~1e-14
    EXPECT_NEAR(H.norm(), 0.0, 1e-10 * std::max(1.0, H_scale)) << "sample " << i;
  }
}

} // namespace framesim::testing

#pragma once
// Small material images and frames built directly (no scene file) for the shape-function tests.
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

#include "framesim/material/material_image.hpp"
#include "framesim/placement/frame.hpp"

namespace framesim::testing {

/// A bar of nx × ny × nz voxels of size h along x; E(i) by voxel column i; label = segment index from `label_of`.
inline material::MaterialImage bar(int nx, int ny, int nz, double h, const std::function<double(int)>& E_of,
                                   const std::function<int(int)>& label_of) {
  geometry::VoxelGrid grid;
  grid.dims = {nx, ny, nz};
  grid.spacing = Eigen::Vector3d::Constant(h);
  auto m = material::MaterialImage::empty(grid);
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const int i = grid.coords(v).x();
    m.inside[static_cast<std::size_t>(v)] = 1;
    m.youngs_modulus[static_cast<std::size_t>(v)] = E_of(i);
    m.poisson_ratio[static_cast<std::size_t>(v)] = 0.3;
    m.density[static_cast<std::size_t>(v)] = 1000.0;
    m.label[static_cast<std::size_t>(v)] = label_of(i);
  }
  return m;
}

/// A frame sourced on the region of all voxels of column i = `column` (as a REGION user frame would be: those
/// voxels are rigid for the shape functions).
inline placement::Frame column_frame(const material::MaterialImage& m, int column) {
  placement::Frame f;
  f.user = true;
  f.source = placement::FrameSource::Kind::REGION;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::int64_t v = 0; v < m.grid.voxel_count(); ++v)
    if (m.grid.coords(v).x() == column) {
      f.seed_voxels.push_back(v);
      sum += m.grid.centre(v);
    }
  f.rest_position = sum / static_cast<double>(f.seed_voxels.size());
  return f;
}

/// A frame at a single voxel.
inline placement::Frame voxel_frame(const material::MaterialImage& m, std::int64_t v) {
  placement::Frame f;
  f.seed_voxels = {v};
  f.rest_position = m.grid.centre(v);
  return f;
}

/// A random heterogeneous object: a block of n³ voxels (some corners carved out) with a few spheres of random
/// stiffness (E ratio up to 1e3), and `frame_count` frames on distinct random inside voxels.
struct RandomScene {
  material::MaterialImage material;
  std::vector<placement::Frame> frames;
};

inline RandomScene random_scene(std::uint64_t seed, int n = 14, int frame_count = 7) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  geometry::VoxelGrid grid;
  grid.dims = {n, n - 2, n - 4};
  grid.spacing = {0.01, 0.012, 0.009};
  grid.origin = {-0.05, 0.02, 0.1};
  RandomScene s;
  s.material = material::MaterialImage::empty(grid);
  struct Sphere {
    Eigen::Vector3d c;
    double r, E;
  };
  std::vector<Sphere> spheres;
  const Eigen::Vector3d size = grid.upper() - grid.origin;
  for (int i = 0; i < 3; ++i)
    spheres.push_back({grid.origin + Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).cwiseProduct(size),
                       0.15 * size.minCoeff() + 0.2 * unit(rng) * size.minCoeff(), 1e4 * std::pow(1e3, unit(rng))});
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const Eigen::Vector3i ijk = grid.coords(v);
    // carve one corner to make the object non-convex
    if (ijk.x() > n / 2 && ijk.y() > (n - 2) / 2 && ijk.z() < (n - 4) / 3)
      continue;
    const auto u = static_cast<std::size_t>(v);
    s.material.inside[u] = 1;
    s.material.youngs_modulus[u] = 1e4;
    s.material.poisson_ratio[u] = 0.3;
    s.material.density[u] = 1000.0;
    s.material.label[u] = 0;
    for (std::size_t k = 0; k < spheres.size(); ++k)
      if ((grid.centre(v) - spheres[k].c).norm() < spheres[k].r) {
        s.material.youngs_modulus[u] = spheres[k].E;
        s.material.label[u] = static_cast<std::int32_t>(k) + 1;
      }
  }
  std::vector<std::int64_t> inside;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v)
    if (s.material.inside[static_cast<std::size_t>(v)])
      inside.push_back(v);
  std::shuffle(inside.begin(), inside.end(), rng);
  for (int i = 0; i < frame_count; ++i)
    s.frames.push_back(voxel_frame(s.material, inside[static_cast<std::size_t>(i)]));
  return s;
}

} // namespace framesim::testing

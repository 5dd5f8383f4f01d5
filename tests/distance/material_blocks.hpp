#pragma once
/// Small material images for the distance and sampling tests, built directly (no scene loader).
#include <functional>

#include "framesim/material/material_image.hpp"

namespace framesim::testing {

/// A grid of `dims` voxels of size `spacing` (metres) at the origin.
inline geometry::VoxelGrid grid_of(const Eigen::Vector3i& dims,
                                   const Eigen::Vector3d& spacing = Eigen::Vector3d::Ones()) {
  geometry::VoxelGrid grid;
  grid.dims = dims;
  grid.spacing = spacing;
  return grid;
}

/// A material image on `grid` where voxel (i, j, k) is inside with Young's modulus E(i, j, k) pascals when
/// E > 0 and outside when E(i, j, k) == 0. Inside voxels get ν = 0.3, ρ = 1000 kg/m³, label 0.
inline material::MaterialImage material_of(const geometry::VoxelGrid& grid,
                                           const std::function<double(const Eigen::Vector3i&)>& youngs_modulus) {
  material::MaterialImage m = material::MaterialImage::empty(grid);
  m.label_names = {"material"};
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const double e = youngs_modulus(grid.coords(v));
    if (e == 0.0)
      continue;
    const auto i = static_cast<std::size_t>(v);
    m.inside[i] = 1;
    m.youngs_modulus[i] = e;
    m.poisson_ratio[i] = 0.3;
    m.density[i] = 1000.0;
    m.label[i] = 0;
  }
  return m;
}

/// A homogeneous block filling the whole grid.
inline material::MaterialImage homogeneous_block(const geometry::VoxelGrid& grid, double youngs_modulus = 1e6) {
  return material_of(grid, [=](const Eigen::Vector3i&) { return youngs_modulus; });
}

} // namespace framesim::testing

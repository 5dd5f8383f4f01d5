#pragma once
/// Small material images for the FEM tests: a box of voxels, homogeneous or with random E and ν per voxel.
#include <cmath>
#include <random>

#include <Eigen/Core>

#include "framesim/material/material_image.hpp"

namespace framesim::testing {

/// A box of `dims` voxels of edge `h`; with `seed` != 0 random E in [1e4, 1e7] Pa and ν in {0, 0.3, 0.45} per
/// voxel and one outside voxel in a corner, otherwise homogeneous (E 1e6 Pa, ν 0.3).
inline material::MaterialImage box_material(const Eigen::Vector3i& dims, double h, unsigned seed = 0) {
  geometry::VoxelGrid grid;
  grid.dims = dims;
  grid.spacing = Eigen::Vector3d::Constant(h);
  grid.origin = Eigen::Vector3d(0.1, -0.2, 0.05);
  material::MaterialImage m = material::MaterialImage::empty(grid);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> exponent(4.0, 7.0);
  std::uniform_int_distribution<int> pick(0, 2);
  const double nus[3] = {0.0, 0.3, 0.45};
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const auto u = static_cast<std::size_t>(v);
    const Eigen::Vector3i ijk = grid.coords(v);
    if (seed != 0 && ijk.x() == dims.x() - 1 && ijk.y() == 0 && ijk.z() == 0)
      continue; // an outside corner voxel
    m.inside[u] = 1;
    m.youngs_modulus[u] = seed != 0 ? std::pow(10.0, exponent(rng)) : 1e6;
    m.poisson_ratio[u] = seed != 0 ? nus[pick(rng)] : 0.3;
    m.density[u] = 1000.0;
    m.label[u] = 0;
  }
  return m;
}

} // namespace framesim::testing

#include "framesim/quadrature/voxel_sample.hpp"

#include "framesim/core/error.hpp"

namespace framesim::quadrature {

Sample voxel_sample(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf,
                    std::int64_t voxel) {
  const auto u = static_cast<std::size_t>(voxel);
  FRAMESIM_DCHECK(material.inside[u] != 0, "voxel_sample: voxel {} is outside", voxel);
  const geometry::VoxelGrid& grid = material.grid;
  Sample s;
  s.position = grid.centre(voxel);
  s.volume = grid.voxel_volume();
  s.moments = cuboid_moments(Eigen::Vector3d::Zero(), grid.spacing);
  s.youngs_modulus = material.youngs_modulus[u];
  s.poisson_ratio = material.poisson_ratio[u];
  s.density = material.density[u];
  s.youngs_modulus_moments = s.moments;
  s.youngs_modulus_moments *= s.youngs_modulus;
  s.label = material.label[u];
  s.influences = sf.at(voxel);
  s.voxel = voxel;
  s.voxel_count = 1;
  return s;
}

} // namespace framesim::quadrature

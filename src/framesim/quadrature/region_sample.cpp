#include "framesim/quadrature/region_sample.hpp"

#include <limits>

#include "framesim/core/error.hpp"
#include "framesim/quadrature/region_fit.hpp"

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

Sample region_sample(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf,
                     std::span<const std::int64_t> voxels, int fit_order) {
  FRAMESIM_CHECK(!voxels.empty(), "region_sample: empty region");
  const geometry::VoxelGrid& grid = material.grid;
  const double voxel_volume = grid.voxel_volume();
  const auto n = static_cast<double>(voxels.size());
  Sample s;
  s.label = material.label[static_cast<std::size_t>(voxels.front())];

  // Centroid relative to the first voxel, which keeps the sum's round-off at the region's scale.
  const Eigen::Vector3d anchor = grid.centre(voxels.front());
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  for (std::int64_t v : voxels) {
    const auto u = static_cast<std::size_t>(v);
    FRAMESIM_CHECK(material.inside[u] != 0, "region_sample: voxel {} is outside", v);
    FRAMESIM_CHECK(material.label[u] == s.label, "region_sample: voxel {} has label {}, the region label {}", v,
                   material.label[u], s.label);
    offset += grid.centre(v) - anchor;
    s.youngs_modulus += material.youngs_modulus[u];
    s.poisson_ratio += material.poisson_ratio[u];
    s.density += material.density[u];
  }
  s.position = anchor + offset / n;
  s.youngs_modulus /= n;
  s.poisson_ratio /= n;
  s.density /= n;
  s.volume = n * voxel_volume;
  s.voxel_count = static_cast<std::int64_t>(voxels.size());

  double nearest = std::numeric_limits<double>::infinity();
  for (std::int64_t v : voxels) {
    const Eigen::Vector3d d = grid.centre(v) - s.position;
    const Moments m = cuboid_moments(d, grid.spacing);
    s.moments += m;
    Moments e = m;
    e *= material.youngs_modulus[static_cast<std::size_t>(v)];
    s.youngs_modulus_moments += e;
    const double d2 = d.squaredNorm();
    if (d2 < nearest || (d2 == nearest && v < s.voxel)) {
      nearest = d2;
      s.voxel = v;
    }
  }

  RegionFit fit = fit_region(sf, voxels, s.position, fit_order);
  s.influences = std::move(fit.influences);
  s.fit_error = fit.linear_error;
  s.fit_order = fit.order;
  return s;
}

} // namespace framesim::quadrature

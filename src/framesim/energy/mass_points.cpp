#include "framesim/energy/mass_points.hpp"

#include "framesim/core/error.hpp"

namespace framesim::energy {

MassPoints mass_points(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf) {
  FRAMESIM_CHECK(material.grid.dims == sf.grid.dims && material.grid.spacing == sf.grid.spacing &&
                     material.grid.origin == sf.grid.origin,
                 "material and shape functions have different grids");
  MassPoints out;
  const double volume = material.grid.voxel_volume();
  for (std::int64_t v = 0; v < material.grid.voxel_count(); ++v) {
    const auto u = static_cast<std::size_t>(v);
    if (!material.inside[u])
      continue;
    kinematics::PointInfluences p{material.grid.centre(v), sf.at(v)};
    FRAMESIM_CHECK(!p.influences.empty(), "inside voxel {} has no influence", v);
    out.points.push_back(std::move(p));
    out.masses.push_back(material.density[u] * volume);
    out.volumes.push_back(volume);
    out.voxels.push_back(v);
  }
  return out;
}

} // namespace framesim::energy

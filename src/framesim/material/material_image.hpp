#pragma once
/// The material image: per-voxel Young's modulus, Poisson ratio, density, inside mask and material label.
#include <cstdint>
#include <string>
#include <vector>

#include "framesim/geometry/voxel_grid.hpp"

namespace framesim::material {

/// Material properties per voxel of `grid`. All vectors have grid.voxel_count() entries, indexed by the
/// grid's linear voxel index. Outside voxels (inside[v] == 0) have E = ν = ρ = 0 and label -1.
///
/// `label` identifies the material region a voxel belongs to (the index of the scene material that set it).
/// Two neighbouring voxels with different labels may have a jump in E: stages that fit or average
/// (weight gradients, integration regions) must not straddle a label change.
struct MaterialImage {
  geometry::VoxelGrid grid;
  std::vector<double> youngs_modulus;   ///< E, pascals, > 0 inside
  std::vector<double> poisson_ratio;    ///< ν, dimensionless, 0 <= ν < 0.5 inside
  std::vector<double> density;          ///< ρ, kg/m³, > 0 inside
  std::vector<std::uint8_t> inside;     ///< 1 where the voxel belongs to the object
  std::vector<std::int32_t> label;      ///< material index, -1 outside
  std::vector<std::string> label_names; ///< name of each label (the scene material names)

  /// An all-outside image of the given grid.
  static MaterialImage empty(const geometry::VoxelGrid& grid) {
    MaterialImage m;
    m.grid = grid;
    const auto n = static_cast<std::size_t>(grid.voxel_count());
    m.youngs_modulus.assign(n, 0.0);
    m.poisson_ratio.assign(n, 0.0);
    m.density.assign(n, 0.0);
    m.inside.assign(n, 0);
    m.label.assign(n, -1);
    return m;
  }
  /// Number of inside voxels.
  [[nodiscard]] std::int64_t inside_count() const {
    std::int64_t n = 0;
    for (auto v : inside)
      n += v != 0;
    return n;
  }
};

} // namespace framesim::material

#pragma once
/// A scalar field on a voxel grid, as read from an image file.
#include <vector>

#include "framesim/geometry/voxel_grid.hpp"

namespace framesim::io {

/// One value per voxel of `grid`, indexed by the grid's linear voxel index (x fastest).
/// Readers convert any stored scalar type (uint8 labels, int16 CT numbers, float) to double.
struct ScalarImage {
  geometry::VoxelGrid grid;
  std::vector<double> values; ///< grid.voxel_count() entries; units as stored in the file
};

} // namespace framesim::io

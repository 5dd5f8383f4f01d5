#pragma once
/// One step of discrete Lloyd relaxation of the automatic frames on their Voronoi cells.
#include <cstdint>
#include <span>
#include <vector>

#include "framesim/geometry/voxel_grid.hpp"
#include "framesim/placement/frame.hpp"

namespace framesim::placement {

/// What one Lloyd step did.
struct LloydStep {
  int moved = 0;                          ///< automatic frames that changed voxel
  double max_move = 0.0;                  ///< largest displacement of a frame, metres
  std::vector<std::int32_t> moved_frames; ///< indices of the frames that moved, increasing
};

/// Moves every automatic frame (user == false, one seed voxel) to the inside voxel of its Voronoi cell closest
/// (Euclidean) to the cell's voxel-centre centroid, weighted by `density` (#voxels, > 0; empty: unweighted),
/// unless another frame occupies it (then the frame stays). User frames never move. Ties go to the lowest voxel
/// index.
/// @param grid           the voxel grid
/// @param labels         #voxels Voronoi labels (frame indices; -1 unreached/outside) of `frames`
/// @param inside_voxels  the inside voxel indices in increasing order
/// @param frames         updated in place (seed_voxels and rest_position of moved frames)
LloydStep lloyd_step(const geometry::VoxelGrid& grid, std::span<const std::int32_t> labels,
                     std::span<const std::int64_t> inside_voxels, std::vector<Frame>& frames,
                     std::span<const double> density = {});

} // namespace framesim::placement

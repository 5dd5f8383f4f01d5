#include "framesim/shape_functions/rigid_regions.hpp"

#include <algorithm>
#include <limits>

#include "framesim/core/error.hpp"

namespace framesim::shape_functions {

std::vector<std::int32_t> rigid_region_owners(const geometry::VoxelGrid& grid,
                                              std::span<const placement::Frame> frames) {
  const std::int64_t n = grid.voxel_count();
  std::vector<std::int32_t> owners(static_cast<std::size_t>(n), -1);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].source != placement::FrameSource::Kind::REGION)
      continue;
    for (const std::int64_t v : frames[i].seed_voxels) {
      FRAMESIM_CHECK(v >= 0 && v < n, "frame {} has seed voxel {} outside the grid of {} voxels", i, v, n);
      owners[static_cast<std::size_t>(v)] = static_cast<std::int32_t>(i);
    }
  }
  return owners;
}

void make_regions_rigid(std::span<const std::int32_t> owners, std::span<double> slowness) {
  FRAMESIM_CHECK(owners.size() == slowness.size(), "{} rigid owners for {} slowness values", owners.size(),
                 slowness.size());
  double smallest = std::numeric_limits<double>::infinity();
  for (const double s : slowness)
    if (s > 0.0)
      smallest = std::min(smallest, s);
  if (!(smallest < std::numeric_limits<double>::infinity()))
    return; // nothing inside
  for (std::size_t v = 0; v < owners.size(); ++v)
    if (owners[v] >= 0 && slowness[v] > 0.0)
      slowness[v] = RIGID_SLOWNESS_FACTOR * smallest;
}

} // namespace framesim::shape_functions

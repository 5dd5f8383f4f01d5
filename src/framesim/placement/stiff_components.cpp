#include "framesim/placement/stiff_components.hpp"

#include <algorithm>
#include <limits>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"

namespace framesim::placement {

std::vector<FrameSource> stiff_components(const material::MaterialImage& material, const StiffComponentOptions& options,
                                          std::span<const std::uint8_t> taken) {
  const geometry::VoxelGrid& grid = material.grid;
  const std::int64_t n = grid.voxel_count();
  FRAMESIM_CHECK(taken.empty() || static_cast<std::int64_t>(taken.size()) == n, "{} taken flags for {} voxels",
                 taken.size(), n);
  double softest = std::numeric_limits<double>::infinity();
  for (std::int64_t v = 0; v < n; ++v)
    if (material.inside[static_cast<std::size_t>(v)] != 0)
      softest = std::min(softest, material.youngs_modulus[static_cast<std::size_t>(v)]);
  std::vector<FrameSource> out;
  if (!(softest < std::numeric_limits<double>::infinity()))
    return out;
  const double threshold = options.stiffness_ratio * softest;
  const auto stiff = [&](std::int64_t v) {
    const auto i = static_cast<std::size_t>(v);
    return material.inside[i] != 0 && material.youngs_modulus[i] >= threshold && (taken.empty() || taken[i] == 0);
  };
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(n), 0);
  std::vector<std::int64_t> stack;
  std::int64_t small = 0;
  for (std::int64_t start = 0; start < n; ++start) {
    if (seen[static_cast<std::size_t>(start)] != 0 || !stiff(start))
      continue;
    FrameSource source;
    source.kind = FrameSource::Kind::VOXELS;
    source.motion = FrameMotion::RIGID;
    seen[static_cast<std::size_t>(start)] = 1;
    stack.assign(1, start);
    Eigen::AlignedBox3d box;
    while (!stack.empty()) {
      const std::int64_t v = stack.back();
      stack.pop_back();
      source.voxels.push_back(v);
      box.extend(grid.centre(v));
      const Eigen::Vector3i ijk = grid.coords(v);
      for (int axis = 0; axis < 3; ++axis)
        for (const int step : {-1, 1}) {
          Eigen::Vector3i next = ijk;
          next[axis] += step;
          if (next[axis] < 0 || next[axis] >= grid.dims[axis])
            continue;
          const std::int64_t w = grid.index(next);
          if (seen[static_cast<std::size_t>(w)] == 0 && stiff(w)) {
            seen[static_cast<std::size_t>(w)] = 1;
            stack.push_back(w);
          }
        }
    }
    if (static_cast<std::int64_t>(source.voxels.size()) < options.min_voxels) {
      ++small;
      continue;
    }
    std::sort(source.voxels.begin(), source.voxels.end());
    source.box = box;
    source.name = fmt::format("rigid_{}", out.size());
    source.where = options.where;
    out.push_back(std::move(source));
  }
  if (out.empty())
    logger().warn("{}: no stiff component of {} or more voxels (E >= {:g} x the softest E = {:g} Pa); every frame "
                  "stays deformable",
                  options.where, options.min_voxels, options.stiffness_ratio, softest);
  else
    logger().info("rigid components: {} ({} smaller left deformable), E >= {:g} Pa", out.size(), small, threshold);
  return out;
}

} // namespace framesim::placement

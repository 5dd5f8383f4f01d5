/// resolve_frame_source(): user frame sources (points, boxes) to voxels.
#include <algorithm>
#include <cmath>
#include <limits>

#include "framesim/core/error.hpp"
#include "framesim/placement/frame_placement.hpp"

namespace framesim::placement {

namespace {

std::string describe(const FrameSource& source) {
  const std::string name = source.name.empty() ? std::string("frame") : fmt::format("frame '{}'", source.name);
  return source.where.empty() ? name : fmt::format("{}: {}", source.where, name);
}

/// Inclusive voxel index range [lo, hi] covering [a, b] (metres), clamped to the grid; empty when lo > hi.
void voxel_range(const geometry::VoxelGrid& grid, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                 Eigen::Vector3i& lo, Eigen::Vector3i& hi) {
  for (int axis = 0; axis < 3; ++axis) {
    const double l = std::floor((a[axis] - grid.origin[axis]) / grid.spacing[axis]);
    const double h = std::floor((b[axis] - grid.origin[axis]) / grid.spacing[axis]);
    lo[axis] = static_cast<int>(std::clamp(l, 0.0, static_cast<double>(grid.dims[axis])));
    hi[axis] = static_cast<int>(std::clamp(h, -1.0, static_cast<double>(grid.dims[axis] - 1)));
  }
}

Frame resolve_point(const material::MaterialImage& material, const FrameSource& source) {
  const geometry::VoxelGrid& grid = material.grid;
  Frame frame;
  frame.user = true;
  frame.name = source.name;
  const Eigen::Vector3d& p = source.point;
  if (!p.allFinite())
    throw InputError(fmt::format("{}: point ({}, {}, {}) m is not finite", describe(source), p.x(), p.y(), p.z()));
  if (const auto v = grid.find_voxel(p); v && material.inside[static_cast<std::size_t>(*v)] != 0) {
    frame.seed_voxels = {*v};
    frame.rest_position = grid.centre(*v);
    return frame;
  }
  // Not in an inside voxel (e.g. exactly on the surface): take the nearest inside voxel centre within one
  // voxel diagonal; ties go to the lowest voxel index.
  const double reach = grid.spacing.norm();
  Eigen::Vector3i lo, hi;
  voxel_range(grid, p.array() - reach, p.array() + reach, lo, hi);
  double best = std::numeric_limits<double>::infinity();
  std::int64_t best_voxel = -1;
  for (int k = lo.z(); k <= hi.z(); ++k)
    for (int j = lo.y(); j <= hi.y(); ++j)
      for (int i = lo.x(); i <= hi.x(); ++i) {
        const std::int64_t v = grid.index({i, j, k});
        if (material.inside[static_cast<std::size_t>(v)] == 0)
          continue;
        const double dist = (grid.centre(v) - p).norm();
        if (dist <= reach && dist < best) {
          best = dist;
          best_voxel = v;
        }
      }
  if (best_voxel < 0)
    throw InputError(fmt::format("{}: point ({}, {}, {}) m is outside the object (no inside voxel centre within "
                                 "one voxel diagonal, {} m); move it into the material",
                                 describe(source), p.x(), p.y(), p.z(), reach));
  frame.seed_voxels = {best_voxel};
  frame.rest_position = grid.centre(best_voxel);
  return frame;
}

Frame resolve_region(const material::MaterialImage& material, const FrameSource& source) {
  const geometry::VoxelGrid& grid = material.grid;
  Frame frame;
  frame.user = true;
  frame.source = FrameSource::Kind::REGION;
  frame.name = source.name;
  const Eigen::AlignedBox3d& box = source.box;
  if (box.min().hasNaN() || box.max().hasNaN())
    throw InputError(fmt::format("{}: region box has a NaN coordinate", describe(source)));
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  if (!box.isEmpty()) {
    Eigen::Vector3i lo, hi;
    voxel_range(grid, box.min(), box.max(), lo, hi);
    for (int k = lo.z(); k <= hi.z(); ++k)
      for (int j = lo.y(); j <= hi.y(); ++j)
        for (int i = lo.x(); i <= hi.x(); ++i) {
          const std::int64_t v = grid.index({i, j, k});
          const Eigen::Vector3d c = grid.centre(v);
          if (material.inside[static_cast<std::size_t>(v)] == 0 || !box.contains(c))
            continue;
          frame.seed_voxels.push_back(v);
          sum += c;
        }
  }
  // Voxels added to the region (stiff material attached to it, model::frame_sources), beyond the box's.
  if (!source.voxels.empty()) {
    std::vector<std::int64_t> extra = source.voxels;
    std::sort(extra.begin(), extra.end());
    std::vector<std::int64_t> in_box = frame.seed_voxels;
    std::sort(in_box.begin(), in_box.end());
    for (const std::int64_t v : extra)
      if (v >= 0 && v < grid.voxel_count() && material.inside[static_cast<std::size_t>(v)] != 0 &&
          !std::binary_search(in_box.begin(), in_box.end(), v)) {
        frame.seed_voxels.push_back(v);
        sum += grid.centre(v);
      }
  }
  if (!frame.seed_voxels.empty())
    frame.rest_position = sum / static_cast<double>(frame.seed_voxels.size());
  if (frame.seed_voxels.empty())
    throw InputError(fmt::format("{}: region box [{}, {}, {}] to [{}, {}, {}] m contains no inside voxel centre; "
                                 "it must overlap the object",
                                 describe(source), box.min().x(), box.min().y(), box.min().z(), box.max().x(),
                                 box.max().y(), box.max().z()));
  return frame;
}

Frame resolve_voxels(const material::MaterialImage& material, const FrameSource& source) {
  Frame frame;
  frame.user = true;
  frame.source = FrameSource::Kind::REGION;
  frame.name = source.name;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const std::int64_t v : source.voxels) {
    if (v < 0 || v >= material.grid.voxel_count() || material.inside[static_cast<std::size_t>(v)] == 0)
      throw InputError(fmt::format("{}: voxel {} is not an inside voxel of the object", describe(source), v));
    frame.seed_voxels.push_back(v);
    sum += material.grid.centre(v);
  }
  if (frame.seed_voxels.empty())
    throw InputError(fmt::format("{}: the frame's voxel set is empty", describe(source)));
  frame.rest_position = sum / static_cast<double>(frame.seed_voxels.size());
  return frame;
}

} // namespace

Frame resolve_frame_source(const material::MaterialImage& material, const FrameSource& source) {
  Frame frame;
  switch (source.kind) {
  case FrameSource::Kind::POINT:
    frame = resolve_point(material, source);
    break;
  case FrameSource::Kind::REGION:
    frame = resolve_region(material, source);
    break;
  case FrameSource::Kind::VOXELS:
    frame = resolve_voxels(material, source);
    break;
  }
  frame.motion = source.motion;
  return frame;
}

} // namespace framesim::placement

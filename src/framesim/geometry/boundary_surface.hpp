#pragma once
/// The boundary surface of a voxel object: the faces between inside and outside voxels, as a quad mesh.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "framesim/geometry/voxel_grid.hpp"

namespace framesim::geometry {

/// A closed quad mesh on the voxel corners (rest configuration) bounding the inside voxels.
struct BoundarySurface {
  std::vector<Eigen::Vector3d> vertices;          ///< #vertices voxel corners, metres (each corner once)
  std::vector<std::array<std::int32_t, 4>> quads; ///< #quads vertex indices, counter-clockwise seen from outside
  std::vector<std::int64_t> quad_voxel;           ///< #quads the inside voxel each face belongs to
  std::vector<std::int8_t> quad_normal;           ///< #quads outward normal: 2·axis + (1 if +e_axis else 0)
  [[nodiscard]] std::size_t size() const { return quads.size(); }
  /// Outward unit normal of quad `q` (rest configuration).
  [[nodiscard]] Eigen::Vector3d normal(std::size_t q) const {
    Eigen::Vector3d n = Eigen::Vector3d::Zero();
    n[quad_normal[q] / 2] = (quad_normal[q] % 2) != 0 ? 1.0 : -1.0;
    return n;
  }
  /// Centre of quad `q`, metres.
  [[nodiscard]] Eigen::Vector3d centre(std::size_t q) const {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::int32_t v : quads[q])
      c += vertices[static_cast<std::size_t>(v)];
    return 0.25 * c;
  }
};

/// Every face shared by an inside voxel and an outside voxel (or the grid's border) of `grid`, oriented outward,
/// in increasing voxel order then face order (−x, +x, −y, +y, −z, +z). `inside`: grid.voxel_count() flags.
/// The mesh is watertight (every edge is shared by an even number of quads) and its enclosed volume is the
/// inside volume. Cost O(#voxels).
BoundarySurface boundary_surface(const VoxelGrid& grid, std::span<const std::uint8_t> inside);

} // namespace framesim::geometry

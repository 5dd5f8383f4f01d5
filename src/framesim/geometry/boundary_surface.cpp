#include "framesim/geometry/boundary_surface.hpp"

#include <unordered_map>

#include "framesim/core/error.hpp"

namespace framesim::geometry {

namespace {

/// Corner offsets (in voxel units) of the face of normal `face` (2·axis + positive), ordered so that the quad is
/// counter-clockwise seen from outside (right-handed with the outward normal).
std::array<Eigen::Vector3i, 4> face_corners(int face) {
  const int axis = face / 2;
  const bool positive = (face % 2) != 0;
  const int u = (axis + 1) % 3;
  const int v = (axis + 2) % 3;
  Eigen::Vector3i base = Eigen::Vector3i::Zero();
  base[axis] = positive ? 1 : 0;
  Eigen::Vector3i du = Eigen::Vector3i::Zero();
  du[u] = 1;
  Eigen::Vector3i dv = Eigen::Vector3i::Zero();
  dv[v] = 1;
  // e_u × e_v = e_axis: (0, u, u+v, v) is counter-clockwise about +e_axis.
  if (positive)
    return {base, base + du, base + du + dv, base + dv};
  return {base, base + dv, base + du + dv, base + du};
}

} // namespace

BoundarySurface boundary_surface(const VoxelGrid& grid, std::span<const std::uint8_t> inside) {
  FRAMESIM_CHECK(static_cast<std::int64_t>(inside.size()) == grid.voxel_count(), "inside has {} flags for {} voxels",
                 inside.size(), grid.voxel_count());
  BoundarySurface out;
  const Eigen::Vector3i corner_dims = grid.dims + Eigen::Vector3i::Ones();
  std::unordered_map<std::int64_t, std::int32_t> corner_vertex;
  const auto vertex = [&](const Eigen::Vector3i& corner) {
    const std::int64_t key =
        corner.x() + std::int64_t{corner_dims.x()} * (corner.y() + std::int64_t{corner_dims.y()} * corner.z());
    const auto [it, added] = corner_vertex.try_emplace(key, static_cast<std::int32_t>(out.vertices.size()));
    if (added)
      out.vertices.push_back(grid.origin + corner.cast<double>().cwiseProduct(grid.spacing));
    return it->second;
  };
  const auto is_inside = [&](const Eigen::Vector3i& ijk) {
    return grid.contains(ijk) && inside[static_cast<std::size_t>(grid.index(ijk))] != 0;
  };
  for (std::int64_t voxel = 0; voxel < grid.voxel_count(); ++voxel) {
    if (inside[static_cast<std::size_t>(voxel)] == 0)
      continue;
    const Eigen::Vector3i ijk = grid.coords(voxel);
    for (int face = 0; face < 6; ++face) {
      Eigen::Vector3i neighbour = ijk;
      neighbour[face / 2] += (face % 2) != 0 ? 1 : -1;
      if (is_inside(neighbour))
        continue;
      std::array<std::int32_t, 4> quad{};
      const auto corners = face_corners(face);
      for (int c = 0; c < 4; ++c)
        quad[static_cast<std::size_t>(c)] = vertex(ijk + corners[static_cast<std::size_t>(c)]);
      out.quads.push_back(quad);
      out.quad_voxel.push_back(voxel);
      out.quad_normal.push_back(static_cast<std::int8_t>(face));
    }
  }
  FRAMESIM_CHECK(out.vertices.size() < (std::size_t{1} << 31), "{} surface vertices exceed Int32 indices",
                 out.vertices.size());
  return out;
}

} // namespace framesim::geometry

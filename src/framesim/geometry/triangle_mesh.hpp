#pragma once
/// A triangle surface mesh as a plain value: what mesh readers produce, voxelisation consumes and embedded output
/// meshes carry (docs/design/008-geometry-input.md).
#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace framesim::geometry {

/// Vertices (metres) and triangles (three vertex indices each, counter-clockwise seen from outside for a closed
/// surface, so normals point out). No other invariant: a mesh may be open, non-manifold or self-intersecting;
/// stages that need more check it (image/mesh_topology.hpp).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<std::int32_t, 3>> triangles;

  [[nodiscard]] std::size_t vertex_count() const { return vertices.size(); }
  [[nodiscard]] std::size_t triangle_count() const { return triangles.size(); }
  /// Bounding box of the vertices (empty box when there are none).
  [[nodiscard]] Eigen::AlignedBox3d bounds() const {
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& v : vertices)
      box.extend(v);
    return box;
  }
};

/// The mesh with every vertex mapped by `transform` (metres in, metres out). When the linear part has a negative
/// determinant (a reflection) the triangles are reversed so that normals still point out of a closed mesh.
[[nodiscard]] inline TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Affine3d& transform) {
  TriangleMesh out;
  out.vertices.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices)
    out.vertices.emplace_back(transform * v);
  out.triangles = mesh.triangles;
  if (transform.linear().determinant() < 0.0)
    for (auto& t : out.triangles)
      std::swap(t[1], t[2]);
  return out;
}

} // namespace framesim::geometry

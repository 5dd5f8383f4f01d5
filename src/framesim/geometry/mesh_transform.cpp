#include "framesim/geometry/mesh_transform.hpp"

#include <utility>

namespace framesim::geometry {

TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Affine3d& transform) {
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

Eigen::AlignedBox3d transformed_bounds(const TriangleMesh& mesh, const Eigen::Affine3d& transform) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : mesh.vertices)
    box.extend(transform * v);
  return box;
}

} // namespace framesim::geometry

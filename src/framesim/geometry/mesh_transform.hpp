#pragma once
/// Placing a surface mesh in the scene: an affine map applied to its vertices.
#include <Eigen/Geometry>

#include "framesim/geometry/triangle_mesh.hpp"

namespace framesim::geometry {

/// The mesh with every vertex mapped by `transform` (metres in, metres out). When the linear part has a negative
/// determinant (a reflection) the triangles are reversed so that normals still point out of a closed mesh.
[[nodiscard]] TriangleMesh transformed(const TriangleMesh& mesh, const Eigen::Affine3d& transform);

/// Bounding box of the transformed vertices (same as transformed(mesh, transform).bounds(), without the copy).
[[nodiscard]] Eigen::AlignedBox3d transformed_bounds(const TriangleMesh& mesh, const Eigen::Affine3d& transform);

} // namespace framesim::geometry

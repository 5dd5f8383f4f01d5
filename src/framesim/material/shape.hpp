#pragma once
/// Solids that scene shapes are made of: box, sphere, cylinder, surface mesh.
#include <memory>
#include <string>
#include <string_view>
#include <variant>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framesim/geometry/mesh_voxelizer.hpp"
#include "framesim/geometry/triangle_mesh.hpp"

namespace framesim::material {

/// Axis-aligned box [min, max] (metres); precondition min < max componentwise.
struct Box {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Ones();
};

/// Ball of `radius` (metres, > 0) around `centre` (metres).
struct Sphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 1.0;
};

/// Solid circular cylinder of `radius` (metres, > 0) whose axis runs from end-cap centre `a` to end-cap
/// centre `b` (metres, a != b) in any direction.
struct Cylinder {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::UnitZ();
  double radius = 1.0;
};

/// The solid a triangle surface mesh encloses (already placed in the scene: vertices in metres). Closed meshes
/// by ray parity, meshes with holes or self-intersections by the generalised winding number
/// (image/mesh_voxelizer.hpp); `mesh` is shared, so copying the shape does not copy the triangles.
struct MeshSolid {
  std::shared_ptr<const geometry::TriangleMesh> mesh;
  geometry::MeshVoxelizeMethod method = geometry::MeshVoxelizeMethod::AUTO;
  std::string file; ///< the mesh file, for messages
};

/// A closed solid: one of Box, Sphere, Cylinder, MeshSolid. Points on the surface count as inside (for a mesh:
/// within round-off either way).
class Shape {
public:
  using Variant = std::variant<Box, Sphere, Cylinder, MeshSolid>;

  Shape() = default;
  // Implicit on purpose: a box, a sphere or a cylinder is a shape.
  Shape(Box box) : m_shape(box) {}
  Shape(Sphere sphere) : m_shape(sphere) {}
  Shape(Cylinder cylinder) : m_shape(cylinder) {}
  Shape(MeshSolid mesh) : m_shape(std::move(mesh)) {}

  /// True when point `p` (metres) lies inside or on the surface. A mesh evaluates its generalised winding number
  /// (O(#triangles) per point): rasterize_shapes() voxelises meshes on the whole grid instead.
  [[nodiscard]] bool contains(const Eigen::Vector3d& p) const;
  /// Tight axis-aligned bounding box, metres.
  [[nodiscard]] Eigen::AlignedBox3d bounding_box() const;
  /// "box", "sphere", "cylinder" or "mesh".
  [[nodiscard]] std::string_view type_name() const;

  [[nodiscard]] const Variant& variant() const { return m_shape; }

private:
  Variant m_shape;
};

} // namespace framesim::material

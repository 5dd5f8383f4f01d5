// Surface meshes in a scene file: mesh shapes (/shapes/i with "type": "mesh") and embedded output meshes
// (/output/meshes/i) share the placement keys "file", "scale", "rotation", "translation".
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/geometry/triangle_mesh.hpp"
#include "framesim/io/mesh_reader.hpp"
#include "framesim/scenefile/scene_sections.hpp"

namespace framesim::scenefile {

Eigen::Affine3d read_mesh_placement(const JsonNode& node) {
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  if (const auto s = node.find("scale")) {
    scale = s->scalar_or_vector3();
    s->require((scale.array() > 0.0).all() && scale.allFinite(), "scale must be > 0 on every axis");
  }
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  if (const auto r = node.find("rotation")) {
    (void)r->vector3(); // three numbers
    const std::vector<JsonNode> angles = r->elements();
    const Eigen::Vector3d radians(angles[0].angle_degrees(), angles[1].angle_degrees(), angles[2].angle_degrees());
    // About x, then y, then z (fixed axes): R = Rz Ry Rx.
    rotation = (Eigen::AngleAxisd(radians.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(radians.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(radians.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  }
  const Eigen::Vector3d translation =
      node.has("translation") ? node.at("translation").vector3() : Eigen::Vector3d::Zero();
  Eigen::Affine3d transform = Eigen::Affine3d::Identity();
  transform.linear() = rotation * scale.asDiagonal();
  transform.translation() = translation;
  return transform;
}

std::shared_ptr<const geometry::TriangleMesh> read_placed_mesh(const JsonNode& node,
                                                               const std::filesystem::path& directory) {
  const JsonNode file = node.at("file");
  const std::string name = file.string();
  file.require(!name.empty(), "mesh file must not be empty");
  std::filesystem::path path(name);
  if (path.is_relative())
    path = (directory / path).lexically_normal();
  const Eigen::Affine3d transform = read_mesh_placement(node);
  geometry::TriangleMesh mesh;
  try {
    mesh = io::read_mesh(path);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", file.where(), e.what()));
  }
  return std::make_shared<const geometry::TriangleMesh>(geometry::transformed(mesh, transform));
}

} // namespace framesim::scenefile

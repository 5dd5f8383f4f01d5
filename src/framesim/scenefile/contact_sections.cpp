// /contact of a scene file: obstacles, collision points and the contact model's parameters.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/scenefile/scene_sections.hpp"

namespace framesim::scenefile {

namespace {

double positive(const JsonNode& node, std::string_view rule) {
  const double v = node.number();
  node.require(v > 0.0 && std::isfinite(v), rule);
  return v;
}

Eigen::Vector3d unit_vector(const JsonNode& node, std::string_view what) {
  const Eigen::Vector3d v = node.vector3();
  const double length = v.norm();
  node.require(length > 0.0 && std::isfinite(length), fmt::format("{} must be a non-zero vector", what));
  return v / length;
}

/// {"axis" (non-zero), "angle" (degrees)} as a rotation matrix; also the axis and angle (radians).
Eigen::Matrix3d read_axis_angle(const JsonNode& node, Eigen::Vector3d* axis = nullptr, double* angle = nullptr,
                                Eigen::Vector3d* origin = nullptr) {
  if (origin != nullptr)
    node.allow_keys({"axis", "angle", "origin"});
  else
    node.allow_keys({"axis", "angle"});
  const Eigen::Vector3d a = unit_vector(node.at("axis"), "rotation axis");
  const double radians = node.at("angle").angle_degrees();
  if (axis != nullptr)
    *axis = a;
  if (angle != nullptr)
    *angle = radians;
  return Eigen::AngleAxisd(radians, a).toRotationMatrix();
}

/// "motion": {"translation" (m), "rotation" {"axis", "angle" (degrees), "origin" (m; default `centre`)},
/// "ramp" (s), "velocity" (m/s)}.
contact::RigidMotion read_motion(const JsonNode& node, const Eigen::Vector3d& centre) {
  node.allow_keys({"translation", "rotation", "ramp", "velocity"});
  contact::RigidMotion motion;
  motion.origin = centre;
  if (const auto t = node.find("translation"))
    motion.translation = t->vector3();
  if (const auto v = node.find("velocity"))
    motion.velocity = v->vector3();
  if (const auto r = node.find("rotation")) {
    read_axis_angle(*r, &motion.axis, &motion.angle, &motion.origin);
    if (const auto o = r->find("origin"))
      motion.origin = o->vector3();
  }
  if (const auto ramp = node.find("ramp")) {
    motion.duration = ramp->number();
    ramp->require(motion.duration >= 0.0 && std::isfinite(motion.duration), "ramp must be >= 0 s (0 = at once)");
  }
  if (!motion.translation.allFinite() || !motion.velocity.allFinite() || !std::isfinite(motion.angle))
    node.fail_value("motion values must be finite");
  return motion;
}

ObstacleSpec read_obstacle(const JsonNode& item, std::size_t index, const std::vector<std::string>& earlier,
                           const JsonNode& list, const std::filesystem::path& directory) {
  ObstacleSpec o;
  o.where = item.where();
  const std::string type = item.at("type").choice({"plane", "sphere", "box", "capsule", "mesh"});
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  if (type == "plane") {
    item.allow_keys({"type", "name", "point", "normal", "motion", "friction"});
    o.kind = contact::ObstacleKind::PLANE;
    o.point = item.has("point") ? item.at("point").vector3() : Eigen::Vector3d::Zero();
    o.normal = unit_vector(item.at("normal"), "plane normal");
    centre = o.point;
  } else if (type == "sphere") {
    item.allow_keys({"type", "name", "centre", "radius", "motion", "friction"});
    o.kind = contact::ObstacleKind::SPHERE;
    o.centre = item.at("centre").vector3();
    o.radius = positive(item.at("radius"), "radius must be > 0 m");
    centre = o.centre;
  } else if (type == "box") {
    item.allow_keys({"type", "name", "centre", "size", "rotation", "motion", "friction"});
    o.kind = contact::ObstacleKind::BOX;
    o.centre = item.at("centre").vector3();
    const JsonNode size = item.at("size");
    const Eigen::Vector3d s = size.scalar_or_vector3();
    size.require((s.array() > 0.0).all() && s.allFinite(), "box size must be > 0 m on every axis");
    o.half_extents = 0.5 * s;
    if (const auto r = item.find("rotation"))
      o.rotation = read_axis_angle(*r);
    centre = o.centre;
  } else if (type == "capsule") {
    item.allow_keys({"type", "name", "a", "b", "radius", "motion", "friction"});
    o.kind = contact::ObstacleKind::CAPSULE;
    o.a = item.at("a").vector3();
    o.b = item.at("b").vector3();
    o.radius = positive(item.at("radius"), "radius must be > 0 m");
    centre = 0.5 * (o.a + o.b);
  } else {
    item.allow_keys({"type", "name", "file", "scale", "rotation", "translation", "cell", "motion", "friction"});
    o.kind = contact::ObstacleKind::MESH;
    o.mesh = read_placed_mesh(item, directory);
    if (o.mesh->triangles.empty())
      item.at("file").fail_value("the mesh has no triangles");
    if (const auto cell = item.find("cell"))
      o.cell = positive(*cell, "cell must be > 0 m (the signed distance grid's spacing)");
    centre = o.mesh->bounds().center();
  }
  if (const auto motion = item.find("motion"))
    o.motion = read_motion(*motion, centre);
  if (const auto mu = item.find("friction")) {
    const double v = mu->number();
    mu->require(v >= 0.0 && std::isfinite(v), "friction coefficient must be >= 0");
    o.friction = v;
  }
  const auto name_node = item.find("name");
  o.name = name_node ? name_node->string() : fmt::format("obstacle_{}", index);
  if (name_node)
    name_node->require(!o.name.empty(), "name must not be empty");
  const auto it = std::find(earlier.begin(), earlier.end(), o.name);
  if (it != earlier.end())
    (name_node ? *name_node : item)
        .fail_value(fmt::format("duplicate name \"{}\" (also {}/{})", o.name, list.pointer(), it - earlier.begin()));
  return o;
}

CollisionPointsSpec read_collision_points(const JsonNode& node) {
  node.allow_keys({"source", "subdivision", "mesh"});
  CollisionPointsSpec spec;
  if (const auto source = node.find("source"))
    spec.source = source->choice({"boundary", "mesh"}) == "mesh" ? CollisionPointsSpec::Source::MESH
                                                                 : CollisionPointsSpec::Source::BOUNDARY;
  if (const auto s = node.find("subdivision")) {
    if (spec.source != CollisionPointsSpec::Source::BOUNDARY)
      s->fail("applies only with \"source\": \"boundary\"");
    spec.subdivision = static_cast<int>(s->integer_in(1, 8));
  }
  if (const auto m = node.find("mesh")) {
    if (spec.source != CollisionPointsSpec::Source::MESH)
      m->fail("applies only with \"source\": \"mesh\"");
    spec.mesh = m->string();
  }
  return spec;
}

} // namespace

ContactSpec read_contact(const JsonNode* node, const std::filesystem::path& directory, const std::string& file,
                         bool world) {
  ContactSpec spec;
  spec.where = file + ": /contact";
  if (node == nullptr)
    return spec;
  spec.where = node->where();
  if (world)
    node->allow_keys({"obstacles", "points", "dhat", "stiffness", "friction", "friction_smoothing", "between_bodies",
                      "body_friction", "edge_edge"});
  else
    node->allow_keys({"obstacles", "points", "dhat", "stiffness", "friction", "friction_smoothing"});
  spec.between_bodies = world && node->boolean_or("between_bodies", true);
  spec.edge_edge = world && node->boolean_or("edge_edge", false);
  if (const auto d = node->find("dhat"))
    spec.dhat = positive(*d, "dhat must be > 0 m (the distance below which the barrier acts)");
  if (const auto k = node->find("stiffness"))
    spec.stiffness = positive(*k, "stiffness must be > 0 Pa/m (the barrier's pressure per unit of its derivative)");
  if (const auto mu = node->find("friction")) {
    spec.friction = mu->number();
    mu->require(spec.friction >= 0.0 && std::isfinite(spec.friction), "friction coefficient must be >= 0");
  }
  if (const auto mu = node->find("body_friction")) {
    if (mu->json().is_array()) {
      // [{"bodies": ["a", "b"], "friction": μ}, ...]: the pairs listed; body names are checked by the
      // simulation::World.
      for (const JsonNode& item : mu->elements()) {
        item.allow_keys({"bodies", "friction"});
        const std::vector<JsonNode> names = item.at("bodies").elements();
        if (names.size() != 2)
          item.at("bodies").fail_value("expected the names of two bodies, [\"a\", \"b\"]");
        BodyPairFriction pair{names[0].string(), names[1].string(), item.at("friction").number(), item.where()};
        item.at("friction")
            .require(pair.friction >= 0.0 && std::isfinite(pair.friction), "friction coefficient must be >= 0");
        if (pair.first == pair.second)
          item.at("bodies").fail_value("a body does not rub on itself: name two different bodies");
        spec.body_pair_friction.push_back(std::move(pair));
      }
    } else {
      const double v = mu->number();
      mu->require(v >= 0.0 && std::isfinite(v), "friction coefficient must be >= 0");
      spec.body_friction = v;
    }
  }
  if (const auto e = node->find("friction_smoothing"))
    spec.friction_smoothing = positive(*e, "friction_smoothing must be > 0 m (the slip per step below which "
                                           "friction sticks)");
  if (const auto p = node->find("points"))
    spec.points = read_collision_points(*p);
  if (world && !node->has("obstacles"))
    return spec;
  const JsonNode list = node->at("obstacles");
  const std::vector<JsonNode> items = list.elements();
  if (items.empty() && !world)
    list.fail("needs at least one obstacle (remove /contact for a scene without contact)");
  std::vector<std::string> names;
  for (std::size_t i = 0; i < items.size(); ++i) {
    spec.obstacles.push_back(read_obstacle(items[i], i, names, list, directory));
    names.push_back(spec.obstacles.back().name);
  }
  return spec;
}

} // namespace framesim::scenefile

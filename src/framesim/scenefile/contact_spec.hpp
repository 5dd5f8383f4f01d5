#pragma once
/// The /contact section of a scene file: obstacles, collision points and the contact model's parameters
/// (format: docs/scene-format.md "/contact"). Plain descriptions; scene/simulation.cpp builds the energy.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framesim/contact/obstacle.hpp"
#include "framesim/contact/signed_distance.hpp"
#include "framesim/geometry/triangle_mesh.hpp"

namespace framesim::scenefile {

/// One entry of /contact/obstacles.
struct ObstacleSpec {
  contact::ObstacleKind kind = contact::ObstacleKind::PLANE;
  std::string name;                                       ///< "obstacle_<i>" unless given
  Eigen::Vector3d point = Eigen::Vector3d::Zero();        ///< PLANE: a point of the plane, metres
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();      ///< PLANE: unit normal towards the free side
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();       ///< SPHERE, BOX: metres
  double radius = 0.0;                                    ///< SPHERE, CAPSULE: metres > 0
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero(); ///< BOX: half its "size", metres > 0
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity(); ///< BOX: orientation ("rotation": axis and angle)
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero(); ///< CAPSULE: axis end points, metres
  std::shared_ptr<const geometry::TriangleMesh> mesh; ///< MESH: closed surface, metres (placement applied)
  double cell = 0.0;                                  ///< MESH: signed distance grid spacing, metres (0: auto)
  contact::RigidMotion motion;                        ///< kinematic obstacles ("motion"); static by default
  std::optional<double> friction;                     ///< μ against the body (default /contact/friction)
  std::string where;                                  ///< "scene.json: /contact/obstacles/0"
};

/// Where the collision points of the body come from.
struct CollisionPointsSpec {
  enum class Source {
    BOUNDARY, ///< the corners of the voxel boundary faces, each face split subdivision × subdivision
    MESH,     ///< the vertices of an embedded output mesh (/output/meshes, by name)
  };
  Source source = Source::BOUNDARY;
  int subdivision = 1; ///< BOUNDARY: 1..8
  std::string mesh;    ///< MESH: the output mesh's name ("" = the first one)
};

/// One entry of a world file's /contact/body_friction list: μ between two named bodies.
struct BodyPairFriction {
  std::string first, second; ///< body names
  double friction = 0.0;     ///< μ >= 0
  std::string where;         ///< "world.json: /contact/body_friction/0"
};

/// /contact. Defaults of 0 are "automatic": derived from the scene scale by scene/contact_model.cpp.
struct ContactSpec {
  std::vector<ObstacleSpec> obstacles;
  CollisionPointsSpec points;
  double dhat = 0.0;                   ///< metres > 0; 0: 1e-3 × the object's bounding-box diagonal
  double stiffness = 0.0;              ///< κ, Pa/m > 0; 0: 0.1 × mean Young's modulus / d̂
  double friction = 0.0;               ///< μ >= 0 of obstacles that give none
  double friction_smoothing = 0.0;     ///< ε_u, metres > 0; 0: 1e-2 × d̂
  std::string where;                   ///< "scene.json: /contact"
  bool between_bodies = false;         ///< world files: the bodies collide with each other (default there: true)
  std::optional<double> body_friction; ///< world files: μ between bodies (default: `friction`)
  /// simulation::World files: μ of the listed pairs of bodies (/contact/body_friction as a list); the other pairs take
  /// `friction`.
  std::vector<BodyPairFriction> body_pair_friction;
  bool edge_edge = false; ///< world files: the edge–edge barrier between bodies too (default off)
  [[nodiscard]] bool enabled() const { return !obstacles.empty(); }
};

} // namespace framesim::scenefile

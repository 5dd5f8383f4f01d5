#pragma once
/// Rigid, possibly moving obstacles that bodies must stay outside of, described by their signed distance: the
/// abstract Obstacle (rest-pose signed distance plus a RigidMotion) and the analytic shapes plane, sphere, box and
/// capsule. Triangle-mesh obstacles are in contact/mesh_obstacle.hpp.
#include <string_view>

#include <Eigen/Core>

#include "framesim/contact/signed_distance.hpp"
#include "framesim/geometry/triangle_mesh.hpp"

namespace framesim::contact {

/// The obstacle shapes.
enum class ObstacleKind { PLANE, SPHERE, BOX, CAPSULE, MESH };

/// Lower-case name of `kind` as the scene format spells it: "plane", "sphere", "box", "capsule", "mesh". The
/// analytic obstacles' error messages start with it ("sphere obstacle: radius ...").
[[nodiscard]] std::string_view obstacle_kind_name(ObstacleKind kind);

/// A rigid obstacle: a solid whose signed distance is known at rest, moved by a prescribed RigidMotion. Bodies live
/// where the signed distance is positive.
class Obstacle {
public:
  virtual ~Obstacle() = default;

  [[nodiscard]] virtual ObstacleKind kind() const = 0;

  /// Signed distance (value in metres, gradient, Hessian in 1/m) of point `x` (metres) to the obstacle at rest.
  [[nodiscard]] virtual SignedDistance rest_distance(const Eigen::Vector3d& x) const = 0;

  /// A triangle mesh of the surface at rest, counter-clockwise seen from outside (normals point out of the
  /// solid), for output. Planes give a square patch of half-size `extent` metres centred at their point; the other
  /// shapes ignore `extent`.
  [[nodiscard]] virtual geometry::TriangleMesh rest_surface(double extent) const = 0;

  /// Sets the prescribed motion. Throws framesim::InputError when it is not valid (RigidMotion::validate()).
  void set_motion(const RigidMotion& motion);
  [[nodiscard]] const RigidMotion& motion() const { return m_motion; }

  /// Signed distance of world point `x` (metres) to the obstacle at time `time` (seconds): with R = R(t) and
  /// c = c(t) of the motion, rest_distance(y) at y = Rᵀ(x − c), its gradient rotated (R g) and its Hessian
  /// R H Rᵀ.
  [[nodiscard]] SignedDistance distance(const Eigen::Vector3d& x, double time) const;

  /// rest_surface(extent) moved to time `time` (seconds).
  [[nodiscard]] geometry::TriangleMesh surface(double time, double extent) const;

  /// Displacement (metres) over [t0, t1] (seconds) of the obstacle's material point that is at world position `x`
  /// (metres) at time t0: apply(p, t1) − x with p = R(t0)ᵀ(x − c(t0)) its rest position. This is the obstacle's
  /// own motion that friction measures relative sliding against.
  [[nodiscard]] Eigen::Vector3d displacement(const Eigen::Vector3d& x, double t0, double t1) const;

protected:
  Obstacle() = default;
  Obstacle(const Obstacle&) = default;
  Obstacle(Obstacle&&) = default;
  Obstacle& operator=(const Obstacle&) = default;
  Obstacle& operator=(Obstacle&&) = default;

private:
  RigidMotion m_motion = {};
};

/// Half-space obstacle: the solid is behind the plane through `point` with outward unit normal n,
/// value = n·(x − point), gradient n, Hessian 0.
class PlaneObstacle final : public Obstacle {
public:
  /// `point` (metres) on the plane and `normal` (any length > 0, normalised here) pointing out of the solid.
  /// Throws framesim::InputError for a zero or non-finite normal or a non-finite point.
  PlaneObstacle(const Eigen::Vector3d& point, const Eigen::Vector3d& normal);

  [[nodiscard]] ObstacleKind kind() const override { return ObstacleKind::PLANE; }
  [[nodiscard]] SignedDistance rest_distance(const Eigen::Vector3d& x) const override;
  /// Two triangles covering the square of half-size `extent` (metres, > 0: FRAMESIM_CHECK) centred at point().
  [[nodiscard]] geometry::TriangleMesh rest_surface(double extent) const override;

  [[nodiscard]] const Eigen::Vector3d& point() const { return m_point; }
  [[nodiscard]] const Eigen::Vector3d& normal() const { return m_normal; }

private:
  Eigen::Vector3d m_point;
  Eigen::Vector3d m_normal; ///< unit length
};

/// Solid ball: value |x − c| − r, gradient n = (x − c)/|x − c|, Hessian (I − n nᵀ)/|x − c|. At the centre (where
/// the SDF has no derivative) the gradient is +x and the Hessian 0.
class SphereObstacle final : public Obstacle {
public:
  /// `centre` (metres) and `radius` (metres, > 0). Throws framesim::InputError for radius <= 0 or non-finite values.
  SphereObstacle(const Eigen::Vector3d& centre, double radius);

  [[nodiscard]] ObstacleKind kind() const override { return ObstacleKind::SPHERE; }
  [[nodiscard]] SignedDistance rest_distance(const Eigen::Vector3d& x) const override;
  /// An icosphere (1,280 triangles) with its vertices on the sphere.
  [[nodiscard]] geometry::TriangleMesh rest_surface(double extent) const override;

  [[nodiscard]] const Eigen::Vector3d& centre() const { return m_centre; }
  [[nodiscard]] double radius() const { return m_radius; }

private:
  Eigen::Vector3d m_centre;
  double m_radius;
};

/// Solid oriented box with the exact box SDF. In box coordinates q = Qᵀ(x − c) with d = |q| − h (per axis):
/// outside, the Euclidean distance |max(d, 0)| to the nearest feature (face, edge or corner) with Hessian
/// (P_A − n nᵀ)/value, P_A the projector onto the axes where d > 0 (so 0 on a face region); inside, the largest
/// (negative) face distance max(d) with the face normal as gradient and Hessian 0.
class BoxObstacle final : public Obstacle {
public:
  /// `centre` (metres), `half_extents` (metres, each > 0) and `rotation` (orthonormal, det +1: its columns are the
  /// box axes in world coordinates). Throws framesim::InputError for a half extent <= 0, a rotation that is not a
  /// proper rotation (tolerance 1e-6) or non-finite values.
  BoxObstacle(const Eigen::Vector3d& centre, const Eigen::Vector3d& half_extents,
              const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity());

  [[nodiscard]] ObstacleKind kind() const override { return ObstacleKind::BOX; }
  [[nodiscard]] SignedDistance rest_distance(const Eigen::Vector3d& x) const override;
  /// The 12 triangles of the box's faces (each face with its own four vertices).
  [[nodiscard]] geometry::TriangleMesh rest_surface(double extent) const override;

  [[nodiscard]] const Eigen::Vector3d& centre() const { return m_centre; }
  [[nodiscard]] const Eigen::Vector3d& half_extents() const { return m_half_extents; }
  [[nodiscard]] const Eigen::Matrix3d& rotation() const { return m_rotation; }

private:
  Eigen::Vector3d m_centre;
  Eigen::Vector3d m_half_extents;
  Eigen::Matrix3d m_rotation;
};

/// Solid capsule: the points within `radius` of the segment ab. value = |x − p| − r with p the closest point of the
/// segment, gradient n = (x − p)/|x − p|, Hessian (I − n nᵀ − t tᵀ)/|x − p| along the cylinder (t = unit segment
/// direction, p interior to the segment) and (I − n nᵀ)/|x − p| at the caps. On the axis (no derivative) the
/// gradient is a unit vector orthogonal to t and the Hessian 0. a == b gives a sphere.
class CapsuleObstacle final : public Obstacle {
public:
  /// End points `a`, `b` (metres) and `radius` (metres, > 0). Throws framesim::InputError for radius <= 0 or
  /// non-finite values.
  CapsuleObstacle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius);

  [[nodiscard]] ObstacleKind kind() const override { return ObstacleKind::CAPSULE; }
  [[nodiscard]] SignedDistance rest_distance(const Eigen::Vector3d& x) const override;
  /// A cylinder with two hemispherical caps (32 segments around, 8 rings per cap), its vertices on the surface.
  [[nodiscard]] geometry::TriangleMesh rest_surface(double extent) const override;

  [[nodiscard]] const Eigen::Vector3d& a() const { return m_a; }
  [[nodiscard]] const Eigen::Vector3d& b() const { return m_b; }
  [[nodiscard]] double radius() const { return m_radius; }

private:
  Eigen::Vector3d m_a;
  Eigen::Vector3d m_b;
  double m_radius;
};

} // namespace framesim::contact

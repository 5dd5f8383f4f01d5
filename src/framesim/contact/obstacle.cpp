#include "framesim/contact/obstacle.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/geometry/mesh_primitives.hpp"

namespace framesim::contact {
namespace {

/// Below this distance from the centre (sphere) or the axis (capsule), relative to the radius, the SDF has no
/// usable derivative (the Hessian grows like 1/distance): a fixed unit gradient and a zero Hessian are returned.
constexpr double AXIS_GUARD = 1e-12;

std::string vector_text(const Eigen::Vector3d& v) {
  return fmt::format("({}, {}, {})", v.x(), v.y(), v.z());
}

void require_finite(const Eigen::Vector3d& v, ObstacleKind kind, std::string_view name) {
  if (!v.allFinite())
    throw InputError(fmt::format("{} obstacle: {} {} must be finite", obstacle_kind_name(kind), name, vector_text(v)));
}

void require_positive_radius(double radius, ObstacleKind kind) {
  if (!std::isfinite(radius) || !(radius > 0.0))
    throw InputError(fmt::format("{} obstacle: radius {} must be > 0 (and finite)", obstacle_kind_name(kind), radius));
}

/// Signed distance of the ball of `radius` around the origin at q (the sphere and the capsule's caps).
SignedDistance ball_distance(const Eigen::Vector3d& q, double radius, const Eigen::Vector3d& fallback) {
  SignedDistance sd;
  const double d = q.norm();
  sd.value = d - radius;
  if (d <= AXIS_GUARD * radius) {
    sd.gradient = fallback;
    return sd;
  }
  sd.gradient = q / d;
  sd.hessian = (Eigen::Matrix3d::Identity() - sd.gradient * sd.gradient.transpose()) / d;
  return sd;
}

/// The mesh with every vertex mapped to rotation·v + translation (orientation is kept: det rotation = +1).
geometry::TriangleMesh moved(geometry::TriangleMesh mesh, const Eigen::Matrix3d& rotation,
                             const Eigen::Vector3d& translation) {
  for (Eigen::Vector3d& v : mesh.vertices)
    v = rotation * v + translation;
  return mesh;
}

} // namespace

std::string_view obstacle_kind_name(ObstacleKind kind) {
  switch (kind) {
  case ObstacleKind::PLANE:
    return "plane";
  case ObstacleKind::SPHERE:
    return "sphere";
  case ObstacleKind::BOX:
    return "box";
  case ObstacleKind::CAPSULE:
    return "capsule";
  case ObstacleKind::MESH:
    return "mesh";
  }
  FRAMESIM_CHECK(false, "unknown obstacle kind {}", static_cast<int>(kind));
  return "";
}

// ---------------------------------------------------------------------------------------------------------------
// Obstacle

void Obstacle::set_motion(const RigidMotion& motion) {
  motion.validate();
  m_motion = motion;
}

SignedDistance Obstacle::distance(const Eigen::Vector3d& x, double time) const {
  if (m_motion.is_static())
    return rest_distance(x);
  const Eigen::Matrix3d r = m_motion.rotation(time);
  const Eigen::Vector3d c = m_motion.translation_at(time);
  SignedDistance sd = rest_distance(r.transpose() * (x - c));
  sd.gradient = r * sd.gradient;
  sd.hessian = r * sd.hessian * r.transpose();
  return sd;
}

geometry::TriangleMesh Obstacle::surface(double time, double extent) const {
  geometry::TriangleMesh mesh = rest_surface(extent);
  if (m_motion.is_static())
    return mesh;
  return moved(std::move(mesh), m_motion.rotation(time), m_motion.translation_at(time));
}

Eigen::Vector3d Obstacle::displacement(const Eigen::Vector3d& x, double t0, double t1) const {
  if (m_motion.is_static())
    return Eigen::Vector3d::Zero();
  const Eigen::Vector3d p = m_motion.rotation(t0).transpose() * (x - m_motion.translation_at(t0));
  return m_motion.apply(p, t1) - x;
}

// ---------------------------------------------------------------------------------------------------------------
// PlaneObstacle

PlaneObstacle::PlaneObstacle(const Eigen::Vector3d& point, const Eigen::Vector3d& normal)
    : m_point(point), m_normal(normal) {
  require_finite(point, ObstacleKind::PLANE, "point");
  require_finite(normal, ObstacleKind::PLANE, "normal");
  const double length = normal.norm();
  if (!(length > 0.0))
    throw InputError(fmt::format("{} obstacle: normal {} must be non-zero", obstacle_kind_name(ObstacleKind::PLANE),
                                 vector_text(normal)));
  m_normal = normal / length;
}

SignedDistance PlaneObstacle::rest_distance(const Eigen::Vector3d& x) const {
  SignedDistance sd;
  sd.value = m_normal.dot(x - m_point);
  sd.gradient = m_normal;
  return sd;
}

geometry::TriangleMesh PlaneObstacle::rest_surface(double extent) const {
  FRAMESIM_CHECK(extent > 0.0 && std::isfinite(extent), "plane surface needs a finite extent > 0, got {}", extent);
  // t1 × t2 = n, so (−−, +−, ++, −+) runs counter-clockwise seen from the normal's side.
  const Eigen::Vector3d t1 = m_normal.unitOrthogonal();
  const Eigen::Vector3d t2 = m_normal.cross(t1);
  geometry::TriangleMesh mesh;
  mesh.vertices = {m_point - extent * (t1 + t2), m_point + extent * (t1 - t2), m_point + extent * (t1 + t2),
                   m_point - extent * (t1 - t2)};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}

// ---------------------------------------------------------------------------------------------------------------
// SphereObstacle

SphereObstacle::SphereObstacle(const Eigen::Vector3d& centre, double radius) : m_centre(centre), m_radius(radius) {
  require_finite(centre, ObstacleKind::SPHERE, "centre");
  require_positive_radius(radius, ObstacleKind::SPHERE);
}

SignedDistance SphereObstacle::rest_distance(const Eigen::Vector3d& x) const {
  return ball_distance(x - m_centre, m_radius, Eigen::Vector3d::UnitX());
}

geometry::TriangleMesh SphereObstacle::rest_surface(double /*extent*/) const {
  return geometry::icosphere(m_radius, 3, m_centre);
}

// ---------------------------------------------------------------------------------------------------------------
// BoxObstacle

BoxObstacle::BoxObstacle(const Eigen::Vector3d& centre, const Eigen::Vector3d& half_extents,
                         const Eigen::Matrix3d& rotation)
    : m_centre(centre), m_half_extents(half_extents), m_rotation(rotation) {
  require_finite(centre, ObstacleKind::BOX, "centre");
  if (!half_extents.allFinite() || !(half_extents.minCoeff() > 0.0))
    throw InputError(fmt::format("{} obstacle: half extents {} must all be > 0 (and finite)",
                                 obstacle_kind_name(ObstacleKind::BOX), vector_text(half_extents)));
  const double orthogonality = (rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm();
  if (!rotation.allFinite() || !(orthogonality <= 1e-6) || !(rotation.determinant() > 0.0))
    throw InputError(fmt::format("{} obstacle: rotation [{}; {}; {}] must be a rotation matrix (orthonormal, det +1; "
                                 "|RᵀR − I| = {}, det = {})",
                                 obstacle_kind_name(ObstacleKind::BOX), vector_text(rotation.row(0).transpose()),
                                 vector_text(rotation.row(1).transpose()), vector_text(rotation.row(2).transpose()),
                                 orthogonality, rotation.determinant()));
  // Remove the round-off of a user-given matrix so that the SDF is exactly 1-Lipschitz.
  m_rotation = Eigen::Quaterniond(rotation).normalized().toRotationMatrix();
}

SignedDistance BoxObstacle::rest_distance(const Eigen::Vector3d& x) const {
  const Eigen::Vector3d q = m_rotation.transpose() * (x - m_centre);
  const Eigen::Vector3d d = q.cwiseAbs() - m_half_extents;
  SignedDistance sd;
  Eigen::Vector3d local_gradient = Eigen::Vector3d::Zero();
  Eigen::Matrix3d local_hessian = Eigen::Matrix3d::Zero();
  if (d.maxCoeff() > 0.0) {
    // Outside: r = q − clamp(q, −h, h) is the vector from the nearest point of the box; its non-zero axes are
    // those of the nearest feature's normal space (one for a face, two for an edge, three for a corner).
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    Eigen::Matrix3d projector = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 3; ++i)
      if (d[i] > 0.0) {
        r[i] = q[i] >= 0.0 ? d[i] : -d[i];
        projector(i, i) = 1.0;
      }
    sd.value = r.norm();
    local_gradient = r / sd.value;
    local_hessian = (projector - local_gradient * local_gradient.transpose()) / sd.value;
  } else {
    // Inside: the nearest face is the one with the largest (least negative) d.
    Eigen::Index axis = 0;
    sd.value = d.maxCoeff(&axis);
    local_gradient[axis] = q[axis] >= 0.0 ? 1.0 : -1.0;
  }
  sd.gradient = m_rotation * local_gradient;
  sd.hessian = m_rotation * local_hessian * m_rotation.transpose();
  return sd;
}

geometry::TriangleMesh BoxObstacle::rest_surface(double /*extent*/) const {
  return moved(geometry::box_surface(-m_half_extents, m_half_extents, 1), m_rotation, m_centre);
}

// ---------------------------------------------------------------------------------------------------------------
// CapsuleObstacle

CapsuleObstacle::CapsuleObstacle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius)
    : m_a(a), m_b(b), m_radius(radius) {
  require_finite(a, ObstacleKind::CAPSULE, "end point a");
  require_finite(b, ObstacleKind::CAPSULE, "end point b");
  require_positive_radius(radius, ObstacleKind::CAPSULE);
}

SignedDistance CapsuleObstacle::rest_distance(const Eigen::Vector3d& x) const {
  const Eigen::Vector3d ab = m_b - m_a;
  const double length2 = ab.squaredNorm();
  const double u = length2 > 0.0 ? std::clamp((x - m_a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  const Eigen::Vector3d tangent = length2 > 0.0 ? Eigen::Vector3d(ab / std::sqrt(length2)) : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d q = x - (m_a + u * ab);
  SignedDistance sd = ball_distance(q, m_radius, tangent.unitOrthogonal());
  // Along the cylinder the distance does not change along the axis: remove that direction's curvature too.
  const double d = q.norm();
  if (u > 0.0 && u < 1.0 && d > AXIS_GUARD * m_radius)
    sd.hessian -= tangent * tangent.transpose() / d;
  return sd;
}

geometry::TriangleMesh CapsuleObstacle::rest_surface(double /*extent*/) const {
  constexpr int AROUND = 32;
  constexpr int CAP_RINGS = 8; // rings per cap, the equator included
  const Eigen::Vector3d ab = m_b - m_a;
  const double length = ab.norm();
  const Eigen::Vector3d t = length > 0.0 ? Eigen::Vector3d(ab / length) : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d e1 = t.unitOrthogonal();
  const Eigen::Vector3d e2 = t.cross(e1); // (e1, e2, t) right-handed
  // Rings from the a end to the b end as (height along t, radius); the equator of b's cap is skipped when a == b.
  std::vector<std::pair<double, double>> rings;
  const double step = 0.5 * std::numbers::pi / CAP_RINGS;
  for (int k = 1; k <= CAP_RINGS; ++k) {
    const double alpha = -0.5 * std::numbers::pi + k * step;
    rings.emplace_back(m_radius * std::sin(alpha), m_radius * std::cos(alpha));
  }
  for (int k = length > 0.0 ? 0 : 1; k < CAP_RINGS; ++k) {
    const double alpha = k * step;
    rings.emplace_back(length + m_radius * std::sin(alpha), m_radius * std::cos(alpha));
  }
  geometry::TriangleMesh mesh;
  mesh.vertices.push_back(m_a - m_radius * t);
  for (const auto& [height, rho] : rings)
    for (int j = 0; j < AROUND; ++j) {
      const double phi = 2.0 * std::numbers::pi * j / AROUND;
      mesh.vertices.push_back(m_a + height * t + rho * (std::cos(phi) * e1 + std::sin(phi) * e2));
    }
  mesh.vertices.push_back(m_b + m_radius * t);
  const auto ring_count = static_cast<std::int32_t>(rings.size());
  const auto id = [](std::int32_t ring, std::int32_t j) { return 1 + ring * AROUND + (j % AROUND); };
  const std::int32_t north = 1 + ring_count * AROUND;
  for (std::int32_t j = 0; j < AROUND; ++j) {
    mesh.triangles.push_back({0, id(0, j + 1), id(0, j)});
    for (std::int32_t k = 0; k + 1 < ring_count; ++k) {
      mesh.triangles.push_back({id(k, j), id(k, j + 1), id(k + 1, j + 1)});
      mesh.triangles.push_back({id(k, j), id(k + 1, j + 1), id(k + 1, j)});
    }
    mesh.triangles.push_back({north, id(ring_count - 1, j), id(ring_count - 1, j + 1)});
  }
  return mesh;
}

} // namespace framesim::contact

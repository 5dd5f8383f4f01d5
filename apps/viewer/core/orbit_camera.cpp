#include "core/orbit_camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "framesim/core/error.hpp"

namespace framesim::viewer {
namespace {

constexpr double HOME_YAW = -std::numbers::pi / 2 + 0.6;
constexpr double HOME_PITCH = 0.35;
constexpr double MAX_PITCH = std::numbers::pi / 2 - 0.01;
constexpr double FIT_MARGIN = 1.1;
constexpr double MIN_ZOOM = 1e-3;
constexpr double MAX_ZOOM = 1e3;

void check_aspect(double aspect) {
  FRAMESIM_CHECK(std::isfinite(aspect) && aspect > 0.0, "viewport aspect ratio must be positive, got {}", aspect);
}

} // namespace

OrbitCamera::OrbitCamera() {
  fit(Eigen::AlignedBox3d());
}

void OrbitCamera::fit(const Eigen::AlignedBox3d& box) {
  const Eigen::AlignedBox3d unit(Eigen::Vector3d::Constant(-0.5), Eigen::Vector3d::Constant(0.5));
  const bool usable = !box.isEmpty() && box.min().allFinite() && box.max().allFinite();
  const Eigen::AlignedBox3d& b = usable ? box : unit;
  m_scene_centre = b.center();
  m_scene_radius = 0.5 * b.diagonal().norm();
  // A point has no size to frame: give it the unit box's radius so the camera stays usable.
  if (!(m_scene_radius > 0.0))
    m_scene_radius = 0.5 * unit.diagonal().norm();
  // A sphere of radius r seen from distance d subtends a half-angle asin(r/d).
  m_home_target = m_scene_centre;
  m_home_distance = FIT_MARGIN * m_scene_radius / std::sin(0.5 * m_fov_y);
  reset();
}

void OrbitCamera::reset() {
  m_target = m_home_target;
  m_distance = m_home_distance;
  m_yaw = HOME_YAW;
  m_pitch = HOME_PITCH;
}

void OrbitCamera::orbit(double dyaw, double dpitch) {
  if (!std::isfinite(dyaw) || !std::isfinite(dpitch))
    return;
  m_yaw = std::remainder(m_yaw + dyaw, 2 * std::numbers::pi);
  m_pitch = std::clamp(m_pitch + dpitch, -MAX_PITCH, MAX_PITCH);
}

void OrbitCamera::pan(double dx, double dy) {
  if (!std::isfinite(dx) || !std::isfinite(dy))
    return;
  const double height = 2.0 * m_distance * std::tan(0.5 * m_fov_y);
  m_target += height * (dx * right() + dy * up());
}

void OrbitCamera::zoom(double factor) {
  if (!std::isfinite(factor) || !(factor > 0.0))
    return;
  m_distance = std::clamp(m_distance * factor, MIN_ZOOM * m_home_distance, MAX_ZOOM * m_home_distance);
}

void OrbitCamera::set_fov_y(double fov_y) {
  if (!(fov_y > 0.0 && fov_y < std::numbers::pi))
    throw InputError(fmt::format("camera field of view: expected an angle in (0, pi) radians, got {}", fov_y));
  m_fov_y = fov_y;
}

Eigen::Vector3d OrbitCamera::forward() const {
  // The eye sits at target + distance · (cos p cos y, cos p sin y, sin p); forward points back at the target.
  return -Eigen::Vector3d(std::cos(m_pitch) * std::cos(m_yaw), std::cos(m_pitch) * std::sin(m_yaw), std::sin(m_pitch));
}

Eigen::Vector3d OrbitCamera::right() const {
  // forward × z, normalised; never degenerate because |pitch| < π/2.
  return Eigen::Vector3d(-std::sin(m_yaw), std::cos(m_yaw), 0.0);
}

Eigen::Vector3d OrbitCamera::up() const {
  return right().cross(forward());
}

Eigen::Vector3d OrbitCamera::eye() const {
  return m_target - m_distance * forward();
}

Eigen::Matrix4d OrbitCamera::view_matrix() const {
  Eigen::Matrix3d rotation;
  rotation.row(0) = right().transpose();
  rotation.row(1) = up().transpose();
  rotation.row(2) = -forward().transpose();
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.topLeftCorner<3, 3>() = rotation;
  m.topRightCorner<3, 1>() = -rotation * eye();
  return m;
}

Eigen::Matrix4d OrbitCamera::projection_matrix(double aspect) const {
  check_aspect(aspect);
  const double depth = (m_scene_centre - eye()).dot(forward());
  const double far = std::max(depth, 0.0) + 2.0 * m_scene_radius;
  // Half the gap to the sphere leaves room for round-off; the floor keeps the depth range finite inside the sphere.
  const double near = std::max(0.5 * (depth - m_scene_radius), 1e-4 * far);
  const double f = 1.0 / std::tan(0.5 * m_fov_y);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far + near) / (near - far);
  m(2, 3) = 2.0 * far * near / (near - far);
  m(3, 2) = -1.0;
  return m;
}

Eigen::Matrix4f OrbitCamera::view() const {
  return view_matrix().cast<float>();
}

Eigen::Matrix4f OrbitCamera::projection(double aspect) const {
  return projection_matrix(aspect).cast<float>();
}

OrbitCamera::Ray OrbitCamera::ray(double x_ndc, double y_ndc, double aspect) const {
  check_aspect(aspect);
  const double t = std::tan(0.5 * m_fov_y);
  const Eigen::Vector3d direction = forward() + x_ndc * t * aspect * right() + y_ndc * t * up();
  return {eye(), direction.normalized()};
}

Eigen::Vector3d OrbitCamera::project(const Eigen::Vector3d& p, double aspect) const {
  const Eigen::Vector4d clip = projection_matrix(aspect) * view_matrix() * p.homogeneous();
  return clip.head<3>() / clip.w();
}

Eigen::Vector3d OrbitCamera::view_plane_point(const Eigen::Vector3d& anchor, double x_ndc, double y_ndc,
                                              double aspect) const {
  const Ray r = ray(x_ndc, y_ndc, aspect);
  const Eigen::Vector3d f = forward();
  // r.direction · f = 1/|forward + ...| > 0: the ray always meets the plane.
  const double t = (anchor - r.origin).dot(f) / r.direction.dot(f);
  return r.origin + t * r.direction;
}

} // namespace framesim::viewer

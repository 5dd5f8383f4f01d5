#include "core/surface_picking.hpp"

#include <cmath>
#include <limits>

#include "framesim/core/error.hpp"

namespace framesim::viewer {
namespace {

/// Corner `k` of triangle `t`, with its index checked against the vertex count.
const Eigen::Vector3d& corner(std::span<const Eigen::Vector3d> points, const std::array<std::int32_t, 3>& t,
                              std::size_t k) {
  FRAMESIM_CHECK(t[k] >= 0 && static_cast<std::size_t>(t[k]) < points.size(),
                 "triangle corner index {} out of range for {} vertices", t[k], points.size());
  return points[static_cast<std::size_t>(t[k])];
}

} // namespace

std::optional<SurfaceHit> pick_surface(const OrbitCamera::Ray& ray, std::span<const Eigen::Vector3d> positions,
                                       std::span<const std::array<std::int32_t, 3>> triangles) {
  const double direction_norm = ray.direction.norm();
  FRAMESIM_CHECK(direction_norm > 0.0, "pick ray direction must be non-zero");
  std::optional<SurfaceHit> best;
  double best_t = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Eigen::Vector3d& p0 = corner(positions, triangles[i], 0);
    const Eigen::Vector3d& p1 = corner(positions, triangles[i], 1);
    const Eigen::Vector3d& p2 = corner(positions, triangles[i], 2);
    const Eigen::Vector3d e1 = p1 - p0;
    const Eigen::Vector3d e2 = p2 - p0;
    const Eigen::Vector3d pv = ray.direction.cross(e2);
    const double det = e1.dot(pv);
    // det = d · (e1 × e2) up to sign: zero for a degenerate triangle or one edge-on to the ray. The threshold is
    // relative to the edge lengths so that it does not depend on the scene's scale.
    if (!(std::abs(det) > 1e-12 * direction_norm * e1.norm() * e2.norm()))
      continue;
    const double inv_det = 1.0 / det;
    const Eigen::Vector3d tv = ray.origin - p0;
    const double u = tv.dot(pv) * inv_det;
    if (u < 0.0 || u > 1.0)
      continue;
    const Eigen::Vector3d qv = tv.cross(e1);
    const double v = ray.direction.dot(qv) * inv_det;
    if (v < 0.0 || u + v > 1.0)
      continue;
    const double t = e2.dot(qv) * inv_det;
    if (!(t > 0.0) || !(t < best_t))
      continue;
    best_t = t;
    const Eigen::Vector3d w(1.0 - u - v, u, v);
    // The point from the barycentrics (not origin + t d) so that interpolate() of the positions reproduces it.
    best = SurfaceHit{static_cast<std::int32_t>(i), w, t * direction_norm, w[0] * p0 + w[1] * p1 + w[2] * p2};
  }
  return best;
}

Eigen::Vector3d interpolate(const SurfaceHit& hit, std::span<const Eigen::Vector3d> values,
                            std::span<const std::array<std::int32_t, 3>> triangles) {
  FRAMESIM_CHECK(hit.triangle >= 0 && static_cast<std::size_t>(hit.triangle) < triangles.size(),
                 "hit triangle {} out of range for {} triangles", hit.triangle, triangles.size());
  const std::array<std::int32_t, 3>& t = triangles[static_cast<std::size_t>(hit.triangle)];
  return hit.barycentric[0] * corner(values, t, 0) + hit.barycentric[1] * corner(values, t, 1) +
         hit.barycentric[2] * corner(values, t, 2);
}

std::int32_t nearest_vertex(const Eigen::Vector3d& point, std::span<const Eigen::Vector3d> positions) {
  std::int32_t best = -1;
  double best_squared = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < positions.size(); ++i) {
    const double squared = (positions[i] - point).squaredNorm();
    if (squared < best_squared) {
      best_squared = squared;
      best = static_cast<std::int32_t>(i);
    }
  }
  return best;
}

} // namespace framesim::viewer

#pragma once
/// Picking a point on the displayed triangle surface with a camera ray (the mouse grab).
#include <array>
#include <cstdint>
#include <optional>
#include <span>

#include <Eigen/Core>

#include "core/orbit_camera.hpp"

namespace framesim::viewer {

/// Where a ray meets a triangle surface.
struct SurfaceHit {
  std::int32_t triangle = -1;                            ///< index into the triangle list
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero(); ///< (w0, w1, w2) of the corners, each ≥ 0, summing to 1
  double distance = 0.0;                                 ///< from the ray origin to the hit point (metres)
  Eigen::Vector3d point = Eigen::Vector3d::Zero();       ///< Σ w_i positions[triangle[i]]
};

/// The nearest intersection in front of `ray.origin` (t > 0) of `ray` with the triangles, front or back facing
/// (Möller & Trumbore 1997, "Fast, minimum storage ray/triangle intersection"), or nullopt if none is hit.
/// `positions`: #vertices points; `triangles`: #triangles index triples into `positions`. Degenerate (zero-area)
/// triangles and triangles edge-on to the ray are skipped. Precondition: ray.direction is non-zero (need not be unit;
/// `distance` is measured in scene units either way); indices in range (checked).
std::optional<SurfaceHit> pick_surface(const OrbitCamera::Ray& ray, std::span<const Eigen::Vector3d> positions,
                                       std::span<const std::array<std::int32_t, 3>> triangles);

/// Σ w_i values[triangle[i]] for the hit's triangle and barycentrics: another per-vertex field at the hit point,
/// e.g. the rest position of the grabbed point. `values`: one per vertex, indexed like the positions of the pick.
Eigen::Vector3d interpolate(const SurfaceHit& hit, std::span<const Eigen::Vector3d> values,
                            std::span<const std::array<std::int32_t, 3>> triangles);

/// Index of the point of `positions` nearest to `point` (the first of equals), or −1 if `positions` is empty.
std::int32_t nearest_vertex(const Eigen::Vector3d& point, std::span<const Eigen::Vector3d> positions);

} // namespace framesim::viewer

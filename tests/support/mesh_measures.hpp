#pragma once
/// Measures of a triangle mesh that tests compare against: its area, its bounds after a rigid or affine map, the
/// exact winding numbers of many points.
#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "framesim/geometry/triangle_mesh.hpp"
#include "framesim/geometry/winding_number.hpp"

namespace framesim::testing {

/// Total triangle area (square metres): ½ Σ_t |(b − a) × (c − a)|. Precondition: valid triangle indices.
inline double surface_area(const geometry::TriangleMesh& mesh) {
  double twice = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
    twice += (b - a).cross(c - a).norm();
  }
  return 0.5 * twice;
}

/// Bounding box of the transformed vertices (same as transformed(mesh, transform).bounds(), without the copy).
inline Eigen::AlignedBox3d transformed_bounds(const geometry::TriangleMesh& mesh, const Eigen::Affine3d& transform) {
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : mesh.vertices)
    box.extend(transform * v);
  return box;
}

/// geometry::winding_number() of every point of `points` (#points, metres), exact, in parallel (oneTBB). Cost
/// O(#points · #triangles).
inline std::vector<double> winding_numbers(const geometry::TriangleMesh& mesh,
                                           std::span<const Eigen::Vector3d> points) {
  std::vector<double> w(points.size(), 0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 16), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i)
      w[i] = geometry::winding_number(mesh, points[i]);
  });
  return w;
}

} // namespace framesim::testing

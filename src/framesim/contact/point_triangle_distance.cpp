#include "framesim/contact/point_triangle_distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

#include <Eigen/Geometry>

#include "framesim/contact/distance_duals.hpp"

namespace framesim::contact {

namespace {

using detail::point_line_squared;
using detail::point_plane_squared;
using detail::point_point_squared;
using detail::vec;
using detail::Vec3;

/// The region formula of a classified configuration: which coordinates (0 p, 1 a, 2 b, 3 c) it depends on, in
/// the order its formula takes them.
struct Region {
  PointTriangleRegion region = PointTriangleRegion::FACE;
  int count = 4;                        ///< 2 point–point, 3 point–line, 4 point–plane
  std::array<int, 4> which{0, 1, 2, 3}; ///< indices into [p, a, b, c]
};

/// The region of a point against segment (u, v) whose vertices are [p, a, b, c][iu], [iv]: vertex u, vertex v or
/// the interior, with the squared distance.
Region segment_region(const Eigen::Vector3d& p, const std::array<const Eigen::Vector3d*, 4>& x, int iu, int iv,
                      PointTriangleRegion edge, PointTriangleRegion vertex_u, PointTriangleRegion vertex_v,
                      double* squared) {
  const Eigen::Vector3d& u = *x[static_cast<std::size_t>(iu)];
  const Eigen::Vector3d& v = *x[static_cast<std::size_t>(iv)];
  const Eigen::Vector3d e = v - u;
  const double ee = e.squaredNorm();
  const double t = ee > 0.0 ? (p - u).dot(e) / ee : 0.0;
  if (!(t > 0.0)) {
    *squared = (p - u).squaredNorm();
    return {vertex_u, 2, {0, iu, 0, 0}};
  }
  if (t >= 1.0) {
    *squared = (p - v).squaredNorm();
    return {vertex_v, 2, {0, iv, 0, 0}};
  }
  *squared = point_line_squared(vec(p), vec(u), vec(v));
  return {edge, 3, {0, iu, iv, 0}};
}

/// Classifies p against triangle (a, b, c) (Ericson's closest-point tests, §5.1.5).
Region classify(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                const Eigen::Vector3d& c) {
  using R = PointTriangleRegion;
  const Eigen::Vector3d ab = b - a;
  const Eigen::Vector3d ac = c - a;
  const double area2 = ab.cross(ac).squaredNorm();
  if (area2 <= 1e-24 * ab.squaredNorm() * ac.squaredNorm()) {
    // Degenerate: the closest of the three segments (ties go to the first).
    const std::array<const Eigen::Vector3d*, 4> x{&p, &a, &b, &c};
    double best = 0.0;
    Region region = segment_region(p, x, 1, 2, R::EDGE_AB, R::VERTEX_A, R::VERTEX_B, &best);
    double squared = 0.0;
    const Region bc = segment_region(p, x, 2, 3, R::EDGE_BC, R::VERTEX_B, R::VERTEX_C, &squared);
    if (squared < best) {
      best = squared;
      region = bc;
    }
    const Region ca = segment_region(p, x, 3, 1, R::EDGE_CA, R::VERTEX_C, R::VERTEX_A, &squared);
    if (squared < best)
      region = ca;
    return region;
  }
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0)
    return {R::VERTEX_A, 2, {0, 1, 0, 0}};
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3)
    return {R::VERTEX_B, 2, {0, 2, 0, 0}};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
    return {R::EDGE_AB, 3, {0, 1, 2, 0}};
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6)
    return {R::VERTEX_C, 2, {0, 3, 0, 0}};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
    return {R::EDGE_CA, 3, {0, 3, 1, 0}};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return {R::EDGE_BC, 3, {0, 2, 3, 0}};
  return {R::FACE, 4, {0, 1, 2, 3}};
}

/// The region's squared distance of any scalar (double, or a dual of the used coordinates).
template <class T>
T region_squared(const Region& region, const std::array<Vec3<T>, 4>& x) {
  if (region.count == 2)
    return point_point_squared(x[0], x[1]);
  if (region.count == 3)
    return point_line_squared(x[0], x[1], x[2]);
  return point_plane_squared(x[0], x[1], x[2], x[3]);
}

} // namespace

PointTriangleDistance point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                              const Eigen::Vector3d& b, const Eigen::Vector3d& c, bool with_hessian) {
  const Region region = classify(p, a, b, c);
  const std::array<const Eigen::Vector3d*, 4> x{&p, &a, &b, &c};
  PointTriangleDistance out;
  out.region = region.region;
  detail::differentiate_distance(
      region.count, with_hessian, region.which, x, [&](const auto& v) { return region_squared(region, v); }, out.value,
      out.gradient, out.hessian);
  return out;
}

double point_triangle_distance_value(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     const Eigen::Vector3d& c, PointTriangleRegion* region_out) {
  const Region region = classify(p, a, b, c);
  if (region_out != nullptr)
    *region_out = region.region;
  const std::array<const Eigen::Vector3d*, 4> x{&p, &a, &b, &c};
  return detail::distance_value(region.count, region.which, x,
                                [&](const auto& v) { return region_squared(region, v); });
}

} // namespace framesim::contact

#include "framesim/contact/edge_edge_distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "framesim/contact/distance_duals.hpp"

namespace framesim::contact {

namespace {

using detail::Vec3;

/// A classified configuration: the coordinates (0 a0, 1 a1, 2 b0, 3 b1) its formula takes, in order.
struct Region {
  EdgeEdgeRegion region = EdgeEdgeRegion::INTERIOR;
  int count = 4;                        ///< 2 point–point, 3 point–line (point, line, line), 4 line–line
  std::array<int, 4> which{0, 1, 2, 3}; ///< indices into [a0, a1, b0, b1]
};

/// The closest-point parameters (s on A, t on B) of the two segments, then the region they fall in.
Region classify(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& b0,
                const Eigen::Vector3d& b1) {
  using R = EdgeEdgeRegion;
  const Eigen::Vector3d d1 = a1 - a0;
  const Eigen::Vector3d d2 = b1 - b0;
  const Eigen::Vector3d r = a0 - b0;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  double s = 0.0;
  double t = 0.0;
  if (a == 0.0 && e == 0.0) {
    // two points
  } else if (a == 0.0) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e == 0.0) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;                                              // |d1 × d2|², >= 0
      s = denom > 1e-12 * a * e ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0; // parallel: from a0
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  const bool s_inside = s > 0.0 && s < 1.0;
  const bool t_inside = t > 0.0 && t < 1.0;
  const int end_a = s >= 1.0 ? 1 : 0; // the endpoint of A when s is clamped
  const int end_b = t >= 1.0 ? 3 : 2;
  if (s_inside && t_inside)
    return {R::INTERIOR, 4, {0, 1, 2, 3}};
  if (!s_inside && t_inside && e > 0.0)
    return {end_a == 0 ? R::A0_B : R::A1_B, 3, {end_a, 2, 3, 0}};
  if (s_inside && !t_inside)
    return {end_b == 2 ? R::B0_A : R::B1_A, 3, {end_b, 0, 1, 0}};
  const R corner = end_a == 0 ? (end_b == 2 ? R::A0_B0 : R::A0_B1) : (end_b == 2 ? R::A1_B0 : R::A1_B1);
  return {corner, 2, {end_a, end_b, 0, 0}};
}

template <class T>
T region_squared(const Region& region, const std::array<Vec3<T>, 4>& x) {
  if (region.count == 2)
    return detail::point_point_squared(x[0], x[1]);
  if (region.count == 3)
    return detail::point_line_squared(x[0], x[1], x[2]);
  return detail::line_line_squared(x[0], x[1], x[2], x[3]);
}

} // namespace

EdgeEdgeDistance edge_edge_distance(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& b0,
                                    const Eigen::Vector3d& b1, bool with_hessian) {
  const Region region = classify(a0, a1, b0, b1);
  const std::array<const Eigen::Vector3d*, 4> x{&a0, &a1, &b0, &b1};
  EdgeEdgeDistance out;
  out.region = region.region;
  detail::differentiate_distance(
      region.count, with_hessian, region.which, x, [&](const auto& v) { return region_squared(region, v); }, out.value,
      out.gradient, out.hessian);
  return out;
}

double edge_edge_distance_value(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1, const Eigen::Vector3d& b0,
                                const Eigen::Vector3d& b1, EdgeEdgeRegion* region_out) {
  const Region region = classify(a0, a1, b0, b1);
  if (region_out != nullptr)
    *region_out = region.region;
  const std::array<const Eigen::Vector3d*, 4> x{&a0, &a1, &b0, &b1};
  return detail::distance_value(region.count, region.which, x,
                                [&](const auto& v) { return region_squared(region, v); });
}

} // namespace framesim::contact

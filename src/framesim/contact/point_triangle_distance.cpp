#include "framesim/contact/point_triangle_distance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

#include <Eigen/Geometry>

namespace framesim::contact {

namespace {

/// A small hand-written forward-mode dual number over N variables: value, gradient and (when SECOND) Hessian,
/// propagated exactly through +, −, ×, ÷. Chosen over Eigen's nested AutoDiffScalar because the region formulas
/// need only these four operations, fixed-size storage keeps everything on the stack, and each region
/// differentiates only the coordinates it depends on (N = 6, 9 or 12).
template <int N, bool SECOND>
struct Dual {
  struct NoHessian {};
  double v = 0.0;
  Eigen::Matrix<double, N, 1> g;
  std::conditional_t<SECOND, Eigen::Matrix<double, N, N>, NoHessian> h; ///< absent for first order

  /// The i-th independent variable, at value `value`.
  static Dual variable(double value, int i) {
    Dual d;
    d.v = value;
    d.g.setZero();
    d.g[i] = 1.0;
    if constexpr (SECOND)
      d.h.setZero();
    return d;
  }
};

template <int N, bool S>
Dual<N, S> operator-(const Dual<N, S>& x, const Dual<N, S>& y) {
  Dual<N, S> r;
  r.v = x.v - y.v;
  r.g = x.g - y.g;
  if constexpr (S)
    r.h = x.h - y.h;
  return r;
}

template <int N, bool S>
Dual<N, S> operator+(const Dual<N, S>& x, const Dual<N, S>& y) {
  Dual<N, S> r;
  r.v = x.v + y.v;
  r.g = x.g + y.g;
  if constexpr (S)
    r.h = x.h + y.h;
  return r;
}

template <int N, bool S>
Dual<N, S> operator*(const Dual<N, S>& x, const Dual<N, S>& y) {
  Dual<N, S> r;
  r.v = x.v * y.v;
  r.g = x.v * y.g + y.v * x.g;
  if constexpr (S)
    r.h = x.v * y.h + y.v * x.h + x.g * y.g.transpose() + y.g * x.g.transpose();
  return r;
}

/// x / y = x · (1 / y), with (1/y)' = −y'/y², (1/y)'' = −y''/y² + 2 y' y'ᵀ / y³.
template <int N, bool S>
Dual<N, S> operator/(const Dual<N, S>& x, const Dual<N, S>& y) {
  Dual<N, S> inverse;
  const double iy = 1.0 / y.v;
  inverse.v = iy;
  inverse.g = -iy * iy * y.g;
  if constexpr (S)
    inverse.h = -iy * iy * y.h + 2.0 * iy * iy * iy * y.g * y.g.transpose();
  return x * inverse;
}

/// A 3-vector of any scalar with the few operations the region formulas need.
template <class T>
struct Vec3 {
  T x, y, z;
};

template <class T>
Vec3<T> operator-(const Vec3<T>& u, const Vec3<T>& w) {
  return {u.x - w.x, u.y - w.y, u.z - w.z};
}

template <class T>
T dot(const Vec3<T>& u, const Vec3<T>& w) {
  return u.x * w.x + u.y * w.y + u.z * w.z;
}

template <class T>
Vec3<T> cross(const Vec3<T>& u, const Vec3<T>& w) {
  return {u.y * w.z - u.z * w.y, u.z * w.x - u.x * w.z, u.x * w.y - u.y * w.x};
}

/// |p − a|², m².
template <class T>
T point_point_squared(const Vec3<T>& p, const Vec3<T>& a) {
  const Vec3<T> e = p - a;
  return dot(e, e);
}

/// Squared distance from p to the line through a and b: |(b − a) × (p − a)|² / |b − a|², m² (a != b).
template <class T>
T point_line_squared(const Vec3<T>& p, const Vec3<T>& a, const Vec3<T>& b) {
  const Vec3<T> e = b - a;
  const Vec3<T> n = cross(e, p - a);
  return dot(n, n) / dot(e, e);
}

/// Squared distance from p to the plane of (a, b, c): ((p − a) · n)² / |n|², n = (b − a) × (c − a), m².
template <class T>
T point_plane_squared(const Vec3<T>& p, const Vec3<T>& a, const Vec3<T>& b, const Vec3<T>& c) {
  const Vec3<T> n = cross(b - a, c - a);
  const T s = dot(n, p - a);
  return s * s / dot(n, n);
}

Vec3<double> vec(const Eigen::Vector3d& x) {
  return {x.x(), x.y(), x.z()};
}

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

/// Differentiates the region's D over its K used points (N = 3K variables) and scatters d's derivatives into the
/// 12 coordinates.
template <int K, bool SECOND>
void differentiate(const Region& region, const std::array<const Eigen::Vector3d*, 4>& x, PointTriangleDistance& out) {
  using D = Dual<3 * K, SECOND>;
  std::array<Vec3<D>, 4> v{};
  for (int k = 0; k < K; ++k) {
    const Eigen::Vector3d& y = *x[static_cast<std::size_t>(region.which[static_cast<std::size_t>(k)])];
    v[static_cast<std::size_t>(k)] = {D::variable(y.x(), 3 * k), D::variable(y.y(), 3 * k + 1),
                                      D::variable(y.z(), 3 * k + 2)};
  }
  const D squared = region_squared(region, v);
  if (!(squared.v > 0.0)) {
    out.value = 0.0; // d is not differentiable on the triangle: gradient and Hessian stay zero
    return;
  }
  const double d = std::sqrt(squared.v);
  out.value = d;
  const Eigen::Matrix<double, 3 * K, 1> g = squared.g / (2.0 * d);
  Eigen::Matrix<double, 3 * K, 3 * K> h;
  if constexpr (SECOND)
    h = squared.h / (2.0 * d) - squared.g * squared.g.transpose() / (4.0 * d * d * d);
  for (int k = 0; k < K; ++k) {
    const int row = 3 * region.which[static_cast<std::size_t>(k)];
    out.gradient.segment<3>(row) = g.template segment<3>(3 * k);
    if constexpr (SECOND)
      for (int l = 0; l < K; ++l)
        out.hessian.block<3, 3>(row, 3 * region.which[static_cast<std::size_t>(l)]) =
            h.template block<3, 3>(3 * k, 3 * l);
  }
}

} // namespace

PointTriangleDistance point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                              const Eigen::Vector3d& b, const Eigen::Vector3d& c, bool with_hessian) {
  const Region region = classify(p, a, b, c);
  const std::array<const Eigen::Vector3d*, 4> x{&p, &a, &b, &c};
  PointTriangleDistance out;
  out.region = region.region;
  switch (region.count) {
  case 2:
    with_hessian ? differentiate<2, true>(region, x, out) : differentiate<2, false>(region, x, out);
    break;
  case 3:
    with_hessian ? differentiate<3, true>(region, x, out) : differentiate<3, false>(region, x, out);
    break;
  default:
    with_hessian ? differentiate<4, true>(region, x, out) : differentiate<4, false>(region, x, out);
    break;
  }
  return out;
}

double point_triangle_distance_value(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     const Eigen::Vector3d& c, PointTriangleRegion* region_out) {
  const Region region = classify(p, a, b, c);
  if (region_out != nullptr)
    *region_out = region.region;
  const std::array<const Eigen::Vector3d*, 4> x{&p, &a, &b, &c};
  std::array<Vec3<double>, 4> v{};
  for (int k = 0; k < region.count; ++k)
    v[static_cast<std::size_t>(k)] = vec(*x[static_cast<std::size_t>(region.which[static_cast<std::size_t>(k)])]);
  return std::sqrt(std::max(0.0, region_squared(region, v)));
}

} // namespace framesim::contact

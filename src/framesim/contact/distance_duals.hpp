#pragma once
/// The second-order forward-mode dual numbers and squared-distance formulas shared by the contact distances
/// (point–triangle, edge–edge): internal to contact/, not an API.
#include <algorithm>
#include <array>
#include <cmath>
#include <type_traits>

#include <Eigen/Core>

namespace framesim::contact::detail {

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

/// Squared distance between the lines through (a0, a1) and (b0, b1): ((b0 − a0) · n)² / |n|², n = (a1 − a0) ×
/// (b1 − b0), m² (lines not parallel).
template <class T>
T line_line_squared(const Vec3<T>& a0, const Vec3<T>& a1, const Vec3<T>& b0, const Vec3<T>& b1) {
  const Vec3<T> n = cross(a1 - a0, b1 - b0);
  const T s = dot(n, b0 - a0);
  return s * s / dot(n, n);
}

inline Vec3<double> vec(const Eigen::Vector3d& x) {
  return {x.x(), x.y(), x.z()};
}

/// d = √D of a region formula and its derivatives with respect to 12 coordinates (four points x[0..3]): `squared`
/// is a generic callable taking a std::array<Vec3<T>, 4> of any scalar T, of which it reads the first K entries,
/// the points x[which[0..K−1]]; D is differentiated exactly over those 3K coordinates (dual numbers), then
/// ∇d = ∇D / 2d, ∇²d = ∇²D / 2d − ∇D ∇Dᵀ / 4d³, scattered to the 12 coordinates. At D = 0 the value is 0 and the
/// derivatives stay zero (d is not differentiable there). `gradient` and `hessian` must come in zero.
template <int K, bool SECOND, class Squared>
void differentiate_distance(const std::array<int, 4>& which, const std::array<const Eigen::Vector3d*, 4>& x,
                            const Squared& squared, double& value, Eigen::Matrix<double, 12, 1>& gradient,
                            Eigen::Matrix<double, 12, 12>& hessian) {
  using D = Dual<3 * K, SECOND>;
  std::array<Vec3<D>, 4> v{};
  for (int k = 0; k < K; ++k) {
    const Eigen::Vector3d& y = *x[static_cast<std::size_t>(which[static_cast<std::size_t>(k)])];
    v[static_cast<std::size_t>(k)] = {D::variable(y.x(), 3 * k), D::variable(y.y(), 3 * k + 1),
                                      D::variable(y.z(), 3 * k + 2)};
  }
  const D D2 = squared(v);
  if (!(D2.v > 0.0)) {
    value = 0.0;
    return;
  }
  const double d = std::sqrt(D2.v);
  value = d;
  const Eigen::Matrix<double, 3 * K, 1> g = D2.g / (2.0 * d);
  Eigen::Matrix<double, 3 * K, 3 * K> h;
  if constexpr (SECOND)
    h = D2.h / (2.0 * d) - D2.g * D2.g.transpose() / (4.0 * d * d * d);
  for (int k = 0; k < K; ++k) {
    const int row = 3 * which[static_cast<std::size_t>(k)];
    gradient.template segment<3>(row) = g.template segment<3>(3 * k);
    if constexpr (SECOND)
      for (int l = 0; l < K; ++l)
        hessian.template block<3, 3>(row, 3 * which[static_cast<std::size_t>(l)]) =
            h.template block<3, 3>(3 * k, 3 * l);
  }
}

/// differentiate_distance() for a region of `count` (2, 3 or 4) points, first or second order.
template <class Squared>
void differentiate_distance(int count, bool with_hessian, const std::array<int, 4>& which,
                            const std::array<const Eigen::Vector3d*, 4>& x, const Squared& squared, double& value,
                            Eigen::Matrix<double, 12, 1>& gradient, Eigen::Matrix<double, 12, 12>& hessian) {
  switch (count) {
  case 2:
    with_hessian ? differentiate_distance<2, true>(which, x, squared, value, gradient, hessian)
                 : differentiate_distance<2, false>(which, x, squared, value, gradient, hessian);
    break;
  case 3:
    with_hessian ? differentiate_distance<3, true>(which, x, squared, value, gradient, hessian)
                 : differentiate_distance<3, false>(which, x, squared, value, gradient, hessian);
    break;
  default:
    with_hessian ? differentiate_distance<4, true>(which, x, squared, value, gradient, hessian)
                 : differentiate_distance<4, false>(which, x, squared, value, gradient, hessian);
    break;
  }
}

/// The value √D only, of the same region formula.
template <class Squared>
double distance_value(int count, const std::array<int, 4>& which, const std::array<const Eigen::Vector3d*, 4>& x,
                      const Squared& squared) {
  std::array<Vec3<double>, 4> v{};
  for (int k = 0; k < count; ++k)
    v[static_cast<std::size_t>(k)] = vec(*x[static_cast<std::size_t>(which[static_cast<std::size_t>(k)])]);
  return std::sqrt(std::max(0.0, squared(v)));
}

} // namespace framesim::contact::detail

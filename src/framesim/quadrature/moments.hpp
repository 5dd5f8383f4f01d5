#pragma once
/// Volume moments ∫(p − p_s)^α dV for 1 <= |α| <= 2 about a sample's position p_s.
#include <Eigen/Core>

namespace framesim::quadrature {

/// First and second moments of a volume (or of a density over it) about a reference point p_s.
/// For a volume: first = ∫(p − p_s) dV in m⁴ (zero when p_s is the centroid), second = ∫(p − p_s)(p − p_s)ᵀ dV
/// in m⁵ (symmetric, positive semi-definite). Weighted by a density f (e.g. Young's modulus), the units gain f's.
/// Moments about the same point add: the moments of a union of disjoint volumes are the sum of theirs.
struct Moments {
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();

  Moments& operator+=(const Moments& other) {
    first += other.first;
    second += other.second;
    return *this;
  }
  Moments& operator*=(double factor) {
    first *= factor;
    second *= factor;
    return *this;
  }
};

/// Exact moments of an axis-aligned cuboid with edge lengths `size` (metres) whose centre lies at `offset`
/// (metres) from the reference point: first = V·offset, second = V·(offset·offsetᵀ + diag(size²)/12), V = Π size.
inline Moments cuboid_moments(const Eigen::Vector3d& offset, const Eigen::Vector3d& size) {
  const double volume = size.prod();
  Moments m;
  m.first = volume * offset;
  m.second = volume * (offset * offset.transpose());
  m.second.diagonal() += (volume / 12.0) * size.cwiseAbs2();
  return m;
}

} // namespace framesim::quadrature

#include "framesim/quadrature/moments.hpp"

namespace framesim::quadrature {

Moments cuboid_moments(const Eigen::Vector3d& offset, const Eigen::Vector3d& size) {
  const double volume = size.prod();
  Moments m;
  m.first = volume * offset;
  m.second = volume * (offset * offset.transpose());
  m.second.diagonal() += (volume / 12.0) * size.cwiseAbs2();
  return m;
}

Moments shifted_moments(const Moments& m, double volume, const Eigen::Vector3d& shift) {
  Moments out;
  out.first = m.first - volume * shift;
  out.second =
      m.second - m.first * shift.transpose() - shift * m.first.transpose() + volume * (shift * shift.transpose());
  return out;
}

} // namespace framesim::quadrature

#pragma once
/// The gravitational potential of the mass points.
#include <span>
#include <vector>

#include <Eigen/Core>

#include "framesim/energy/linear_energy.hpp"
#include "framesim/kinematics/linear_map.hpp"

namespace framesim::energy {

/// E(q) = −Σ_p m_p g·x_p(q) = −qᵀ J_xᵀ (m g) (equivalently −qᵀ M ĝ for the consistent mass matrix M and the
/// DOF vector ĝ of a uniform translation by g). `map`: the mass points (MassPoints::points); `masses`:
/// map.point_count() masses, kilograms; `gravity`: acceleration g, m/s² (e.g. (0, 0, −9.81)).
inline LinearEnergy gravity_energy(const kinematics::LinearMap& map, std::span<const double> masses,
                                   const Eigen::Vector3d& gravity) {
  std::vector<Eigen::Vector3d> f(masses.size());
  for (std::size_t p = 0; p < masses.size(); ++p)
    f[p] = masses[p] * gravity;
  return LinearEnergy(map.points_transpose_times(f));
}

} // namespace framesim::energy

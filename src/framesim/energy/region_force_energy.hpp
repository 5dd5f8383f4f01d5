#pragma once
/// The potential of a total force spread over the mass points inside a box.
#include <span>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framesim/energy/linear_energy.hpp"
#include "framesim/kinematics/linear_map.hpp"

namespace framesim::energy {

/// E(q) = −Σ_{p in box} (a_p / Σ_{box} a) f·x_p(q): the total force `force` (newtons) shared by the points of
/// `map` whose rest position lies in `box` (metres, closed), in proportion to `amounts` (map.point_count() values:
/// MassPoints::masses for a mass-proportional load, MassPoints::volumes for a volume-proportional one).
/// Throws InputError naming `where` when the box holds no point of positive amount.
LinearEnergy region_force_energy(const kinematics::LinearMap& map, std::span<const double> amounts,
                                 const Eigen::AlignedBox3d& box, const Eigen::Vector3d& force,
                                 const std::string& where = "region force");

} // namespace framesim::energy

#pragma once
/// The potential of a total force spread over the mass points inside a box.
#include <cstdint>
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

/// The same with the points chosen by `selected` (map.point_count() flags, != 0 = shares the force) instead of by
/// their rest position: the reference FEM's mass points are Gauss points, selected by their voxel's centre so that
/// both models load the same material. `box` only names the region in the error message.
LinearEnergy region_force_energy(const kinematics::LinearMap& map, std::span<const double> amounts,
                                 std::span<const std::uint8_t> selected, const Eigen::AlignedBox3d& box,
                                 const Eigen::Vector3d& force, const std::string& where = "region force");

} // namespace framesim::energy

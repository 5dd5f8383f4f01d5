#pragma once
/// The potential of a constant force at one material point, the load the energy tests apply at a tip or a probe.
#include <span>

#include <Eigen/Core>

#include "framesim/energy/linear_energy.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/kinematics/point_influences.hpp"

namespace framesim::testing {

/// E(q) = −f·x(p; q) for the material point `point` (rest position and shape functions, e.g. a voxel centre with
/// ShapeFunctions::at() or a ShapeFunctionEvaluator result). `frame_rest_positions`: #frames c_i, metres;
/// `force`: f, newtons (constant: a dead load).
inline energy::LinearEnergy point_force_energy(kinematics::FrameType type,
                                               std::span<const Eigen::Vector3d> frame_rest_positions,
                                               const kinematics::PointInfluences& point, const Eigen::Vector3d& force) {
  const kinematics::LinearMap map(type, frame_rest_positions, std::span(&point, 1), kinematics::MapOrder::POINT);
  return energy::LinearEnergy(map.points_transpose_times(std::span(&force, 1)));
}

} // namespace framesim::testing

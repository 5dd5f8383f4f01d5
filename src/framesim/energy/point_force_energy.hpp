#pragma once
/// The potential of a constant force applied at one material point.
#include <span>

#include <Eigen/Core>

#include "framesim/energy/linear_energy.hpp"
#include "framesim/kinematics/frame_type.hpp"
#include "framesim/kinematics/point_influences.hpp"

namespace framesim::energy {

/// E(q) = −f·x(p; q) for the material point `point` (rest position and shape functions, e.g. a voxel centre with
/// ShapeFunctions::at() or a ShapeFunctionEvaluator result). `frame_rest_positions`: #frames c_i, metres;
/// `force`: f, newtons (constant: a dead load).
LinearEnergy point_force_energy(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                                const kinematics::PointInfluences& point, const Eigen::Vector3d& force);

} // namespace framesim::energy

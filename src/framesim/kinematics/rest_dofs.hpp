#pragma once
/// Rest DOFs q0 of a set of frames.
#include <span>

#include <Eigen/Core>

#include "framesim/kinematics/frame_type.hpp"

namespace framesim::kinematics {

/// Stacked rest DOFs, #frames·dof_count(type): t_i = c_i and Q_i = [I | 0] (A_i = I for affine frames), so
/// that x(p) = p and F = I at every point whose weights are a partition of unity (docs/derivations/kinematics.md).
/// `frame_rest_positions`: #frames rest positions c_i, metres.
Eigen::VectorXd rest_dofs(FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions);

} // namespace framesim::kinematics

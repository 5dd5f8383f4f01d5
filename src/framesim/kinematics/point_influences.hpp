#pragma once
/// Input of the kinematic maps: one material point and the frames that move it.
#include <vector>

#include <Eigen/Core>

#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::kinematics {

/// A material point (a sample, a mass voxel or a visual vertex) at rest with its shape functions.
///
/// Precondition for exact rest and patch behaviour: Σ w = 1, Σ ∇w = 0 (and Σ ∇²w = 0 when ∇F is used).
/// Entries with frame −1 (unused slots of shape_functions::ShapeFunctions) are ignored; a frame may appear only once.
struct PointInfluences {
  Eigen::Vector3d rest_position = Eigen::Vector3d::Zero(); ///< p, metres
  std::vector<shape_functions::Influence> influences;      ///< w_i(p), ∇w_i(p) (1/m), ∇²w_i(p) (1/m²)
};

} // namespace framesim::kinematics

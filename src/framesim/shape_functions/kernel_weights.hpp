#pragma once
/// Geometric baseline shape functions with analytic derivatives: Shepard and hat kernels.
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::shape_functions {

/// Euclidean distance from x to a frame's source region (a box; a degenerate box for a point frame), with its
/// gradient and Hessian in x. Inside the box all three are zero. Components where x lies within the box's
/// extent do not change the distance, hence ∇²d = (P − n nᵀ)/d with P the projector on the other components.
struct RegionDistance {
  double d = 0.0;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero(); ///< x − closest point of the box
  Eigen::Vector3d active = Eigen::Vector3d::Zero(); ///< 1 in the components where x is outside the box's extent
};
RegionDistance region_distance(const Eigen::Vector3d& x, const Eigen::AlignedBox3d& region);

/// Raw Shepard kernel w = d^-power with derivatives (d > 0).
Influence shepard_kernel(const RegionDistance& r, double power);

/// Raw hat kernel w = (1 − d²/R²)³ for d < R, 0 beyond, with derivatives (smooth at d = 0).
Influence hat_kernel(const RegionDistance& r, double radius);

/// Normalised top-k kernel weights at x over all frames (Shepard or hat, per sf.kind and its parameters):
/// the k largest raw values are kept, then normalised by the quotient rule so that Σw = 1, Σ∇w = 0, Σ∇²w = 0.
/// Points inside a frame's region take that frame alone (weight 1); points beyond every hat's support take the
/// nearest frame alone.
std::vector<Influence> kernel_influences(const ShapeFunctions& sf, const Eigen::Vector3d& x);

} // namespace framesim::shape_functions

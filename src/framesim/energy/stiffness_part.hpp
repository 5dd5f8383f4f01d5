#pragma once
/// A part of a corotated stiffness: a quadratic energy of some of the frames' DOFs, and the mean deformation
/// gradient over the part, whose rotation the part takes (energy/corotated_parts_energy.hpp).
#include <vector>

#include <Eigen/Core>

namespace framesim::energy {

/// The energy ½ Δqᵀ K Δq of a part (a group of fine elements of the relaxed stiffness, or one integration sample)
/// on the DOFs it acts on, and F = I + gradient · Δq, its mean deformation gradient.
struct StiffnessPart {
  /// The frames' DOFs it acts on, whole frames (dof_count(type) consecutive DOFs each, in the frame's DOF order);
  /// empty: all of them.
  std::vector<Eigen::Index> dofs;
  Eigen::MatrixXd K; ///< m × m (m = dofs.size(), or all DOFs), symmetric PSD
  /// 9 × m: F = I + gradient · Δq (Δq = q − q_rest on those DOFs), row-major vec. It must turn exactly with the
  /// frames (F(R q) = R F(q)): the mean of ∇x of the frames' field over the part, or its value at the sample.
  Eigen::MatrixXd gradient;
  double volume = 0.0; ///< m³ (0 for the relaxed stiffness's remainder part)
};

} // namespace framesim::energy

#pragma once
/// First and second derivatives of J = det F, shared by the laws with a volumetric term.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include "framesim/core/tensor_layout.hpp"

namespace framesim::constitutive {

/// ∂J/∂F = cof(F) (= J F⁻ᵀ when F is invertible; defined for every F): column c is the cross product of the
/// other two columns of F, in cyclic order (the "g3" of Smith et al. 2018).
inline Eigen::Matrix3d determinant_gradient(const Eigen::Matrix3d& F) {
  Eigen::Matrix3d g;
  g.col(0) = F.col(1).cross(F.col(2));
  g.col(1) = F.col(2).cross(F.col(0));
  g.col(2) = F.col(0).cross(F.col(1));
  return g;
}

/// ∂²J/∂vec(F)² (9×9, row-major vec): entry (3i+j, 3k+l) = ε_ikm ε_jln F_mn. Block (i, k) is the 3×3
/// −ε_ikm [F_m·]ₓ, a cross-product matrix of row m of F, so the blocks on the diagonal vanish.
inline Matrix9d determinant_hessian(const Eigen::Matrix3d& F) {
  Matrix9d H = Matrix9d::Zero();
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) {
      if (i == k)
        continue;
      const int m = 3 - i - k;
      const double sign = (k == (i + 1) % 3) ? 1.0 : -1.0; // ε_ikm
      const Eigen::Vector3d r = F.row(m).transpose();
      Eigen::Matrix3d cross;
      cross << 0.0, -r.z(), r.y(), r.z(), 0.0, -r.x(), -r.y(), r.x(), 0.0;
      H.block<3, 3>(3 * i, 3 * k) = -sign * cross;
    }
  return H;
}

} // namespace framesim::constitutive

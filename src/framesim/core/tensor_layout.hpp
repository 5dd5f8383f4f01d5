#pragma once
/// The one convention for flattening 3×3 matrices, shared by kinematics, constitutive laws and energies.
///
/// vec(M) is ROW-MAJOR: [M00, M01, M02, M10, M11, M12, M20, M21, M22]. An affine frame's DOFs are
/// q_i = [t (3), vec(A) (9)], so the point Jacobian block is w·[I₃ | I₃ ⊗ (p − c)ᵀ] (docs/derivations/kinematics.md),
/// the 9×12 deformation-gradient block acts on the same ordering, and ∂P/∂F is the 9×9 matrix ∂vec(P)/∂vec(F).
#include <Eigen/Core>

namespace framesim {

using Vector9d = Eigen::Matrix<double, 9, 1>;
using Matrix9d = Eigen::Matrix<double, 9, 9>;

/// vec(M), row-major.
inline Vector9d flatten(const Eigen::Matrix3d& M) {
  Vector9d v;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      v[3 * r + c] = M(r, c);
  return v;
}

/// The inverse of flatten().
inline Eigen::Matrix3d unflatten(const Vector9d& v) {
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      M(r, c) = v[3 * r + c];
  return M;
}

} // namespace framesim

#pragma once
/// The rotation-variant SVD of a 3×3 matrix (Irving, Teran & Fedkiw 2004; McAdams et al. 2011).
#include <Eigen/Core>

namespace framesim::constitutive {

/// F = U diag(sigma) Vᵀ with U and V proper rotations (det = +1). The singular values are sorted
/// |σ0| >= |σ1| >= |σ2|, σ0, σ1 >= 0, and σ2 carries the sign of det F: an inverted F has σ2 < 0, so that
/// R = U Vᵀ is still a rotation, the one closest to F over proper rotations.
struct RotationVariantSvd {
  Eigen::Matrix3d U = Eigen::Matrix3d::Identity(); ///< left rotation, det U = +1
  Eigen::Vector3d sigma = Eigen::Vector3d::Ones(); ///< signed singular values, same unit as F
  Eigen::Matrix3d V = Eigen::Matrix3d::Identity(); ///< right rotation, det V = +1
};

/// The rotation-variant SVD of `F`: Eigen's Jacobi SVD, then the column of U and/or V belonging to the smallest
/// singular value is negated until both are rotations, flipping the sign of σ2 each time (Irving et al. 2004).
///
/// @param F  3×3, any (finite); dimensionless for a deformation gradient
RotationVariantSvd rotation_variant_svd(const Eigen::Matrix3d& F);

} // namespace framesim::constitutive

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

/// The rotation-variant SVD of `F` (McAdams et al. 2011 in double precision): V from a cyclic Jacobi
/// eigen-decomposition of FᵀF (made a rotation by negating the column of the smallest value), then U and the signed
/// σ from the Givens QR of F V, so U is a product of rotations and σ2 takes the sign of det F. Backward stable:
/// |U diag(σ) Vᵀ − F| and the orthogonality errors are a few ulps of |F|. About 5× faster than Eigen::JacobiSVD.
///
/// @param F  3×3, any (finite); dimensionless for a deformation gradient
RotationVariantSvd rotation_variant_svd(const Eigen::Matrix3d& F);

} // namespace framesim::constitutive

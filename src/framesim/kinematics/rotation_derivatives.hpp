#pragma once
/// The rotation matrix exp([θ]×) with its exact first and second derivatives at any rotation vector θ, and the
/// nearest rotation of a 3×3 matrix (docs/derivations/rigid-frames.md, "Coordinates of a solve").
#include <array>

#include <Eigen/Core>

namespace framesim::kinematics {

/// R(θ) = exp([θ]×) and its derivatives ∂R/∂θ_k, ∂²R/∂θ_k∂θ_l, exact at every θ (not only at θ = 0). They go
/// through the unit quaternion ρ(θ) = (cos(a/2), sin(a/2) θ/a), a = |θ|, and the quadratic form
/// R(ρ) = (w² − v·v) I + 2 v vᵀ + 2 w [v]×, which is exact on unit quaternions; the scalar factors sin(a/2)/a and
/// their derivatives are series in a² below SERIES_ANGLE (no cancellation near 0) and closed forms above.
/// Smooth in θ everywhere: the map is a local diffeomorphism for |θ| < 2π, so Newton may move θ across π.
struct RotationDerivatives {
  Eigen::Matrix3d R;                                    ///< exp([θ]×)
  std::array<Eigen::Matrix3d, 3> first;                 ///< ∂R/∂θ_k
  std::array<std::array<Eigen::Matrix3d, 3>, 3> second; ///< ∂²R/∂θ_k∂θ_l (symmetric in k, l)
};

/// Below this angle (radians) the scalar factors are summed as series (each term ≤ 1e-17 of the first by the last
/// one taken); above, the closed forms lose at most a few ulps to cancellation.
inline constexpr double SERIES_ANGLE = 4.0;

/// exp([θ]×) and its first and second derivatives at θ.
RotationDerivatives rotation_exp_derivatives(const Eigen::Vector3d& theta);

/// The rotation closest to `A` in the Frobenius norm (the polar factor, with the sign of the smallest singular
/// direction flipped when det A < 0 so that the result is proper). A rotation is returned unchanged to rounding.
Eigen::Matrix3d nearest_rotation(const Eigen::Matrix3d& A);

} // namespace framesim::kinematics

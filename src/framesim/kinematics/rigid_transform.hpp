#pragma once
/// The state of a rigid frame, its exponential-map increments and its point map, with exact first and second
/// derivatives of the point map and of its deformation-gradient term (docs/derivations/rigid-frames.md).
///
/// A rigid frame i has a translation t_i and a rotation R_i, stored as a unit quaternion r_i. Its 6 DOFs are an
/// increment δ = (δt, δθ) applied on the manifold, on the left (in world axes):
///
///     t ← t + δt,    R ← exp([δθ]×) R        (r ← exp_q(δθ) ⊗ r, then re-normalised)
///
/// so δθ is a rotation vector in world axes, the conjugate generalised force is the world torque, and every
/// derivative at δ = 0 depends on the world-space arm R (p − c) only. At rest R = I, t = c (the frame's rest
/// centre); a point with rest position p maps to y(p) = R (p − c) + t. Derivatives are taken at δ = 0, at the
/// current state: a Newton step solves for δ, applies it with RigidTransform::increment and re-linearises.
///
/// Linear blending of rigid frames, x = Σ_i w_i y_i, F = Σ_i [y_i ∇w_iᵀ + w_i R_i], is a sum of one term per
/// frame, so its derivatives with respect to δ_i are those of frame i's term (scaled by w_i for x) and its
/// second derivatives have no cross-frame blocks. It collapses twisted regions (the candy-wrapper defect);
/// dual_quaternion.hpp blends rigid frames without it.
#include <span>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framesim/kinematics/point_influences.hpp"

namespace framesim::kinematics {

/// DOFs of one rigid frame: δt (3), δθ (3).
inline constexpr int RIGID_FRAME_DOFS = 6;

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix36d = Eigen::Matrix<double, 3, 6>;
using Matrix96d = Eigen::Matrix<double, 9, 6>;

/// Below this angle (radians) the exponential and logarithm maps use their Taylor series; the truncated terms are
/// O(θ⁶) < 1e-18 there, below the rounding of the closed forms (tests check the two branches meet).
inline constexpr double SMALL_ANGLE = 1e-3;

/// The cross-product matrix [v]×, [v]× u = v × u.
Eigen::Matrix3d skew(const Eigen::Vector3d& v);

/// exp_q(θ) = (cos(|θ|/2), sin(|θ|/2) θ/|θ|): the unit quaternion of the rotation by |θ| about θ/|θ|. Exact for
/// any |θ| (also |θ| ≥ π, where the real part is ≤ 0); the series branch below SMALL_ANGLE avoids 0/0.
Eigen::Quaterniond rotation_exp(const Eigen::Vector3d& theta);

/// Rodrigues' formula exp([θ]×) = I + (sin a / a) K + (2 sin²(a/2) / a²) K², K = [θ]×, a = |θ|; the half-angle form of
/// the second coefficient has no cancellation, and the series branch below SMALL_ANGLE avoids 0/0.
Eigen::Matrix3d rotation_exp_matrix(const Eigen::Vector3d& theta);

/// The rotation vector θ of a unit quaternion, |θ| ∈ [0, π] (q and −q give the same θ). At |θ| = π both ±θ
/// are valid; the one along q's vector part (after choosing the real part ≥ 0) is returned.
Eigen::Vector3d rotation_log(const Eigen::Quaterniond& rotation);

/// The state (t, R) of one rigid frame.
class RigidTransform {
public:
  /// The identity at the origin.
  RigidTransform() = default;
  /// `rotation` is normalised; a zero quaternion is an InternalError.
  RigidTransform(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation);

  /// The rest state of a frame centred at `centre`: t = c, R = I, so y(p) = p.
  static RigidTransform rest(const Eigen::Vector3d& centre) {
    return RigidTransform(centre, Eigen::Quaterniond::Identity());
  }

  [[nodiscard]] const Eigen::Vector3d& translation() const { return m_translation; }
  /// r, unit norm to rounding.
  [[nodiscard]] const Eigen::Quaterniond& rotation() const { return m_rotation; }
  /// R(r), orthonormal to rounding.
  [[nodiscard]] Eigen::Matrix3d rotation_matrix() const { return m_rotation.toRotationMatrix(); }

  /// y = R u + t for the rest offset u = p − c.
  [[nodiscard]] Eigen::Vector3d map(const Eigen::Vector3d& rest_offset) const {
    return m_rotation * rest_offset + m_translation;
  }

  /// t ← t + δt, r ← exp_q(δθ) ⊗ r re-normalised: δ = (δt, δθ), any size.
  void increment(const Vector6d& delta);
  [[nodiscard]] RigidTransform incremented(const Vector6d& delta) const {
    RigidTransform out = *this;
    out.increment(delta);
    return out;
  }

private:
  Eigen::Vector3d m_translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond m_rotation = Eigen::Quaterniond::Identity();
};

/// ∂y/∂δ at δ = 0 for y = R u + t: [I | −[a]×], a = R u (3×6).
Matrix36d rigid_point_jacobian(const RigidTransform& frame, const Eigen::Vector3d& rest_offset);

/// λ·∂²y/∂δ² at δ = 0 (6×6, symmetric): only the δθδθ block is non-zero, sym(λ aᵀ) − (λ·a) I, a = R u.
Matrix6d rigid_point_hessian(const RigidTransform& frame, const Eigen::Vector3d& rest_offset,
                             const Eigen::Vector3d& lambda);

/// Frame i's term of the linearly blended deformation gradient, F_i = y ∇wᵀ + w R (y = R u + t).
Eigen::Matrix3d rigid_gradient_term(const RigidTransform& frame, const Eigen::Vector3d& rest_offset, double weight,
                                    const Eigen::Vector3d& weight_gradient);

/// ∂vec(F_i)/∂δ at δ = 0 (9×6, vec row-major): column δt_k is vec(e_k ∇wᵀ), column δθ_k is vec([e_k]× B) with
/// B = a ∇wᵀ + w R.
Matrix96d rigid_gradient_term_jacobian(const RigidTransform& frame, const Eigen::Vector3d& rest_offset, double weight,
                                       const Eigen::Vector3d& weight_gradient);

/// Λ : ∂²F_i/∂δ² at δ = 0 (6×6, symmetric): only the δθδθ block is non-zero, sym(M) − tr(M) I with M = Λ Bᵀ,
/// B = a ∇wᵀ + w R.
Matrix6d rigid_gradient_term_hessian(const RigidTransform& frame, const Eigen::Vector3d& rest_offset, double weight,
                                     const Eigen::Vector3d& weight_gradient, const Eigen::Matrix3d& Lambda);

/// x and F of a point under linear blending of rigid frames.
struct RigidPointKinematics {
  Eigen::Vector3d x = Eigen::Vector3d::Zero(); ///< metres
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero(); ///< dimensionless
};

/// x = Σ_i w_i y_i and F = Σ_i F_i over the point's influences (frame −1 entries ignored). `frames` and
/// `rest_centres` are indexed by the influences' frame numbers. Its derivatives with respect to δ_i are
/// w_i·rigid_point_jacobian, rigid_point_hessian with w_i λ, and the rigid_gradient_term_* of frame i.
RigidPointKinematics linear_rigid_blend(std::span<const RigidTransform> frames,
                                        std::span<const Eigen::Vector3d> rest_centres, const PointInfluences& point);

} // namespace framesim::kinematics

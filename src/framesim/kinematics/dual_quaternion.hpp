#pragma once
/// Dual-quaternion skinning (DQS, Kavan et al. 2008) of rigid frames at one point, with the exact first derivatives
/// of x and F and the second derivatives of x with respect to every frame's increment
/// (docs/derivations/rigid-frames.md).
///
/// Frame i (state (t_i, R_i), rest centre c_i, rigid_transform.hpp) moves p by x = R_i p + T_i, T_i = t_i − R_i c_i,
/// the unit dual quaternion q̂_i = r_i + ε ½ T_i r_i. At a point with rigid weights w_i:
///
///     b = Σ_i w_i σ_i q̂_i,   σ_i = +1 if r_i·r_pivot ≥ 0 else −1 (pivot: the largest weight)
///     x̄(p) = (b_r p b_r* + 2 vec(b_d b_r*)) / |b_r|²
///
/// which is the point map of the unit dual quaternion ĉ = b / |b_r| with its dual part corrected,
/// ĉ_d ← ĉ_d − ĉ_r (ĉ_r·ĉ_d) (the correction only removes the scalar part of ĉ_d ĉ_r*, which x̄ does not see).
/// The sign rule makes r_i and −r_i (the same rotation) add instead of cancel; with w ≥ 0 it also keeps
/// |b_r| ≥ w_pivot > 0. σ_i is piecewise constant and is held fixed in the derivatives.
///
/// Combination with affine and quadratic frames at one point: the rigid frames are blended by DQS into one rigid
/// motion, weighted by their total weight W_r = Σ_rigid w_i, and the deformable frames are added linearly,
///
///     x = W_r x̄(p) + Σ_deformable w_j [t_j + Q_j m(p − c_j)]
///     F = x̄ ∇W_rᵀ + W_r F̄ + Σ_deformable [(t_j + Q_j m) ∇w_jᵀ + w_j Q_j ∂m/∂p]
///
/// x̄ does not change when all w_i are scaled (b and |b_r| scale together), so the raw weights give x̄ and F̄ = ∂x̄/∂p
/// directly. With Σ w = 1 the rest state gives x = p, F = I, and a rigid motion carried by every frame (rigid
/// and deformable) is reproduced exactly. DualQuaternionSkinning returns the rigid part x_r = W_r x̄,
/// F_r = x̄ ∇W_rᵀ + W_r F̄ and its derivatives; LinearMap gives the deformable part. With rigid frames only,
/// W_r = 1, ∇W_r = 0 and x_r, F_r are plain DQS.
///
/// Newton on the elastic energy uses ∂F/∂δ (exact) and drops the term P : ∂²F/∂δ² (a Gauss–Newton Hessian
/// J_Fᵀ ∂P/∂F J_F), which is not provided; the second derivative of x (for point loads, springs and contact) is.
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "framesim/kinematics/point_influences.hpp"
#include "framesim/kinematics/rigid_transform.hpp"

namespace framesim::kinematics {

using Vector8d = Eigen::Matrix<double, 8, 1>;
using Matrix8d = Eigen::Matrix<double, 8, 8>;
using Matrix86d = Eigen::Matrix<double, 8, 6>;

/// q̂ = real + ε dual. A unit dual quaternion (|real| = 1, real·dual = 0) is the rigid motion x = R(real) p + T,
/// T = 2 vec(dual ⊗ real*).
struct DualQuaternion {
  Eigen::Quaterniond real = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond dual = Eigen::Quaterniond(0.0, 0.0, 0.0, 0.0);

  /// The unit dual quaternion of x = R(rotation) p + translation: real = rotation (normalised),
  /// dual = ½ translation ⊗ real.
  static DualQuaternion from_rigid(const Eigen::Quaterniond& rotation, const Eigen::Vector3d& translation);
  /// The coefficients (real w, x, y, z, dual w, x, y, z).
  static DualQuaternion from_coefficients(const Vector8d& coefficients);
  [[nodiscard]] Vector8d coefficients() const;

  /// ĉ = q̂ / |real| with the dual part made orthogonal to the real part; precondition |real| > 0.
  [[nodiscard]] DualQuaternion normalized() const;
  /// real / |real|.
  [[nodiscard]] Eigen::Quaterniond rotation() const { return real.normalized(); }
  /// 2 vec(dual ⊗ real*) / |real|²: the translation of normalized().
  [[nodiscard]] Eigen::Vector3d translation() const;
  /// (real p real* + 2 vec(dual real*)) / |real|²: the point map of normalized().
  [[nodiscard]] Eigen::Vector3d transform(const Eigen::Vector3d& p) const;
};

/// The dual quaternion of frame `frame` with rest centre `rest_centre`: the motion p ↦ R (p − c) + t.
DualQuaternion frame_dual_quaternion(const RigidTransform& frame, const Eigen::Vector3d& rest_centre);

/// DQS of the rigid frames influencing one point, evaluated once at the current frame states.
///
/// `point.influences` lists the rigid frames only (frame −1 entries ignored); `frames` and `rest_centres` are
/// indexed by their frame numbers. Slot s is the s-th listed influence, in input order. The derivatives are with
/// respect to the increments δ_i of rigid_transform.hpp, at δ = 0. Cost: O(#slots) 8-vectors and 8×8 products.
class DualQuaternionSkinning {
public:
  /// Throws InternalError when an influence names a frame outside the spans or there is no influence.
  DualQuaternionSkinning(std::span<const RigidTransform> frames, std::span<const Eigen::Vector3d> rest_centres,
                         const PointInfluences& point);

  [[nodiscard]] int slot_count() const { return static_cast<int>(m_slots.size()); }
  [[nodiscard]] std::int32_t frame(int slot) const { return slot_data(slot).frame; }
  /// The slot of the largest weight, against which the signs are chosen.
  [[nodiscard]] int pivot_slot() const { return m_pivot; }
  /// σ_s, +1 or −1.
  [[nodiscard]] double sign(int slot) const { return slot_data(slot).sign; }
  /// W_r = Σ w_i and ∇W_r = Σ ∇w_i over the slots.
  [[nodiscard]] double rigid_weight() const { return m_rigid_weight; }
  [[nodiscard]] const Eigen::Vector3d& rigid_weight_gradient() const { return m_rigid_weight_gradient; }
  /// ĉ, the unit dual quaternion of the blended motion x̄.
  [[nodiscard]] DualQuaternion blended() const { return DualQuaternion::from_coefficients(m_b).normalized(); }

  /// x̄(p), the blended rigid motion of p, metres.
  [[nodiscard]] const Eigen::Vector3d& blended_point() const { return m_blended_point; }
  /// F̄ = ∂x̄/∂p = R̄ + (∂x̄/∂b) Σ_i σ_i q̂_i ∇w_iᵀ.
  [[nodiscard]] const Eigen::Matrix3d& blended_gradient() const { return m_blended_gradient; }
  /// x_r = W_r x̄.
  [[nodiscard]] Eigen::Vector3d point() const { return m_rigid_weight * m_blended_point; }
  /// F_r = x̄ ∇W_rᵀ + W_r F̄.
  [[nodiscard]] Eigen::Matrix3d deformation_gradient() const;

  /// ∂x_r/∂δ_i for i = frame(slot), 3×6.
  [[nodiscard]] Matrix36d point_jacobian(int slot) const;
  /// ∂vec(F_r)/∂δ_i, 9×6, vec row-major.
  [[nodiscard]] Matrix96d deformation_gradient_jacobian(int slot) const;
  /// λ·∂²x_r/∂δ_i∂δ_j, 6×6 (block (j, i) is its transpose).
  [[nodiscard]] Matrix6d point_hessian(int slot_i, int slot_j, const Eigen::Vector3d& lambda) const;
  /// λ·∂²x_r/∂δ², all slots: 6·slot_count() square, symmetric; block (s, s') is point_hessian(s, s', λ).
  [[nodiscard]] Eigen::MatrixXd point_hessian(const Eigen::Vector3d& lambda) const;

private:
  struct Slot {
    std::int32_t frame = -1;
    double weight = 0.0;
    Eigen::Vector3d weight_gradient = Eigen::Vector3d::Zero();
    double sign = 1.0;
    Vector8d q = Vector8d::Zero();   ///< q̂_i's coefficients
    Matrix86d Q = Matrix86d::Zero(); ///< ∂q̂_i/∂δ_i at δ = 0
  };

  [[nodiscard]] const Slot& slot_data(int slot) const { return m_slots[static_cast<std::size_t>(slot)]; }
  /// ∂²(λ·x̄)/∂b², 8×8.
  [[nodiscard]] Matrix8d blend_hessian(const Eigen::Vector3d& lambda) const;
  /// μ · ∂²q̂_s/∂δ², 6×6 symmetric, for a covector μ on the 8 coefficients.
  [[nodiscard]] Matrix6d frame_second_derivative(const Slot& slot, const Vector8d& mu) const;
  [[nodiscard]] Matrix6d point_hessian(int slot_i, int slot_j, const Matrix8d& Hb, const Vector8d& mu) const;

  std::vector<Slot> m_slots;
  int m_pivot = 0;
  Eigen::Vector3d m_rest_position = Eigen::Vector3d::Zero();
  double m_rigid_weight = 0.0;
  Eigen::Vector3d m_rigid_weight_gradient = Eigen::Vector3d::Zero();
  Vector8d m_b = Vector8d::Zero();                              ///< the blend b
  double m_s = 0.0;                                             ///< |b_r|²
  Eigen::Vector3d m_blended_point = Eigen::Vector3d::Zero();    ///< x̄
  Eigen::Matrix<double, 3, 8> m_jacobian_b;                     ///< ∂x̄/∂b
  Eigen::Matrix<double, 8, 3> m_weight_gradient_blend;          ///< B = Σ σ_i q̂_i ∇w_iᵀ
  Eigen::Matrix3d m_blended_gradient = Eigen::Matrix3d::Zero(); ///< F̄
};

} // namespace framesim::kinematics

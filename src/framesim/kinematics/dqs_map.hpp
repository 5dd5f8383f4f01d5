#pragma once
/// Dual-quaternion skinning over the stacked frame DOFs q: the points under two or more rigid frames, moved by the
/// DQS of their rigid frames plus the linear blending of their other frames (dual_quaternion.hpp), with the
/// Jacobians of x and F with respect to q at the current q (docs/derivations/rigid-frames.md, "Dual-quaternion
/// blending in a simulation").
///
/// A rigid frame is a frame of the model's type held to [t | R | 0] (energy::FrameCoordinates). DQS reads its state
/// as (t, R̂(A)), R̂ the nearest rotation of the linear block A, which is R itself on the rigid manifold. R̂'s
/// derivative at a rotation R is δθ = vee(skew(dA Rᵀ)), so the Jacobian with respect to rigid frame i's DOFs is
/// (∂x/∂δ_i) P_i with P_i: dq_i ↦ δ_i = (dt, vee(skew(dA Rᵀ))) (6 × dof_count(type); the quadratic block does not
/// enter). Along the manifold, dq_i = [dt | [v]× R | 0], P_i returns (dt, v): the chain rule through
/// energy::FrameCoordinates is exact, and a Newton solve, which only moves along the manifold, sees the exact
/// gradient of E(x_DQS).
///
/// Points under at most one rigid frame move the same under DQS and under linear blending (the blended motion is
/// then that frame's own), so they keep their kinematics::LinearMap; a DqsMap holds the others only (blends()).
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "framesim/kinematics/frame_type.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "framesim/kinematics/point_influences.hpp"
#include "framesim/kinematics/rigid_transform.hpp"

namespace framesim::kinematics {

/// P_i of the header comment: ∂δ/∂q_i at a frame of `type` whose linear block is the rotation R, 6 × dof_count(type).
Eigen::Matrix<double, 6, Eigen::Dynamic> rigid_tangent_projection(FrameType type, const Eigen::Matrix3d& R);

class DqsMap {
public:
  DqsMap() = default;
  /// `rigid`: #frames flags (frames that move rigidly). `points`: rest positions and influences, meant to be those
  /// that blends() (a point with one blended() influence moves as under linear blending, one with none by its other
  /// frames only: the cubature points of a blended sample may be such). InternalError for a frame outside
  /// [0, #frames). `type` AFFINE or QUADRATIC.
  DqsMap(FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions, std::span<const std::uint8_t> rigid,
         std::span<const PointInfluences> points);

  /// Whether `influence` enters the point's dual-quaternion blend: a rigid frame (flagged in `rigid`) of positive
  /// weight. A rigid frame whose weight is zero or negative at the point (fitted and extrapolated weights dip below
  /// zero at the edge of a frame's support, as do a cubature point's Taylor-shifted ones) is added linearly, as the
  /// deformable frames are: the blend's sign rule keeps |b_r| ≥ w_pivot > 0 only for non-negative weights. Its term
  /// and its share of the blend both vanish at w = 0, so the map stays continuous there.
  [[nodiscard]] static bool blended(const shape_functions::Influence& influence, std::span<const std::uint8_t> rigid);
  /// Whether `point` has two or more blended() influences: where DQS and linear blending differ.
  [[nodiscard]] static bool blends(const PointInfluences& point, std::span<const std::uint8_t> rigid);

  [[nodiscard]] FrameType frame_type() const { return m_type; }
  [[nodiscard]] std::size_t point_count() const { return m_rigid_parts.size(); }
  [[nodiscard]] std::int32_t frame_count() const { return static_cast<std::int32_t>(m_rest_centres.size()); }
  /// #frames · dof_count(type).
  [[nodiscard]] Eigen::Index dof_count() const;
  /// The point's frames: its blended() influences first, then its other ones, each in input order (frame −1
  /// dropped).
  [[nodiscard]] const std::vector<std::int32_t>& frames(std::size_t point) const { return m_frames[point]; }
  [[nodiscard]] const Eigen::Vector3d& rest_position(std::size_t point) const {
    return m_rigid_parts[point].rest_position;
  }

  /// The rigid frames' states (t, R̂(A)) in `q` (dof_count() entries), #frames entries (the identity at the frame's
  /// rest centre for the other frames).
  [[nodiscard]] std::vector<RigidTransform> rigid_states(const Eigen::VectorXd& q) const;

  /// x and F at one point, and with `jacobians` their blocks with respect to each of frames(point), in that order
  /// (3 × and 9 × dof_count(type); vec(F) row-major).
  struct Evaluation {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    Eigen::Matrix3d F = Eigen::Matrix3d::Zero();
    std::vector<PointBlock> point_blocks;
    std::vector<DeformationGradientBlock> gradient_blocks;
  };
  /// `states`: rigid_states(q).
  void evaluate(std::size_t point, std::span<const RigidTransform> states, const Eigen::VectorXd& q, bool jacobians,
                Evaluation& out) const;

  /// x at every point, metres. Parallel over points.
  [[nodiscard]] std::vector<Eigen::Vector3d> points(const Eigen::VectorXd& q) const;
  /// F at every point.
  [[nodiscard]] std::vector<Eigen::Matrix3d> deformation_gradients(const Eigen::VectorXd& q) const;

private:
  FrameType m_type = FrameType::AFFINE;
  std::vector<Eigen::Vector3d> m_rest_centres;
  std::vector<std::uint8_t> m_rigid;
  std::vector<PointInfluences> m_rigid_parts;      ///< #points, the rigid influences only
  LinearMap m_deformable;                          ///< #points, the other influences (possibly none)
  std::vector<std::vector<std::int32_t>> m_frames; ///< #points, rigid then deformable frames
};

/// A map of any points under either blending: a LinearMap over all of them, and with dual-quaternion blending a
/// DqsMap over those blends() selects, whose x and F replace the linear ones. Output maps (surfaces, voxels,
/// probes) take it, so that what is written is what the elastic energy integrates.
class SkinningMap {
public:
  SkinningMap() = default;
  /// `dqs_rigid`: #frames rigid flags for dual-quaternion blending; empty for linear blending.
  SkinningMap(FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
              std::span<const PointInfluences> points, MapOrder order, std::span<const std::uint8_t> dqs_rigid);

  [[nodiscard]] const LinearMap& linear() const { return m_linear; }
  [[nodiscard]] std::size_t point_count() const { return m_linear.point_count(); }
  [[nodiscard]] const Eigen::Vector3d& rest_position(std::size_t point) const { return m_linear.rest_position(point); }
  /// The points DQS moves (indices into the map's points), empty under linear blending.
  [[nodiscard]] const std::vector<std::size_t>& blended_points() const { return m_blended; }

  [[nodiscard]] std::vector<Eigen::Vector3d> points(const Eigen::VectorXd& q) const;
  /// Needs order >= DEFORMATION_GRADIENT.
  [[nodiscard]] std::vector<Eigen::Matrix3d> deformation_gradients(const Eigen::VectorXd& q) const;

private:
  LinearMap m_linear;
  DqsMap m_dqs;
  std::vector<std::size_t> m_blended; ///< m_dqs's points among m_linear's
};

} // namespace framesim::kinematics

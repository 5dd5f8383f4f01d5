#pragma once
/// The coordinates Newton solves for when some frames may not use every DOF of the model's frame type: rigid frames
/// (a translation and an exponential-map rotation) and affine frames of a quadratic model
/// (docs/derivations/rigid-frames.md, "Coordinates of a solve").
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/kinematics/frame_type.hpp"
#include "framesim/placement/frame.hpp"

namespace framesim::energy {

/// One frame whose motion is narrower than its DOFs: the frame matrix [t | Q] of `monomials` columns in Q (3 for
/// affine, 9 for quadratic frames) starts at full DOF `offset`.
struct ConstrainedFrame {
  Eigen::Index offset = 0;
  int monomials = 3;
  placement::FrameMotion motion = placement::FrameMotion::RIGID;
};

/// The map q = g(z) from solve coordinates z to the model's full DOFs q (the frame matrices every energy term takes).
/// Unconstrained DOFs are copied. An AFFINE frame of a quadratic model keeps t and the linear block of Q (12
/// coordinates); its quadratic coefficients are 0. A RIGID frame keeps its translation t (3 coordinates, absolute)
/// and a rotation vector θ (3) about a base rotation R_b: Q's linear block is R = exp([θ]×) R_b, the rest of Q is 0.
/// g is linear except in θ.
///
/// The base R_b is re-centred at the start of every solve (rebase), so θ stays well inside |θ| < 2π, where g is a
/// local diffeomorphism: θ is a rotation of one time or load step, and no parametrisation singularity is met over
/// any number of steps. to_local() maps full DOFs back, projecting a frame's linear block onto the nearest rotation
/// (an inertial prediction q_n + h v_n of a rigid frame is not rigid) and taking θ = log(R R_bᵀ), |θ| <= π.
///
/// With `infinitesimal` rotations (the linear law) a rigid frame's linear block is I + [θ]×, θ absolute: the rigid
/// motions of linear elasticity (the null space of its strain sym(F) − I), so that a linear model stays a quadratic
/// problem with zero strain in a rigid region. A finite rotation R would strain it by sym(R) − I = O(θ²), which the
/// linear law turns into spurious energy (a stiff inclusion made rigid then resists its own rotation).
class FrameCoordinates {
public:
  /// `frames` sorted by offset, non-overlapping, within `full_size` DOFs; monomials 3 or 9; AFFINE needs 9.
  FrameCoordinates(Eigen::Index full_size, std::vector<ConstrainedFrame> frames, bool infinitesimal = false);

  /// The coordinates of a model of motions.size() frames of `type` whose frame i moves as `motions[i]`. MODEL
  /// frames, and AFFINE frames of an affine model, are unconstrained. NODE carriers (the FEMs) take no motion.
  static FrameCoordinates of_model(kinematics::FrameType type, std::span<const placement::FrameMotion> motions,
                                   bool infinitesimal = false);

  [[nodiscard]] Eigen::Index full_size() const { return m_full_size; }
  [[nodiscard]] Eigen::Index local_size() const { return m_local_size; }
  [[nodiscard]] const std::vector<ConstrainedFrame>& frames() const { return m_frames; }
  [[nodiscard]] bool empty() const { return m_frames.empty(); }
  /// Whether g is nonlinear (some frame is RIGID, with finite rotations).
  [[nodiscard]] bool nonlinear() const { return m_rigid_count > 0 && !m_infinitesimal; }
  [[nodiscard]] bool infinitesimal() const { return m_infinitesimal; }

  /// The same frames shifted by `offset` full DOFs, appended to `out` (stacking bodies: simulation::World).
  void append_shifted(Eigen::Index offset, std::vector<ConstrainedFrame>& out) const;

  /// q = g(z) into `q` (resized).
  void to_full(const Eigen::VectorXd& z, Eigen::VectorXd& q) const;
  /// z for full DOFs `q` (resized): unconstrained entries copied, constrained frames projected (see above).
  void to_local(const Eigen::VectorXd& q, Eigen::VectorXd& z) const;
  /// R_b ← the nearest rotation of each rigid frame's linear block in `q`, so that to_local(q) has θ = 0.
  void rebase(const Eigen::VectorXd& q);

  /// The local DOF mask of a full one: a coordinate is fixed when the full DOFs it moves are all fixed. Throws
  /// InputError naming `where` when a constrained frame is fixed in part (only some of the DOFs it moves).
  [[nodiscard]] std::vector<std::uint8_t> local_mask(std::span<const std::uint8_t> full,
                                                     const std::string& where) const;

  /// The Jacobian G = ∂q/∂z at z (full_size × local_size). Its structure does not depend on z (entries that
  /// vanish at some z are stored as zeros), so a pattern built from it once stays valid.
  [[nodiscard]] Eigen::SparseMatrix<double> jacobian(const Eigen::VectorXd& z) const;
  /// The curvature of g contracted with a full gradient: C = Σ_k g_k ∂²q_k/∂z², as triplets (the θθ block of
  /// each rigid frame; zero elsewhere). With `project`, each block is projected to positive semi-definite.
  void add_curvature(const Eigen::VectorXd& z, const Eigen::VectorXd& full_gradient, bool project,
                     std::vector<Eigen::Triplet<double>>& out) const;

private:
  Eigen::Index m_full_size = 0;
  Eigen::Index m_local_size = 0;
  std::vector<ConstrainedFrame> m_frames;
  std::vector<Eigen::Index> m_local_offsets; ///< per constrained frame: its first local coordinate
  std::vector<Eigen::Matrix3d> m_base;       ///< per constrained frame: R_b (identity for AFFINE)
  int m_rigid_count = 0;
  bool m_infinitesimal = false;
};

} // namespace framesim::energy

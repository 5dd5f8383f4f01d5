#pragma once
/// A stiffness split into parts, each kept in the frame of its own rotation: the relaxed stiffness under the
/// corotational law (docs/derivations/relaxed-stiffness.md, "Corotation"), and the samples' stiffness warped by one
/// rotation per sample (energy/sample_parts.hpp).
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/constitutive/rotation_variant_svd.hpp"
#include "framesim/core/tensor_layout.hpp"
#include "framesim/energy/block_pattern.hpp"
#include "framesim/energy/energy_term.hpp"
#include "framesim/energy/stiffness_part.hpp"
#include "framesim/kinematics/frame_type.hpp"

namespace framesim::energy {

/// E(q) = Σ_p ½ r_pᵀ K_p r_p,  r_p = R_pᵀ q − q_rest,
///
/// over parts p (StiffnessPart: the relaxed stiffness's parts, Σ_p K_p = K_c, or one per sample), where R_pᵀ q
/// rotates every 3-vector of the frames' DOFs (each frame's translation and each column of its Q) by R_pᵀ, and R_p
/// is the rotation of the polar decomposition of the part's deformation gradient F_p = I + G_p (q − q_rest). A frame
/// field moved rigidly, x → R x + b, gives F_p = R for every part and r_p a translation, which K_p does not see: the
/// energy is invariant under rigid motions of any size, and at small displacements it is ½ Δqᵀ (Σ_p K_p) Δq to
/// second order. The gradient is exact (with the rotation's derivative, constitutive::rotation_derivative); the
/// Hessian is Σ_p J_pᵀ K_p J_p with J_p = ∂r_p/∂q (Gauss–Newton, PSD, what solve::Tangent::PROJECTED gets) plus the
/// terms of the force f_p = K_p r_p times R_p's first and second derivatives (the latter, a 9×9 matrix of F_p alone,
/// by central differences of the closed-form ∂R/∂F).
///
/// Parts on all DOFs (StiffnessPart::dofs empty) make the Hessian dense; parts on a few frames each give it the
/// block pattern of the frame pairs that share a part.
/// The frames' DOFs `q` with every 3-vector (each frame's translation and each column of its Q) multiplied by M,
/// into `out` (sized like q; not q itself).
void turn_dofs(kinematics::FrameType type, const Eigen::VectorXd& q, const Eigen::Matrix3d& M, Eigen::VectorXd& out);

class CorotatedPartsEnergy final : public EnergyTerm {
public:
  /// `parts` of frames of `type` whose rest DOFs are `rest`. `project_rigid_modes`: take P K_p P, P the orthogonal
  /// projector off the part's infinitesimal rigid motions at rest (3 translations, 3 rotations), so that a rigid
  /// motion costs nothing in floating point (for K_p whose null space holds them only to the round-off of fine
  /// solves, as the relaxed stiffness's parts).
  CorotatedPartsEnergy(kinematics::FrameType type, Eigen::VectorXd rest, std::span<const StiffnessPart> parts,
                       bool project_rigid_modes = true);

  [[nodiscard]] Eigen::Index dof_count() const override { return m_rest.size(); }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override;
  void add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian_pattern() const override;
  void add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                          std::span<const std::int32_t> slots, std::span<double> values) const override;
  /// Matrix-free: each part's rotation terms are formed once per q (and tangent), then a product costs one
  /// multiplication by each K_p and a few 3T × 3 products per part (no 3T × 3T turned blocks).
  [[nodiscard]] bool hessian_products() const override { return true; }
  void add_hessian_times(const Eigen::VectorXd& q, solve::Tangent tangent, double weight, const Eigen::VectorXd& v,
                         Eigen::VectorXd& out) const override;

  /// R_p of every part at q (the order of RelaxedStiffness::parts).
  [[nodiscard]] std::vector<Eigen::Matrix3d> rotations(const Eigen::VectorXd& q) const;
  [[nodiscard]] std::size_t part_count() const { return m_parts.size(); }
  /// Part p's rotation at q and ∂vec(R_p)/∂vec(F_p) (9×9, row-major vec), for terms that turn with the parts.
  struct PartRotation {
    Eigen::Matrix3d R;
    Eigen::Matrix<double, 9, 9> dR_dF;
  };
  [[nodiscard]] PartRotation part_rotation(std::size_t p, const Eigen::VectorXd& q) const;
  /// g += weight · (∂vec(F_p)/∂q)ᵀ v: a 9-vector on F_p back to the frames' DOFs.
  void add_part_gradient_transpose(std::size_t p, const Eigen::Matrix<double, 9, 1>& v, double weight,
                                   Eigen::VectorXd& g) const;

private:
  /// A part's state at the last q it was evaluated at (workspaces: no allocation once sized).
  struct State {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Matrix3d F = Eigen::Matrix3d::Identity(); ///< F_p at that q
    constitutive::RotationVariantSvd svd;            ///< of F_p, for the rotation's derivatives
    Eigen::MatrixXd q;                               ///< T × 3: the part's DOFs at q
    Eigen::MatrixXd r;      ///< T × 3: R_pᵀ q − q_rest, row b = (R_pᵀ q_b − rest_b)ᵀ
    Eigen::VectorXd f;      ///< 3T: K_p r (component-major)
    Eigen::VectorXd force;  ///< 3T: ∂E_p/∂q in the local order (with the rotation's share)
    Eigen::MatrixXd turned; ///< T × 3: R_p f_b as rows
    double energy = 0.0;
    /// prepare_rotation_terms()'s 3T × 3 workspaces (per twist mode k: u_k, a_k, c_k, Gᵀ t_k, K u_k, ...) and 9 × 3T.
    Eigen::MatrixXd U, A, C, Gt, KU, cross, GtE, SG;
    Matrix9d second = Matrix9d::Zero(); ///< with the stress terms: the symmetrised Hessian in F of ⟨R(F), M⟩
    Eigen::Vector3d lambda = Eigen::Vector3d::Zero(); ///< the twist modes' eigenvalues of ∂R/∂F
    Eigen::VectorXd x, y, z; ///< add_hessian_times(): the part's share of v, of the product, and K_p times it (3T)
  };
  struct Part {
    /// DOF of the frames at component-major local index i = c · T + b: component c of 3-vector b (T vectors).
    std::vector<Eigen::Index> order;
    Eigen::Index vectors = 0; ///< T
    Eigen::MatrixXd K;        ///< 3T × 3T in the local order
    Eigen::MatrixXd G;        ///< 9 × 3T in the local order
    Eigen::MatrixXd rest;     ///< T × 3: q_rest in the local order
    /// Block pattern: for local index i, the frame slot (into `blocks`) and the DOF within the frame.
    std::vector<std::int32_t> slot, within;
    std::vector<std::int64_t> blocks; ///< slots² block indices of m_pattern, column slot major
    mutable State state;
  };
  /// F_p at q.
  [[nodiscard]] Eigen::Matrix3d deformation(const Part& part, const Eigen::VectorXd& q) const;
  /// F_p at q, and its rotation-variant SVD.
  [[nodiscard]] constitutive::RotationVariantSvd deformation_svd(const Part& part, const Eigen::VectorXd& q) const;
  /// Fills part.state at q: R_p, r_p, f_p and the energy, and with `force` the gradient's share.
  void evaluate(const Part& part, const Eigen::VectorXd& q, bool force) const;
  /// The gradient's share of a part evaluated without it (evaluate(..., false) done at the q wanted).
  void evaluate_force(const Part& part) const;
  /// evaluate() of every part at q, unless their states are of q already (with the force when `force`): the energy,
  /// the gradient and the Hessian at one q (a Newton iterate) share one evaluation.
  void evaluate_all(const Eigen::VectorXd& q, bool force) const;
  /// ∂²E/∂q²: Σ_p of J_pᵀ K_p J_p (J_p = ∂r_p/∂q) and, with `stress`, the terms of f_p times the rotation's
  /// derivative (add_rotation_terms()); into m_hessian (dense), or m_blocks (the block pattern's values).
  void assemble_hessian(const Eigen::VectorXd& q, bool stress) const;
  /// Part p's Hessian in its local order at q, symmetrised, into `out` (3T × 3T at least).
  void part_hessian(const Part& part, const Eigen::VectorXd& q, bool stress, Eigen::MatrixXd& KR,
                    Eigen::MatrixXd& out) const;
  /// The terms of the part's Hessian that come from R_p's derivative (evaluate() at q done), into its state:
  /// H_rot = cross Gtᵀ + Gt crossᵀ + GtE Gtᵀ (+ Gᵀ second G with the stress terms). The factors the products use
  /// (U, C, Gt, λ, second) always; with `assembly` also cross and GtE (three multiplications by K_p).
  void prepare_rotation_terms(const Part& part, bool stress, bool assembly) const;
  /// prepare_rotation_terms()'s cross and GtE.
  void prepare_assembly_terms(const Part& part, bool stress) const;
  /// prepare_rotation_terms()'s second (the stress terms' 9 × 9 Hessian in F of ⟨R(F), M⟩).
  void prepare_stress_second(const Part& part) const;
  /// H += the rotation terms (prepare_rotation_terms() done), local order.
  void add_rotation_terms(const Part& part, bool stress, Eigen::Ref<Eigen::MatrixXd> H) const;

  Eigen::VectorXd m_rest;
  std::vector<Part> m_parts;
  bool m_dense = true;                                   ///< a part acts on all DOFs: a dense Hessian
  BlockPattern m_pattern;                                ///< otherwise the frame pairs that share a part
  std::vector<std::int32_t> m_positions;                 ///< m_pattern.assembled_positions()
  mutable std::vector<double> m_blocks;                  ///< assemble_hessian()'s block values
  mutable Eigen::MatrixXd m_hessian;                     ///< assemble_hessian()'s dense result
  mutable std::vector<Eigen::MatrixXd> m_turn, m_turned; ///< assemble_hessian()'s per-part workspaces, a batch
  mutable Eigen::VectorXd m_state_q;                     ///< the q of every part's state (empty: none), ...
  mutable bool m_state_force = false;                    ///< ... with the gradient's share
  mutable Eigen::VectorXd m_products_q;                  ///< the q (and tangent) the parts' rotation terms are of
  mutable bool m_products_stress = false;
  mutable bool m_products_valid = false; ///< the parts' states hold the rotation terms of m_products_q
};

} // namespace framesim::energy

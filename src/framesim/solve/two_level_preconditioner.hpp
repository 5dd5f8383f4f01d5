#pragma once
/// A two-level preconditioner for conjugate gradients on large symmetric positive definite systems: block Jacobi
/// smoothing on the fine unknowns and an exact solve on a coarse space (for the FEM, the trilinear field of the
/// same mesh: p-multigrid from 20-node to 8-node hexahedra).
#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace framesim::solve {

/// The coarse space of a system A x = b: x ≈ P y. `prolongation` is A.rows() × m with linearly independent
/// columns; `blocks` partitions the unknowns into consecutive groups (a node's components) that the smoother
/// inverts together, sizes 1..3 summing to A.rows() (empty: one unknown per block).
struct CoarseSpace {
  Eigen::SparseMatrix<double> prolongation;
  std::vector<std::int8_t> blocks;
};

/// M⁻¹ for preconditioned CG, the symmetric two-grid cycle:
///   z  = ω D⁻¹ r                       (pre-smoothing, D the blocks of A)
///   z += P A_c⁻¹ Pᵀ (r − A z)           (coarse correction, A_c = Pᵀ A P, Galerkin, factorised by CHOLMOD)
///   z += ω D⁻¹ (r − A z)                (post-smoothing)
/// With ω < 2 / λ_max(D⁻¹ A) the cycle is symmetric positive definite, so CG converges on it; ω = 1.1 / λ̂ with λ̂
/// the power-iteration estimate of λ_max raised by 10%. The coarse space carries what block Jacobi cannot reduce
/// (the smooth, long-range part), and, being built from the same elements, it sees the material's jumps.
class TwoLevelPreconditioner {
public:
  TwoLevelPreconditioner();
  ~TwoLevelPreconditioner();
  TwoLevelPreconditioner(TwoLevelPreconditioner&&) noexcept;
  TwoLevelPreconditioner& operator=(TwoLevelPreconditioner&&) noexcept;
  TwoLevelPreconditioner(const TwoLevelPreconditioner&) = delete;
  TwoLevelPreconditioner& operator=(const TwoLevelPreconditioner&) = delete;

  /// Sets up on `A` (square, compressed, symmetric, both triangles stored). Returns false when A_c or a smoother
  /// block is not positive definite (A is then not either, or P is rank deficient).
  bool compute(const Eigen::SparseMatrix<double>& A, const CoarseSpace& space);
  /// z = M⁻¹ r (z resized); `A` is the matrix of compute() (or one equal to it).
  void apply(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& r, Eigen::VectorXd& z) const;

  [[nodiscard]] Eigen::Index coarse_size() const { return m_P.cols(); }
  [[nodiscard]] double smoothing_weight() const { return m_omega; }

private:
  /// z = D⁻¹ r block by block.
  void smooth(const Eigen::VectorXd& r, Eigen::VectorXd& z) const;

  Eigen::SparseMatrix<double> m_P;
  Eigen::SparseMatrix<double, Eigen::RowMajor> m_Pt; ///< Pᵀ, for a product parallel over coarse rows
  struct Coarse;                                     ///< the factorisation of A_c (CHOLMOD, kept out of this header)
  std::unique_ptr<Coarse> m_coarse;
  std::vector<Eigen::Index> m_block_start;      ///< #blocks + 1
  std::vector<Eigen::Matrix3d> m_block_inverse; ///< the top-left size × size part is D_b⁻¹
  double m_omega = 1.0;
  mutable Eigen::VectorXd m_t, m_Az, m_rc, m_yc;
};

} // namespace framesim::solve

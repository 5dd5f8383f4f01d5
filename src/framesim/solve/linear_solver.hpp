#pragma once
/// Sparse symmetric linear solves with a cached symbolic factorisation.
#include <memory>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/solve/two_level_preconditioner.hpp"

namespace framesim::solve {

enum class LinearSolverKind {
  AUTO,            ///< DENSE_LDLT below 200 unknowns; TWO_LEVEL_CG from TWO_LEVEL_MIN_UNKNOWNS unknowns when a
                   ///< coarse space is set; SUPERNODAL_LLT otherwise
  SIMPLICIAL_LDLT, ///< Eigen::SimplicialLDLT (AMD ordering)
  SUPERNODAL_LLT,  ///< SuiteSparse CHOLMOD supernodal Cholesky (through Eigen's CholmodSupport)
  DENSE_LDLT,      ///< Eigen::LDLT on the dense matrix (tiny systems)
  TWO_LEVEL_CG,    ///< conjugate gradients with the two-level preconditioner of the coarse space
                   ///< (TwoLevelPreconditioner): no factor of A, only of the coarse operator
};

std::string_view to_string(LinearSolverKind kind);

/// Solves A x = b for symmetric positive (semi-)definite A. The symbolic analysis is done on the first
/// factorize() and reused while the sparsity pattern stays the same (checked: it is redone if it changes).
/// Patterns and matrices are recognised by fingerprints (a 64-bit hash of the pattern, one of the values), not by
/// copies of A, which at 10⁵–10⁶ unknowns would cost as much memory as A.
class LinearSolver {
public:
  explicit LinearSolver(LinearSolverKind kind = LinearSolverKind::AUTO);
  ~LinearSolver();
  LinearSolver(LinearSolver&&) noexcept;
  LinearSolver& operator=(LinearSolver&&) noexcept;
  LinearSolver(const LinearSolver&) = delete;
  LinearSolver& operator=(const LinearSolver&) = delete;

  /// Numeric factorisation of A (square, symmetric, both triangles stored). Returns false when the matrix is
  /// numerically not positive definite (CHOLMOD) or singular (LDLT); no exception. When A is compressed and
  /// has the fingerprints of the matrix of the last factorisation, and that one succeeded, it is kept: a linear
  /// law's constant Hessian is factorised once. TWO_LEVEL_CG sets up its preconditioner instead and keeps a
  /// reference to A, which must outlive the solves that follow (as Newton's workspace does).
  bool factorize(const Eigen::SparseMatrix<double>& A);
  /// x = A⁻¹ b with the last successful factorisation. Returns false when the result is not finite.
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x) const;

  /// Lagged factorisation (off by default; sparse solvers with at least LAGGED_MIN_UNKNOWNS unknowns): factorize()
  /// of a matrix with the last factorisation's pattern factorises nothing but keeps a reference to A (which must
  /// outlive the solves that follow, as Newton's workspace does), and solve() runs conjugate gradients on A
  /// preconditioned by the last factorisation, to a relative residual of LAGGED_TOLERANCE. A fresh factorisation
  /// is made when CG does not converge in LAGGED_MAX_ITERATIONS (then solve() answers like a direct solve: false
  /// when A is not positive definite), and at the next factorize() after a CG solve needed more than
  /// LAGGED_REFRESH_ITERATIONS. When CG meets negative curvature (pᵀAp <= 0, a proof that A is not positive
  /// definite), solve() returns false at once. For Newton on slowly changing Hessians (implicit steps): one
  /// factorisation serves many iterations and steps.
  void set_lagged_factorization(bool on);
  static constexpr Eigen::Index LAGGED_MIN_UNKNOWNS = 1000;
  static constexpr double LAGGED_TOLERANCE = 1e-10;
  static constexpr int LAGGED_MAX_ITERATIONS = 40;
  static constexpr int LAGGED_REFRESH_ITERATIONS = 12;

  /// The coarse space of TWO_LEVEL_CG (and of AUTO's choice of it), for the matrices factorize() will be given.
  void set_coarse_space(CoarseSpace space);
  [[nodiscard]] bool has_coarse_space() const;
  static constexpr Eigen::Index TWO_LEVEL_MIN_UNKNOWNS = 150000;
  /// TWO_LEVEL_CG stops at this relative residual, and fails after TWO_LEVEL_MAX_ITERATIONS.
  static constexpr double TWO_LEVEL_TOLERANCE = 1e-11;
  static constexpr int TWO_LEVEL_MAX_ITERATIONS = 2000;
  /// Solves done by preconditioned CG (lagged or two-level), and their CG iterations in all.
  [[nodiscard]] int lagged_solves() const;
  [[nodiscard]] int lagged_iterations() const;
  /// Whether the last successful solve() was answered by preconditioned CG (lagged or two-level) meeting its
  /// relative residual, rather than by a factorisation of A.
  [[nodiscard]] bool last_solve_iterative() const;
  /// The solver actually used (AUTO resolved at the first factorize()).
  [[nodiscard]] LinearSolverKind kind() const;
  /// Number of symbolic analyses done so far (1 for a fixed pattern).
  [[nodiscard]] int symbolic_factorizations() const;
  /// Numeric factorisations done so far, and factorize() calls that kept the last one (same matrix).
  [[nodiscard]] int numeric_factorizations() const;
  [[nodiscard]] int reused_factorizations() const;

private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

} // namespace framesim::solve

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
  /// Drops the last factorisation (not the symbolic analysis): the next factorize() factorises its matrix afresh,
  /// as a new solver would, so what follows no longer depends on earlier matrices.
  void discard_factorization();
  static constexpr Eigen::Index LAGGED_MIN_UNKNOWNS = 1000;
  static constexpr double LAGGED_TOLERANCE = 1e-10;
  static constexpr int LAGGED_MAX_ITERATIONS = 40;
  static constexpr int LAGGED_REFRESH_ITERATIONS = 12;

  /// A symmetric linear operator v → A v, for solve_preconditioned().
  class Operator {
  public:
    virtual void apply(const Eigen::VectorXd& v, Eigen::VectorXd& out) const = 0;

  protected:
    Operator() = default;
    ~Operator() = default;
    Operator(const Operator&) = default;
    Operator& operator=(const Operator&) = default;
  };
  /// Whether solve_preconditioned() can run on a system of n unknowns: a direct factorisation (not TWO_LEVEL_CG)
  /// of n unknowns is at hand, and no fresh one is due (see below).
  [[nodiscard]] bool can_precondition(Eigen::Index n) const;
  /// x ≈ A⁻¹ b by conjugate gradients on `A`, given by its products only (a Hessian that is never assembled),
  /// preconditioned by the last factorisation (of an earlier matrix), to a relative residual of PRODUCTS_TOLERANCE
  /// within PRODUCTS_MAX_ITERATIONS. Returns false when CG does not converge, meets negative curvature or the result
  /// is not finite; then, and after a solve that needed more than PRODUCTS_REFRESH_ITERATIONS, a fresh
  /// factorisation is due: can_precondition() is false until factorize() has made one (the caller assembles A).
  /// Counts in lagged_solves() and lagged_iterations(); last_solve_iterative() is true after a successful one.
  bool solve_preconditioned(const Operator& A, const Eigen::VectorXd& b, Eigen::VectorXd& x);
  /// An inexact Newton step (Dembo, Eisenstat & Steihaug 1982): a relative residual of 1e-6 keeps Newton's
  /// convergence down to any gradient tolerance, and changes a one-iteration step by 1e-6 of itself, far below its
  /// own error. CG needs about half the iterations of the 1e-10 that LAGGED_TOLERANCE asks of the assembled matrix.
  static constexpr double PRODUCTS_TOLERANCE = 1e-6;
  /// Past this many iterations a fresh factorisation pays: right after one CG needs 1–2 iterations, and the
  /// Hessian's drift (rotations of the corotated tangent) adds about one per implicit step. Measured on the
  /// step-rate scenes (docs/performance.md, "Matrix-free Newton steps"): 3, 5 and 8 give 1.14, 1.14 and 1.31 ms
  /// at 10 frames and 31.0, 25.8 and 25.2 ms at 100 frames.
  static constexpr int PRODUCTS_REFRESH_ITERATIONS = 5;
  /// Beyond this the factorisation is too stale to be worth more products (or the operator is indefinite without
  /// CG having met the proof yet): assembling and factorising costs less.
  static constexpr int PRODUCTS_MAX_ITERATIONS = 3 * PRODUCTS_REFRESH_ITERATIONS;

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

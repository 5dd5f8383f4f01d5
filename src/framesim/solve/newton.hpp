#pragma once
/// Newton's method with backtracking line search on an Objective (static equilibrium, implicit steps).
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "framesim/solve/linear_solver.hpp"
#include "framesim/solve/objective.hpp"

namespace framesim::solve {

struct NewtonOptions {
  int max_iterations = 50;
  double gradient_tolerance = 1e-8; ///< converged when |∇E| <= tol · max(1, |∇E(q₀)|) ...
  double step_tolerance = 1e-12;    ///< ... or when the Newton step |Δq| <= tol · max(1, |q|), or at round-off:
                                    ///< |∇E| <= √tol · |∇E(q₀)| and the energy cannot be lowered further,
                                    ///< or after a full step solved by CG on a quadratic objective
  double armijo = 1e-4;             ///< sufficient decrease: E(q + αΔq) <= E(q) + armijo·α·∇E·Δq
  double backtrack = 0.5;           ///< α ← backtrack·α
  int max_line_search_steps = 40;
  LinearSolverKind linear_solver = LinearSolverKind::AUTO;
  /// When the configured Hessian does not factorise (or gives no descent direction), retry with the projected
  /// tangent (Tangent::PROJECTED) before shifting the diagonal: the exact Hessian's quadratic convergence where it
  /// is positive definite, a projected Newton step where it is not. After such a fallback the next 4 iterations
  /// (counted in the NewtonWorkspace, so across the solves that share it) take the projected Hessian at once.
  bool projected_fallback = true;
  /// LinearSolver::set_lagged_factorization: on systems of 1,000+ unknowns, CG preconditioned by the last
  /// factorisation instead of a factorisation per iteration (refreshed when CG slows down).
  bool lagged_factorization = true;
  /// With lagged_factorization, on objectives that compute Hessian products without assembling
  /// (Objective::hessian_products): once a Hessian has been factorised, each Newton system is solved by conjugate
  /// gradients on products, preconditioned by that factorisation (LinearSolver::solve_preconditioned), on systems of
  /// any size; the Hessian is assembled and factorised afresh only when CG fails or slows down. An inexact Newton
  /// step (LinearSolver::PRODUCTS_TOLERANCE, 1e-6 relative residual) without an assembly per iteration: the same
  /// converged solution, and a one-iteration step within 1e-6 of the exactly solved one.
  bool hessian_products = true;
  /// An extra step criterion (empty: none): converged (CONVERGED_STEP) once the full Newton step Δq satisfies it,
  /// e.g. contact's "no collision point moves by more than a fraction of d̂" (IPC's displacement criterion), where
  /// projected barrier Hessians converge linearly and the relative step_tolerance would take hundreds of
  /// iterations for sub-micrometre motions.
  std::function<bool(const Eigen::VectorXd& dq)> step_converged;
};

enum class SolveStatus {
  CONVERGED_GRADIENT,  ///< gradient norm below tolerance
  CONVERGED_STEP,      ///< Newton step below tolerance
  CONVERGED_ROUNDOFF,  ///< the energy cannot be lowered beyond round-off and the gradient left is round-off
  MAX_ITERATIONS,      ///< iteration cap reached
  LINE_SEARCH_FAILED,  ///< no step length decreased the energy
  NOT_FINITE,          ///< NaN or inf in the energy, gradient or step at the start or after a step
  LINEAR_SOLVE_FAILED, ///< the Hessian could not be factorised even with regularisation
};

std::string_view to_string(SolveStatus status);

/// What happened in a solve: returned instead of thrown (a failed solve is an outcome, like Eigen's info()).
struct SolveReport {
  SolveStatus status = SolveStatus::MAX_ITERATIONS;
  int iterations = 0;
  double initial_energy = 0.0;
  double energy = 0.0;
  double initial_gradient_norm = 0.0;
  double gradient_norm = 0.0;
  double step_norm = 0.0;
  int line_search_backtracks = 0; ///< total over all iterations
  int regularisations = 0;        ///< iterations that needed a diagonal shift to factorise
  int projected_iterations = 0;   ///< iterations that took the projected Hessian (NewtonOptions::projected_fallback)
  [[nodiscard]] bool converged() const {
    return status == SolveStatus::CONVERGED_GRADIENT || status == SolveStatus::CONVERGED_STEP ||
           status == SolveStatus::CONVERGED_ROUNDOFF;
  }
  /// One line for logs and error messages, e.g. "converged (gradient) in 4 iterations, |g| = 3.1e-11".
  [[nodiscard]] std::string summary() const;
};

/// What newton() keeps between calls so that a solve does not allocate once warm (the Hessian with its fixed
/// pattern, the vectors). Optional: newton() makes a local one when given none.
struct NewtonWorkspace {
  Eigen::SparseMatrix<double> H;
  std::vector<std::int32_t> diagonal; ///< index of each diagonal entry among H's values (−1: not in the pattern)
  std::vector<double> unshifted;      ///< H's values before a diagonal shift
  int projected_ahead = 0;            ///< iterations left that take the projected Hessian first (projected_fallback)
  Eigen::VectorXd g, rhs, dq, trial, trial_g;
};

/// Minimises `objective` from `q` (updated in place; on failure it holds the last accepted iterate, which has an
/// energy no larger than the start). Each iteration solves ∇²E Δq = −∇E (with a growing diagonal shift when the
/// factorisation fails or Δq is not a descent direction), then backtracks until the Armijo condition holds, so
/// the energy decreases monotonically. The linear solver keeps its symbolic factorisation across iterations, and
/// with options.hessian_products its last factorisation preconditions CG on Hessian products.
/// The Hessian is taken with Objective::hessian_into() into `workspace` (its fixed pattern reused across solves).
SolveReport newton(const Objective& objective, Eigen::VectorXd& q, const NewtonOptions& options,
                   LinearSolver* solver = nullptr, NewtonWorkspace* workspace = nullptr);

} // namespace framesim::solve

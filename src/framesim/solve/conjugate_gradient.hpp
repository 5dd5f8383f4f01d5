#pragma once
/// Preconditioned conjugate gradients for large sparse symmetric positive definite systems whose Cholesky factor
/// does not fit in memory (the reference FEM at 10⁵–10⁶ DOFs: docs/design/014-reference-fem-memory.md).
#include <memory>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace framesim::solve {

enum class Preconditioner {
  INCOMPLETE_CHOLESKY, ///< Eigen::IncompleteCholesky (threshold ICT with AMD ordering and diagonal scaling)
  BLOCK_JACOBI,        ///< the inverses of A's 3×3 diagonal blocks (one per node of a FEM mesh)
};

std::string_view to_string(Preconditioner kind);
bool parse_preconditioner(std::string_view name, Preconditioner& out);

struct ConjugateGradientOptions {
  double tolerance = 1e-10; ///< converged when |b − A x| <= tolerance · |b|
  int max_iterations = 20000;
  Preconditioner preconditioner = Preconditioner::INCOMPLETE_CHOLESKY;
};

/// Solves A x = b by conjugate gradients preconditioned by M ≈ A. compute(A) builds M and keeps a reference to A,
/// which must stay alive and unchanged until the solves that follow are done. The products with A take A's full
/// storage (both triangles, solve::symmetric_times, parallel over columns); M is built from A's values, so a
/// preconditioner never costs more memory than about one more copy of A's lower triangle.
class ConjugateGradient {
public:
  explicit ConjugateGradient(const ConjugateGradientOptions& options = {});
  ~ConjugateGradient();
  ConjugateGradient(ConjugateGradient&&) noexcept;
  ConjugateGradient& operator=(ConjugateGradient&&) noexcept;

  void set_options(const ConjugateGradientOptions& options);
  [[nodiscard]] const ConjugateGradientOptions& options() const;

  /// Builds the preconditioner for A (square, compressed, symmetric with both triangles stored). Returns false when
  /// it cannot be built (a diagonal block or the incomplete factor is not positive definite).
  bool compute(const Eigen::SparseMatrix<double>& A);
  /// x = A⁻¹ b from x = 0, to options().tolerance. Returns false when CG does not converge in max_iterations, meets
  /// pᵀAp <= 0 (then A is not positive definite) or the result is not finite.
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd& x);

  /// Iterations of the last solve(), and its relative residual |b − A x| / |b| (the recurrence's).
  [[nodiscard]] int iterations() const;
  [[nodiscard]] double relative_residual() const;
  /// The last solve() ended at pᵀAp <= 0.
  [[nodiscard]] bool negative_curvature() const;

private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

} // namespace framesim::solve

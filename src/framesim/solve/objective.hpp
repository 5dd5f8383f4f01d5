#pragma once
/// What a Newton solver minimises: a scalar function of the stacked DOFs with gradient and sparse Hessian.
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace framesim::solve {

/// A twice-differentiable objective E(q) (PolyFEM's Form: Newton sees only this).
/// value() may return +inf for inadmissible states (e.g. inverted elements of a law undefined there): the line
/// search then backs off. The Hessian's sparsity pattern must not depend on q, so the symbolic factorisation is
/// computed once.
class Objective {
public:
  virtual ~Objective() = default;
  /// Number of DOFs.
  [[nodiscard]] virtual Eigen::Index size() const = 0;
  /// E(q).
  [[nodiscard]] virtual double value(const Eigen::VectorXd& q) const = 0;
  /// ∇E(q), size() entries.
  [[nodiscard]] virtual Eigen::VectorXd gradient(const Eigen::VectorXd& q) const = 0;
  /// ∇²E(q), size() × size(), symmetric (both triangles stored), positive semi-definite where the caller asked
  /// for projected tangents.
  [[nodiscard]] virtual Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const = 0;

  Objective() = default;
  Objective(const Objective&) = default;
  Objective& operator=(const Objective&) = default;
  Objective(Objective&&) = default;
  Objective& operator=(Objective&&) = default;
};

} // namespace framesim::solve

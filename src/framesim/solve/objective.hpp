#pragma once
/// What a Newton solver minimises: a scalar function of the stacked DOFs with gradient and sparse Hessian.
#include <cstdint>
#include <span>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace framesim::solve {

/// Which Hessian an objective assembles.
enum class Tangent {
  CONFIGURED, ///< as the objective was set up: exact, or projected where a term always projects
  PROJECTED,  ///< every material point's tangent ∂P/∂F projected to PSD (Newton's fallback when CONFIGURED does
              ///< not factorise); objectives without such a projection return their configured Hessian
};

/// A twice-differentiable objective E(q) (PolyFEM's Form: Newton sees only this).
/// value() may return +inf for inadmissible states (e.g. inverted elements of a law undefined there): the line
/// search then backs off. The Hessian's sparsity pattern must not depend on q, so the symbolic factorisation is
/// computed once.
///
/// Two ways to get the Hessian: hessian() returns a new matrix (simple, allocates); hessian_into() and
/// add_hessian_values() write the values into a pattern fixed at set-up (hessian_pattern()), which objectives made
/// of energy terms do without allocating once warm: what the Newton loop uses. Objectives keep workspaces
/// (mutable), so calls on one object must not overlap; each call may run in parallel internally (TBB).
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

  /// ∇E(q) into g (resized to size()). Default: g = gradient(q).
  virtual void gradient_into(const Eigen::VectorXd& q, Eigen::VectorXd& g) const { g = gradient(q); }
  /// The fixed pattern of the Hessian (compressed, values zero). Default: the pattern of hessian(0).
  [[nodiscard]] virtual Eigen::SparseMatrix<double> hessian_pattern() const;
  /// values[slots[k]] += weight · h_k for the k-th stored entry h_k of ∇²E(q) (`tangent`) in the order of
  /// hessian_pattern(); entries with slots[k] < 0 are dropped. `slots`: hessian_pattern().nonZeros() entries.
  /// Default: through hessian(q) (which must have the pattern of hessian_pattern()).
  virtual void add_hessian_values(const Eigen::VectorXd& q, Tangent tangent, double weight,
                                  std::span<const std::int32_t> slots, std::span<double> values) const;
  /// Changes whenever hessian_pattern() changes (a term added to a sum), so wrappers know to rebuild their maps.
  [[nodiscard]] virtual std::uint64_t hessian_pattern_version() const { return 0; }
  /// ∇²E(q) (`tangent`) into H: H takes hessian_pattern() unless it holds it already, then only its values are
  /// written. Default: H = hessian(q).
  virtual void hessian_into(const Eigen::VectorXd& q, Tangent tangent, Eigen::SparseMatrix<double>& H) const;
  /// The largest step length α in (0, 1] that the line search may try along `dq` from `q`: every q + α'·dq with
  /// α' <= α is admissible (continuous collision detection of contact, IPC's line-search filter). Default 1.
  [[nodiscard]] virtual double max_step(const Eigen::VectorXd& /*q*/, const Eigen::VectorXd& /*dq*/) const {
    return 1.0;
  }
  /// Whether E is a quadratic (or linear) function of q, so that one exact Newton step solves it. Default false.
  [[nodiscard]] virtual bool quadratic() const { return false; }
  /// Whether hessian_times() is computed without assembling the Hessian (matrix-free products), so that Newton can
  /// solve its systems by conjugate gradients on products, preconditioned by the factorisation of an earlier
  /// Hessian (NewtonOptions::hessian_products). Default false.
  [[nodiscard]] virtual bool hessian_products() const { return false; }
  /// out = ∇²E(q) v (`tangent`), size() entries (out resized). Default: through hessian_into() (assembles the
  /// Hessian, allocates).
  virtual void hessian_times(const Eigen::VectorXd& q, Tangent tangent, const Eigen::VectorXd& v,
                             Eigen::VectorXd& out) const;

  Objective() = default;
  Objective(const Objective&) = default;
  Objective& operator=(const Objective&) = default;
  Objective(Objective&&) = default;
  Objective& operator=(Objective&&) = default;
};

} // namespace framesim::solve

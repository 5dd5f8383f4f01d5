#pragma once
/// The interface every energy term implements (PolyFEM's Form): a scalar of the stacked frame DOFs q.
#include <cstdint>
#include <span>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/solve/objective.hpp"

namespace framesim::energy {

/// One additive term E(q) of the total energy (docs/derivations/time-stepping.md). Units: joules for E, the DOF units
/// of kinematics::FrameType (metres for translations, dimensionless for A) for q.
///
/// Contract: gradient() is ∂E/∂q (dof_count() entries); hessian() is ∂²E/∂q², dof_count() × dof_count(),
/// symmetric with both triangles stored, and its sparsity pattern (explicit zeros included) does not depend on q,
/// so a Newton solver can keep its symbolic factorisation. The in-place forms (add_gradient, hessian_pattern,
/// add_hessian_values) are what TotalEnergy uses in the Newton loop; terms override them to avoid allocating.
/// Terms are immutable apart from explicit setters (targets, q̃) and internal workspaces: calls on one term must
/// not overlap (each may run in parallel internally).
class EnergyTerm {
public:
  virtual ~EnergyTerm() = default;
  /// Number of DOFs q the term is a function of.
  [[nodiscard]] virtual Eigen::Index dof_count() const = 0;
  /// E(q), joules; +inf for inadmissible states (a law undefined for inverted F).
  [[nodiscard]] virtual double value(const Eigen::VectorXd& q) const = 0;
  /// ∂E/∂q, dof_count() entries.
  [[nodiscard]] virtual Eigen::VectorXd gradient(const Eigen::VectorXd& q) const = 0;
  /// ∂²E/∂q², dof_count() × dof_count(), fixed pattern.
  [[nodiscard]] virtual Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const = 0;

  /// g += weight · ∂E/∂q (g: dof_count() entries). Default: through gradient().
  virtual void add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const;
  /// The fixed pattern of hessian() (compressed, values zero). Default: the pattern of hessian(0).
  [[nodiscard]] virtual Eigen::SparseMatrix<double> hessian_pattern() const;
  /// values[slots[k]] += weight · h_k for the k-th stored entry of ∂²E/∂q² in the order of hessian_pattern()
  /// (slots[k] < 0: dropped). solve::Tangent::PROJECTED asks for PSD-projected material tangents (terms without
  /// any ignore it). Default: through hessian().
  virtual void add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                                  std::span<const std::int32_t> slots, std::span<double> values) const;
  /// The largest step length α in (0, 1] along `dq` (dof_count() entries) from `q` that keeps the term finite for
  /// every shorter step (solve::Objective::max_step; contact's continuous collision detection). Default 1.
  [[nodiscard]] virtual double max_step(const Eigen::VectorXd& /*q*/, const Eigen::VectorXd& /*dq*/) const {
    return 1.0;
  }
  /// Whether E is a quadratic (or linear) function of q: its Hessian does not depend on q. Default false.
  [[nodiscard]] virtual bool quadratic() const { return false; }
  /// Whether add_hessian_times() is computed without assembling the Hessian (solve::Objective::hessian_products).
  /// Default false.
  [[nodiscard]] virtual bool hessian_products() const { return false; }
  /// out += weight · ∂²E/∂q²(q) v (`tangent`; v and out: dof_count() entries). Default: through the assembled
  /// Hessian (hessian_pattern() and add_hessian_values(); allocates).
  virtual void add_hessian_times(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                                 const Eigen::VectorXd& v, Eigen::VectorXd& out) const;

  EnergyTerm() = default;
  EnergyTerm(const EnergyTerm&) = default;
  EnergyTerm& operator=(const EnergyTerm&) = default;
  EnergyTerm(EnergyTerm&&) = default;
  EnergyTerm& operator=(EnergyTerm&&) = default;

protected:
  /// For terms with a stored Hessian: values[slots[k]] += weight · A's k-th value, after checking that A has
  /// slots.size() entries (the pattern the slots were made for).
  static void add_matrix_values(const Eigen::SparseMatrix<double>& A, double weight,
                                std::span<const std::int32_t> slots, std::span<double> values);
  /// For terms with a stored Hessian: out += weight · A v, after checking that v and out have dof_count() entries.
  void add_matrix_times(const Eigen::SparseMatrix<double>& A, double weight, const Eigen::VectorXd& v,
                        Eigen::VectorXd& out) const;
};

/// The term's hessian_pattern() filled by its add_hessian_values() (weight 1, every entry its own slot,
/// Tangent::CONFIGURED): hessian() for terms whose assembly writes values only.
[[nodiscard]] Eigen::SparseMatrix<double> hessian_from_values(const EnergyTerm& term, const Eigen::VectorXd& q);

} // namespace framesim::energy

#pragma once
/// The interface every energy term implements (PolyFEM's Form): a scalar of the stacked frame DOFs q.
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace framesim::energy {

/// One additive term E(q) of the total energy (DESIGN.md §3 "Energy terms"). Units: joules for E, the DOF units
/// of kinematics::FrameType (metres for translations, dimensionless for A) for q.
///
/// Contract: gradient() is ∂E/∂q (dof_count() entries); hessian() is ∂²E/∂q², dof_count() × dof_count(),
/// symmetric with both triangles stored, and its sparsity pattern (explicit zeros included) does not depend on q,
/// so a Newton solver can keep its symbolic factorisation. Terms are immutable apart from explicit setters
/// (targets, q̃), and const calls are safe to run concurrently.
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

  EnergyTerm() = default;
  EnergyTerm(const EnergyTerm&) = default;
  EnergyTerm& operator=(const EnergyTerm&) = default;
  EnergyTerm(EnergyTerm&&) = default;
  EnergyTerm& operator=(EnergyTerm&&) = default;
};

} // namespace framesim::energy

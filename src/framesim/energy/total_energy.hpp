#pragma once
/// The sum of weighted energy terms that Newton minimises.
#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/energy/energy_term.hpp"
#include "framesim/energy/sparse_sum.hpp"
#include "framesim/solve/objective.hpp"

namespace framesim::energy {

/// E(q) = Σ_t weight_t E_t(q) as a solve::Objective (PolyFEM's sum of Forms: Newton sees only this; an integrator
/// sets q̃ and weights). Terms are shared, not owned exclusively, so a scene can keep handles to update targets.
/// The Hessian is the union of the terms' fixed patterns (explicit zeros kept), so it is fixed too.
class TotalEnergy final : public solve::Objective {
public:
  /// `dof_count`: the number of DOFs every term must have.
  explicit TotalEnergy(Eigen::Index dof_count) : m_dof_count(dof_count) {}

  /// Adds `term` (dof_count() DOFs, checked) with `weight`; returns its index.
  std::size_t add(std::shared_ptr<const EnergyTerm> term, double weight = 1.0);
  void set_weight(std::size_t index, double weight) { m_terms.at(index).weight = weight; }
  [[nodiscard]] double weight(std::size_t index) const { return m_terms.at(index).weight; }
  [[nodiscard]] std::size_t term_count() const { return m_terms.size(); }
  [[nodiscard]] const EnergyTerm& term(std::size_t index) const { return *m_terms.at(index).term; }

  [[nodiscard]] Eigen::Index size() const override { return m_dof_count; }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override;

private:
  struct Weighted {
    std::shared_ptr<const EnergyTerm> term;
    double weight = 1.0;
  };
  Eigen::Index m_dof_count = 0;
  std::vector<Weighted> m_terms;
  std::shared_ptr<SparseSum> m_sum = std::make_shared<SparseSum>(); ///< the union pattern, reused across calls
};

} // namespace framesim::energy

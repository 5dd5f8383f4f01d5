#pragma once
/// The sum of weighted energy terms that Newton minimises.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/energy/energy_term.hpp"
#include "framesim/solve/objective.hpp"
#include "framesim/solve/sparse_patterns.hpp"

namespace framesim::energy {

/// E(q) = Σ_t weight_t E_t(q) as a solve::Objective (PolyFEM's sum of Forms: Newton sees only this; an integrator
/// sets q̃ and weights). Terms are shared, not owned exclusively, so a scene can keep handles to update targets.
///
/// The Hessian's pattern is the union of the terms' fixed patterns (explicit zeros kept), built once (and again
/// after add()) with each term's scatter map into it; hessian_into() and add_hessian_values() then let every term
/// add its values straight into the caller's matrix, with no sparse sum, triplet or allocation per call.
/// Terms with weight 0 are skipped in the gradient and the Hessian (not in value(), so +inf still shows).
class TotalEnergy final : public solve::Objective {
public:
  /// `dof_count`: the number of DOFs every term must have.
  explicit TotalEnergy(Eigen::Index dof_count) : m_dof_count(dof_count) {}

  /// Adds `term` (dof_count() DOFs, checked) with `weight`; returns its index. Changes the Hessian pattern.
  std::size_t add(std::shared_ptr<const EnergyTerm> term, double weight = 1.0);
  /// Replaces term `index` by `term` (dof_count() DOFs, checked), keeping its weight. Changes the Hessian pattern.
  void replace(std::size_t index, std::shared_ptr<const EnergyTerm> term);
  void set_weight(std::size_t index, double weight) { m_terms.at(index).weight = weight; }
  [[nodiscard]] double weight(std::size_t index) const { return m_terms.at(index).weight; }
  [[nodiscard]] std::size_t term_count() const { return m_terms.size(); }
  [[nodiscard]] const EnergyTerm& term(std::size_t index) const { return *m_terms.at(index).term; }

  [[nodiscard]] Eigen::Index size() const override { return m_dof_count; }
  [[nodiscard]] double value(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::VectorXd gradient(const Eigen::VectorXd& q) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian(const Eigen::VectorXd& q) const override;
  void gradient_into(const Eigen::VectorXd& q, Eigen::VectorXd& g) const override;
  [[nodiscard]] Eigen::SparseMatrix<double> hessian_pattern() const override;
  [[nodiscard]] std::uint64_t hessian_pattern_version() const override { return m_version; }
  void add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                          std::span<const std::int32_t> slots, std::span<double> values) const override;
  void hessian_into(const Eigen::VectorXd& q, solve::Tangent tangent, Eigen::SparseMatrix<double>& H) const override;
  /// The smallest max_step() of the terms with non-zero weight.
  [[nodiscard]] double max_step(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const override;
  /// Every term with a non-zero weight quadratic.
  [[nodiscard]] bool quadratic() const override;
  /// Every term with a non-zero weight computes Hessian products without assembling.
  [[nodiscard]] bool hessian_products() const override;
  /// out = Σ_t weight_t ∇²E_t(q) v over the terms with non-zero weight (EnergyTerm::add_hessian_times).
  void hessian_times(const Eigen::VectorXd& q, solve::Tangent tangent, const Eigen::VectorXd& v,
                     Eigen::VectorXd& out) const override;

private:
  struct Weighted {
    std::shared_ptr<const EnergyTerm> term;
    double weight = 1.0;
  };
  /// Builds the union pattern and the terms' positions in it, if not built since the last add().
  void bind() const;

  Eigen::Index m_dof_count = 0;
  std::vector<Weighted> m_terms;
  std::uint64_t m_version = 0;
  mutable bool m_bound = false;
  /// The only term with Hessian entries, or −1: its pattern is then the union, its scatter map the identity, and
  /// neither is stored (a linear FEM's stiffness is most of the memory; loads have no Hessian).
  mutable std::ptrdiff_t m_single = -1;
  mutable std::int64_t m_entries = 0;            ///< entries of the union
  mutable Eigen::SparseMatrix<double> m_pattern; ///< the union of the terms' patterns (not with m_single)
  mutable std::vector<solve::Slots> m_positions; ///< per term: its entries' indices in m_pattern
  mutable solve::Slots m_outer_slots;            ///< add_hessian_values: the slots m_composed was made for
  mutable std::vector<solve::Slots> m_composed;  ///< per term: m_positions then m_outer_slots
};

} // namespace framesim::energy

#include "framesim/energy/total_energy.hpp"

#include <vector>

#include "framesim/core/error.hpp"

namespace framesim::energy {

std::size_t TotalEnergy::add(std::shared_ptr<const EnergyTerm> term, double weight) {
  FRAMESIM_CHECK(term != nullptr, "null energy term");
  FRAMESIM_CHECK(term->dof_count() == m_dof_count, "term has {} DOFs, the total {}", term->dof_count(), m_dof_count);
  m_terms.push_back({std::move(term), weight});
  return m_terms.size() - 1;
}

double TotalEnergy::value(const Eigen::VectorXd& q) const {
  double e = 0.0;
  for (const Weighted& t : m_terms)
    e += t.weight * t.term->value(q);
  return e;
}

Eigen::VectorXd TotalEnergy::gradient(const Eigen::VectorXd& q) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(m_dof_count);
  for (const Weighted& t : m_terms)
    g += t.weight * t.term->gradient(q);
  return g;
}

Eigen::SparseMatrix<double> TotalEnergy::hessian(const Eigen::VectorXd& q) const {
  if (m_terms.empty())
    return Eigen::SparseMatrix<double>(m_dof_count, m_dof_count);
  std::vector<Eigen::SparseMatrix<double>> terms;
  std::vector<double> weights;
  terms.reserve(m_terms.size());
  for (const Weighted& t : m_terms) {
    terms.push_back(t.term->hessian(q));
    terms.back().makeCompressed();
    weights.push_back(t.weight);
  }
  return (*m_sum)(terms, weights); // the union of the terms' patterns, zeros included
}

} // namespace framesim::energy

#include "framesim/energy/total_energy.hpp"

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
  Eigen::SparseMatrix<double> H(m_dof_count, m_dof_count);
  for (const Weighted& t : m_terms) {
    const Eigen::SparseMatrix<double> Ht = t.term->hessian(q);
    H = Eigen::SparseMatrix<double>(H + t.weight * Ht); // sparse sums keep the union pattern, zeros included
  }
  return H;
}

} // namespace framesim::energy

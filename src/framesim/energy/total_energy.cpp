#include "framesim/energy/total_energy.hpp"

#include <algorithm>
#include <vector>

#include "framesim/core/error.hpp"

namespace framesim::energy {

std::size_t TotalEnergy::add(std::shared_ptr<const EnergyTerm> term, double weight) {
  FRAMESIM_CHECK(term != nullptr, "null energy term");
  FRAMESIM_CHECK(term->dof_count() == m_dof_count, "term has {} DOFs, the total {}", term->dof_count(), m_dof_count);
  m_terms.push_back({std::move(term), weight});
  m_bound = false;
  ++m_version;
  return m_terms.size() - 1;
}

void TotalEnergy::replace(std::size_t index, std::shared_ptr<const EnergyTerm> term) {
  FRAMESIM_CHECK(index < m_terms.size(), "term {} of {}", index, m_terms.size());
  FRAMESIM_CHECK(term != nullptr, "null energy term");
  FRAMESIM_CHECK(term->dof_count() == m_dof_count, "term has {} DOFs, the total {}", term->dof_count(), m_dof_count);
  m_terms[index].term = std::move(term);
  m_bound = false;
  m_composed.clear(); // its slots were composed for the old term's positions
  ++m_version;
}

double TotalEnergy::value(const Eigen::VectorXd& q) const {
  double e = 0.0;
  for (const Weighted& t : m_terms)
    e += t.weight * t.term->value(q);
  return e;
}

double TotalEnergy::max_step(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const {
  double alpha = 1.0;
  for (const Weighted& t : m_terms)
    if (t.weight != 0.0)
      alpha = std::min(alpha, t.term->max_step(q, dq));
  return alpha;
}

void TotalEnergy::gradient_into(const Eigen::VectorXd& q, Eigen::VectorXd& g) const {
  g.setZero(m_dof_count);
  for (const Weighted& t : m_terms)
    if (t.weight != 0.0)
      t.term->add_gradient(q, t.weight, g);
}

Eigen::VectorXd TotalEnergy::gradient(const Eigen::VectorXd& q) const {
  Eigen::VectorXd g;
  gradient_into(q, g);
  return g;
}

void TotalEnergy::bind() const {
  if (m_bound)
    return;
  std::vector<Eigen::SparseMatrix<double>> patterns;
  patterns.reserve(m_terms.size() + 1);
  patterns.emplace_back(m_dof_count, m_dof_count); // so that an empty sum has a (0-entry) pattern too
  patterns.back().makeCompressed();
  for (const Weighted& t : m_terms) {
    patterns.push_back(t.term->hessian_pattern());
    patterns.back().makeCompressed();
  }
  std::vector<solve::Slots> positions;
  m_pattern = solve::union_pattern(patterns, positions);
  m_positions.assign(positions.begin() + 1, positions.end());
  m_outer_slots.clear();
  m_composed.clear();
  m_bound = true;
}

Eigen::SparseMatrix<double> TotalEnergy::hessian_pattern() const {
  bind();
  return m_pattern;
}

void TotalEnergy::hessian_into(const Eigen::VectorXd& q, solve::Tangent tangent, Eigen::SparseMatrix<double>& H) const {
  bind();
  const std::span<double> values = solve::zeroed_values_in_pattern(H, m_pattern);
  for (std::size_t t = 0; t < m_terms.size(); ++t)
    if (m_terms[t].weight != 0.0)
      m_terms[t].term->add_hessian_values(q, tangent, m_terms[t].weight, m_positions[t], values);
}

void TotalEnergy::add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                                     std::span<const std::int32_t> slots, std::span<double> values) const {
  bind();
  FRAMESIM_CHECK(slots.size() == static_cast<std::size_t>(m_pattern.nonZeros()),
                 "{} slots for a Hessian pattern of {} entries", slots.size(), m_pattern.nonZeros());
  if (m_composed.size() != m_terms.size() ||
      !std::equal(slots.begin(), slots.end(), m_outer_slots.begin(), m_outer_slots.end())) {
    m_outer_slots.assign(slots.begin(), slots.end());
    m_composed.resize(m_terms.size());
    for (std::size_t t = 0; t < m_terms.size(); ++t)
      solve::compose_slots(m_positions[t], m_outer_slots, m_composed[t]);
  }
  for (std::size_t t = 0; t < m_terms.size(); ++t)
    if (m_terms[t].weight != 0.0)
      m_terms[t].term->add_hessian_values(q, tangent, weight * m_terms[t].weight, m_composed[t], values);
}

Eigen::SparseMatrix<double> TotalEnergy::hessian(const Eigen::VectorXd& q) const {
  Eigen::SparseMatrix<double> H;
  hessian_into(q, solve::Tangent::CONFIGURED, H);
  return H;
}

} // namespace framesim::energy

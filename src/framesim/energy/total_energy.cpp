#include "framesim/energy/total_energy.hpp"

#include <algorithm>
#include <numeric>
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

bool TotalEnergy::quadratic() const {
  return std::all_of(m_terms.begin(), m_terms.end(),
                     [](const Weighted& t) { return t.weight == 0.0 || t.term->quadratic(); });
}

bool TotalEnergy::hessian_products() const {
  return std::all_of(m_terms.begin(), m_terms.end(),
                     [](const Weighted& t) { return t.weight == 0.0 || t.term->hessian_products(); });
}

void TotalEnergy::hessian_times(const Eigen::VectorXd& q, solve::Tangent tangent, const Eigen::VectorXd& v,
                                Eigen::VectorXd& out) const {
  FRAMESIM_CHECK(v.size() == m_dof_count, "a vector of {} entries for {} DOFs", v.size(), m_dof_count);
  out.setZero(m_dof_count);
  for (const Weighted& t : m_terms)
    if (t.weight != 0.0)
      t.term->add_hessian_times(q, tangent, t.weight, v, out);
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
  m_single = -1;
  std::size_t with_entries = 0;
  for (std::size_t t = 0; t < m_terms.size(); ++t) {
    patterns.push_back(m_terms[t].term->hessian_pattern());
    patterns.back().makeCompressed();
    if (patterns.back().nonZeros() > 0) {
      ++with_entries;
      m_single = static_cast<std::ptrdiff_t>(t);
    }
  }
  m_outer_slots.clear();
  m_composed.clear();
  m_bound = true;
  if (with_entries == 1) {
    m_entries = patterns[static_cast<std::size_t>(m_single) + 1].nonZeros();
    m_pattern = Eigen::SparseMatrix<double>();
    m_positions.assign(m_terms.size(), {});
    return;
  }
  m_single = -1;
  std::vector<solve::Slots> positions;
  m_pattern = solve::union_pattern(patterns, positions);
  m_entries = m_pattern.nonZeros();
  m_positions.assign(positions.begin() + 1, positions.end());
}

Eigen::SparseMatrix<double> TotalEnergy::hessian_pattern() const {
  bind();
  if (m_single >= 0) {
    Eigen::SparseMatrix<double> pattern = m_terms[static_cast<std::size_t>(m_single)].term->hessian_pattern();
    pattern.makeCompressed();
    std::fill(pattern.valuePtr(), pattern.valuePtr() + pattern.nonZeros(), 0.0);
    return pattern;
  }
  return m_pattern;
}

void TotalEnergy::hessian_into(const Eigen::VectorXd& q, solve::Tangent tangent, Eigen::SparseMatrix<double>& H) const {
  bind();
  if (m_single >= 0) {
    const std::span<double> values = solve::zeroed_values_in_pattern(H, hessian_pattern());
    solve::Slots identity(values.size());
    std::iota(identity.begin(), identity.end(), 0);
    add_hessian_values(q, tangent, 1.0, identity, values);
    return;
  }
  const std::span<double> values = solve::zeroed_values_in_pattern(H, m_pattern);
  for (std::size_t t = 0; t < m_terms.size(); ++t)
    if (m_terms[t].weight != 0.0)
      m_terms[t].term->add_hessian_values(q, tangent, m_terms[t].weight, m_positions[t], values);
}

void TotalEnergy::add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                                     std::span<const std::int32_t> slots, std::span<double> values) const {
  bind();
  FRAMESIM_CHECK(slots.size() == static_cast<std::size_t>(m_entries), "{} slots for a Hessian pattern of {} entries",
                 slots.size(), m_entries);
  if (m_single >= 0) { // the union is the term's pattern: the caller's slots are the term's
    const Weighted& t = m_terms[static_cast<std::size_t>(m_single)];
    if (t.weight != 0.0)
      t.term->add_hessian_values(q, tangent, weight * t.weight, slots, values);
    return;
  }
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

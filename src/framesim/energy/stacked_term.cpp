#include "framesim/energy/stacked_term.hpp"

#include <vector>

#include "framesim/core/error.hpp"

namespace framesim::energy {

StackedTerm::StackedTerm(const solve::Objective& inner, Eigen::Index offset, Eigen::Index total)
    : m_inner(&inner), m_offset(offset), m_total(total) {
  FRAMESIM_CHECK(offset >= 0 && offset + inner.size() <= total, "body of {} DOFs at {} in {} stacked DOFs",
                 inner.size(), offset, total);
}

const Eigen::VectorXd& StackedTerm::segment(const Eigen::VectorXd& q) const {
  FRAMESIM_CHECK(q.size() == m_total, "stacked q has {} entries, expected {}", q.size(), m_total);
  m_segment = q.segment(m_offset, m_inner->size());
  return m_segment;
}

double StackedTerm::value(const Eigen::VectorXd& q) const {
  return m_inner->value(segment(q));
}

Eigen::VectorXd StackedTerm::gradient(const Eigen::VectorXd& q) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(m_total);
  add_gradient(q, 1.0, g);
  return g;
}

void StackedTerm::add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const {
  m_inner->gradient_into(segment(q), m_gradient);
  g.segment(m_offset, m_inner->size()) += weight * m_gradient;
}

Eigen::SparseMatrix<double> StackedTerm::shifted(const Eigen::SparseMatrix<double>& A) const {
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(A.nonZeros()));
  for (int c = 0; c < A.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(A, c); it; ++it)
      triplets.emplace_back(static_cast<int>(it.row() + m_offset), static_cast<int>(it.col() + m_offset), it.value());
  Eigen::SparseMatrix<double> S(m_total, m_total);
  S.setFromTriplets(triplets.begin(), triplets.end());
  S.makeCompressed();
  return S;
}

Eigen::SparseMatrix<double> StackedTerm::hessian(const Eigen::VectorXd& q) const {
  return shifted(m_inner->hessian(segment(q)));
}

Eigen::SparseMatrix<double> StackedTerm::hessian_pattern() const {
  Eigen::SparseMatrix<double> S = shifted(m_inner->hessian_pattern());
  // Explicit zeros survive setFromTriplets (values are summed, not pruned): the pattern keeps every entry.
  return S;
}

void StackedTerm::add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                                     std::span<const std::int32_t> slots, std::span<double> values) const {
  m_inner->add_hessian_values(segment(q), tangent, weight, slots, values);
}

double StackedTerm::max_step(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const {
  m_step = dq.segment(m_offset, m_inner->size());
  return m_inner->max_step(segment(q), m_step);
}

} // namespace framesim::energy

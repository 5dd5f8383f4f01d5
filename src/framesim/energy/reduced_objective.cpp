#include "framesim/energy/reduced_objective.hpp"

#include <vector>

#include <Eigen/SparseCore>

#include "framesim/core/error.hpp"

namespace framesim::energy {

std::vector<std::uint8_t> fixed_frame_mask(kinematics::FrameType type, std::int32_t frame_count,
                                           std::span<const std::int32_t> fixed_frames) {
  const int n = kinematics::dof_count(type);
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(frame_count) * static_cast<std::size_t>(n), 0);
  for (std::int32_t f : fixed_frames) {
    FRAMESIM_CHECK(f >= 0 && f < frame_count, "fixed frame {} of {}", f, frame_count);
    for (int d = 0; d < n; ++d)
      mask[static_cast<std::size_t>(f) * static_cast<std::size_t>(n) + static_cast<std::size_t>(d)] = 1;
  }
  return mask;
}

ReducedObjective::ReducedObjective(const solve::Objective& full, std::span<const std::uint8_t> fixed,
                                   Eigen::VectorXd full_values)
    : m_full(&full), m_reduced(static_cast<std::size_t>(full.size()), -1) {
  FRAMESIM_CHECK(static_cast<Eigen::Index>(fixed.size()) == full.size(), "{} mask entries for {} DOFs", fixed.size(),
                 full.size());
  for (Eigen::Index i = 0; i < full.size(); ++i)
    if (!fixed[static_cast<std::size_t>(i)]) {
      m_reduced[static_cast<std::size_t>(i)] = static_cast<Eigen::Index>(m_free.size());
      m_free.push_back(i);
    }
  set_full_values(full_values);
}

void ReducedObjective::set_full_values(const Eigen::VectorXd& full_values) {
  FRAMESIM_CHECK(full_values.size() == m_full->size(), "{} full values for {} DOFs", full_values.size(),
                 m_full->size());
  m_full_values = full_values;
}

Eigen::VectorXd ReducedObjective::to_full(const Eigen::VectorXd& q) const {
  FRAMESIM_CHECK(q.size() == size(), "reduced q has {} entries, expected {}", q.size(), size());
  Eigen::VectorXd out = m_full_values;
  for (std::size_t r = 0; r < m_free.size(); ++r)
    out[m_free[r]] = q[static_cast<Eigen::Index>(r)];
  return out;
}

Eigen::VectorXd ReducedObjective::to_reduced(const Eigen::VectorXd& q_full) const {
  Eigen::VectorXd out(size());
  for (std::size_t r = 0; r < m_free.size(); ++r)
    out[static_cast<Eigen::Index>(r)] = q_full[m_free[r]];
  return out;
}

double ReducedObjective::value(const Eigen::VectorXd& q) const {
  return m_full->value(to_full(q));
}

Eigen::VectorXd ReducedObjective::gradient(const Eigen::VectorXd& q) const {
  return to_reduced(m_full->gradient(to_full(q)));
}

Eigen::SparseMatrix<double> ReducedObjective::hessian(const Eigen::VectorXd& q) const {
  Eigen::SparseMatrix<double> H = m_full->hessian(to_full(q));
  H.makeCompressed();
  return (*m_restriction)(H, m_reduced, size());
}

} // namespace framesim::energy

#include "framesim/energy/reduced_objective.hpp"

#include <algorithm>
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
                                   Eigen::VectorXd full_values, std::shared_ptr<FrameCoordinates> coordinates)
    : m_full(&full), m_model_size(full.size()) {
  FRAMESIM_CHECK(static_cast<Eigen::Index>(fixed.size()) == full.size(), "{} mask entries for {} DOFs", fixed.size(),
                 full.size());
  std::vector<std::uint8_t> local_fixed;
  if (coordinates && !coordinates->empty()) {
    FRAMESIM_CHECK(coordinates->full_size() == full.size(), "coordinates of {} DOFs for an objective of {}",
                   coordinates->full_size(), full.size());
    m_coordinates = std::move(coordinates);
    m_coordinate_objective = std::make_unique<CoordinateObjective>(full, *m_coordinates);
    m_full = m_coordinate_objective.get();
    local_fixed = m_coordinates->local_mask(fixed, "fixed DOFs");
    fixed = local_fixed;
  }
  m_reduced.assign(static_cast<std::size_t>(m_full->size()), -1);
  for (Eigen::Index i = 0; i < m_full->size(); ++i)
    if (!fixed[static_cast<std::size_t>(i)]) {
      m_reduced[static_cast<std::size_t>(i)] = static_cast<Eigen::Index>(m_free.size());
      m_free.push_back(i);
    }
  set_full_values(full_values);
}

void ReducedObjective::set_full_values(const Eigen::VectorXd& full_values) {
  FRAMESIM_CHECK(full_values.size() == m_model_size, "{} full values for {} DOFs", full_values.size(), m_model_size);
  if (m_coordinates) {
    m_coordinates->rebase(full_values);
    m_coordinates->to_local(full_values, m_full_values);
  } else {
    m_full_values = full_values;
  }
}

Eigen::VectorXd ReducedObjective::to_full(const Eigen::VectorXd& q) const {
  Eigen::VectorXd out;
  to_full(q, out);
  return out;
}

void ReducedObjective::to_full(const Eigen::VectorXd& q, Eigen::VectorXd& out) const {
  FRAMESIM_CHECK(q.size() == size(), "reduced q has {} entries, expected {}", q.size(), size());
  Eigen::VectorXd& unreduced = m_coordinates ? m_local : out;
  unreduced = m_full_values;
  for (std::size_t r = 0; r < m_free.size(); ++r)
    unreduced[m_free[r]] = q[static_cast<Eigen::Index>(r)];
  if (m_coordinates)
    m_coordinates->to_full(m_local, out);
}

Eigen::VectorXd ReducedObjective::to_reduced(const Eigen::VectorXd& q_full) const {
  Eigen::VectorXd out;
  to_reduced(q_full, out);
  return out;
}

void ReducedObjective::to_reduced(const Eigen::VectorXd& q_full, Eigen::VectorXd& out) const {
  FRAMESIM_CHECK(q_full.size() == m_model_size, "full q has {} entries, expected {}", q_full.size(), m_model_size);
  const Eigen::VectorXd* unreduced = &q_full;
  if (m_coordinates) {
    m_coordinates->to_local(q_full, m_local);
    unreduced = &m_local;
  }
  out.resize(size());
  for (std::size_t r = 0; r < m_free.size(); ++r)
    out[static_cast<Eigen::Index>(r)] = (*unreduced)[m_free[r]];
}

const Eigen::VectorXd& ReducedObjective::full_of(const Eigen::VectorXd& q) const {
  FRAMESIM_CHECK(q.size() == size(), "reduced q has {} entries, expected {}", q.size(), size());
  // The unreduced coordinates m_full takes (z with constrained frames).
  m_full_q = m_full_values;
  for (std::size_t r = 0; r < m_free.size(); ++r)
    m_full_q[m_free[r]] = q[static_cast<Eigen::Index>(r)];
  return m_full_q;
}

double ReducedObjective::value(const Eigen::VectorXd& q) const {
  return m_full->value(full_of(q));
}

double ReducedObjective::max_step(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const {
  FRAMESIM_CHECK(dq.size() == size(), "reduced step has {} entries, expected {}", dq.size(), size());
  m_full_dq.setZero(m_full->size());
  for (std::size_t r = 0; r < m_free.size(); ++r)
    m_full_dq[m_free[r]] = dq[static_cast<Eigen::Index>(r)];
  return m_full->max_step(full_of(q), m_full_dq);
}

void ReducedObjective::gradient_into(const Eigen::VectorXd& q, Eigen::VectorXd& g) const {
  m_full->gradient_into(full_of(q), m_full_g);
  g.resize(size());
  for (std::size_t r = 0; r < m_free.size(); ++r)
    g[static_cast<Eigen::Index>(r)] = m_full_g[m_free[r]];
}

Eigen::VectorXd ReducedObjective::gradient(const Eigen::VectorXd& q) const {
  Eigen::VectorXd g;
  gradient_into(q, g);
  return g;
}

void ReducedObjective::hessian_times(const Eigen::VectorXd& q, solve::Tangent tangent, const Eigen::VectorXd& v,
                                     Eigen::VectorXd& out) const {
  FRAMESIM_CHECK(v.size() == size(), "reduced vector has {} entries, expected {}", v.size(), size());
  m_full_dq.setZero(m_full->size());
  for (std::size_t r = 0; r < m_free.size(); ++r)
    m_full_dq[m_free[r]] = v[static_cast<Eigen::Index>(r)];
  m_full->hessian_times(full_of(q), tangent, m_full_dq, m_full_hv);
  out.resize(size());
  for (std::size_t r = 0; r < m_free.size(); ++r)
    out[static_cast<Eigen::Index>(r)] = m_full_hv[m_free[r]];
}

void ReducedObjective::bind() const {
  if (m_bound && m_bound_version == m_full->hessian_pattern_version())
    return;
  Eigen::SparseMatrix<double> full = m_full->hessian_pattern();
  full.makeCompressed();
  m_pattern = solve::restricted_pattern(full, m_reduced, size(), m_positions);
  m_outer_slots.clear();
  m_composed.clear();
  m_bound = true;
  m_bound_version = m_full->hessian_pattern_version();
}

Eigen::SparseMatrix<double> ReducedObjective::hessian_pattern() const {
  bind();
  return m_pattern;
}

void ReducedObjective::hessian_into(const Eigen::VectorXd& q, solve::Tangent tangent,
                                    Eigen::SparseMatrix<double>& H) const {
  bind();
  const std::span<double> values = solve::zeroed_values_in_pattern(H, m_pattern);
  m_full->add_hessian_values(full_of(q), tangent, 1.0, m_positions, values);
}

void ReducedObjective::add_hessian_values(const Eigen::VectorXd& q, solve::Tangent tangent, double weight,
                                          std::span<const std::int32_t> slots, std::span<double> values) const {
  bind();
  FRAMESIM_CHECK(slots.size() == static_cast<std::size_t>(m_pattern.nonZeros()),
                 "{} slots for a Hessian pattern of {} entries", slots.size(), m_pattern.nonZeros());
  if (m_composed.size() != m_positions.size() ||
      !std::equal(slots.begin(), slots.end(), m_outer_slots.begin(), m_outer_slots.end())) {
    m_outer_slots.assign(slots.begin(), slots.end());
    solve::compose_slots(m_positions, m_outer_slots, m_composed);
  }
  m_full->add_hessian_values(full_of(q), tangent, weight, m_composed, values);
}

Eigen::SparseMatrix<double> ReducedObjective::hessian(const Eigen::VectorXd& q) const {
  Eigen::SparseMatrix<double> H;
  hessian_into(q, solve::Tangent::CONFIGURED, H);
  return H;
}

} // namespace framesim::energy

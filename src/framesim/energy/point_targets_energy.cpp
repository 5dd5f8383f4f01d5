#include "framesim/energy/point_targets_energy.hpp"

#include <algorithm>

#include "framesim/core/error.hpp"

namespace framesim::energy {

PointTargetsEnergy::PointTargetsEnergy(kinematics::LinearMap map, std::span<const double> amounts, double stiffness)
    : m_map(std::move(map)), m_amounts(amounts.begin(), amounts.end()), m_stiffness(stiffness) {
  FRAMESIM_CHECK(m_amounts.size() == m_map.point_count(), "{} amounts for {} points", m_amounts.size(),
                 m_map.point_count());
  FRAMESIM_CHECK(stiffness >= 0.0, "penalty stiffness {}", stiffness);
  m_targets.resize(m_map.point_count());
  for (std::size_t p = 0; p < m_map.point_count(); ++p) {
    FRAMESIM_CHECK(m_amounts[p] >= 0.0, "amount {} of point {}", m_amounts[p], p);
    m_targets[p] = m_map.rest_position(p);
  }
  const kinematics::SparseRowMatrix J = m_map.point_matrix();
  Eigen::VectorXd diagonal(3 * static_cast<Eigen::Index>(m_map.point_count()));
  for (std::size_t p = 0; p < m_map.point_count(); ++p)
    diagonal.segment<3>(3 * static_cast<Eigen::Index>(p)).setConstant(stiffness * m_amounts[p]);
  const Eigen::SparseMatrix<double> weighted = diagonal.asDiagonal() * J;
  m_hessian = Eigen::SparseMatrix<double>(Eigen::SparseMatrix<double>(J.transpose()) * weighted);
  m_hessian.makeCompressed();
}

void PointTargetsEnergy::set_targets(std::vector<Eigen::Vector3d> targets) {
  FRAMESIM_CHECK(targets.size() == m_map.point_count(), "{} targets for {} points", targets.size(),
                 m_map.point_count());
  m_targets = std::move(targets);
}

double PointTargetsEnergy::value(const Eigen::VectorXd& q) const {
  const std::vector<Eigen::Vector3d> x = m_map.points(q);
  double e = 0.0;
  for (std::size_t p = 0; p < x.size(); ++p)
    e += m_amounts[p] * (x[p] - m_targets[p]).squaredNorm();
  return 0.5 * m_stiffness * e;
}

Eigen::VectorXd PointTargetsEnergy::gradient(const Eigen::VectorXd& q) const {
  std::vector<Eigen::Vector3d> f = m_map.points(q);
  for (std::size_t p = 0; p < f.size(); ++p)
    f[p] = m_stiffness * m_amounts[p] * (f[p] - m_targets[p]);
  return m_map.points_transpose_times(f);
}

double PointTargetsEnergy::max_violation(const Eigen::VectorXd& q) const {
  const std::vector<Eigen::Vector3d> x = m_map.points(q);
  double worst = 0.0;
  for (std::size_t p = 0; p < x.size(); ++p)
    worst = std::max(worst, (x[p] - m_targets[p]).norm());
  return worst;
}

} // namespace framesim::energy

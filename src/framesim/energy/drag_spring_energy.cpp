#include "framesim/energy/drag_spring_energy.hpp"

#include "framesim/core/error.hpp"

namespace framesim::energy {

DragSpringEnergy::DragSpringEnergy(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                                   const kinematics::PointInfluences& point, double stiffness)
    : m_map(type, frame_rest_positions, std::span(&point, 1), kinematics::MapOrder::POINT),
      m_target(point.rest_position) {
  const Eigen::SparseMatrix<double> J = m_map.point_matrix();
  m_jacobian_gram = Eigen::SparseMatrix<double>(J.transpose() * J);
  m_jacobian_gram.makeCompressed();
  set_stiffness(stiffness);
}

void DragSpringEnergy::set_stiffness(double stiffness) {
  FRAMESIM_CHECK(stiffness >= 0.0, "drag spring stiffness {} N/m", stiffness);
  m_stiffness = stiffness;
  m_hessian = stiffness * m_jacobian_gram; // same pattern for every k (explicit zeros kept)
  m_hessian.makeCompressed();
}

double DragSpringEnergy::value(const Eigen::VectorXd& q) const {
  return 0.5 * m_stiffness * (point(q) - m_target).squaredNorm();
}

Eigen::VectorXd DragSpringEnergy::gradient(const Eigen::VectorXd& q) const {
  const Eigen::Vector3d f = m_stiffness * (point(q) - m_target);
  return m_map.points_transpose_times(std::span(&f, 1));
}

} // namespace framesim::energy

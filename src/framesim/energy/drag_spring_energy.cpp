#include "framesim/energy/drag_spring_energy.hpp"

#include <algorithm>

#include "framesim/core/error.hpp"

namespace framesim::energy {

DragSpringEnergy::DragSpringEnergy(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                                   const kinematics::PointInfluences& point, double stiffness,
                                   std::span<const std::uint8_t> dqs_rigid)
    : m_map(type, frame_rest_positions, std::span(&point, 1), kinematics::MapOrder::POINT),
      m_target(point.rest_position) {
  if (!dqs_rigid.empty() && kinematics::DqsMap::blends(point, dqs_rigid)) {
    m_dqs.emplace(type, frame_rest_positions, dqs_rigid, std::span(&point, 1));
    const int N = kinematics::dof_count(type);
    std::vector<std::int32_t> frames = m_dqs->frames(0);
    std::sort(frames.begin(), frames.end());
    for (const std::int32_t f : frames)
      for (int d = 0; d < N; ++d)
        m_dqs_dofs.push_back(static_cast<Eigen::Index>(f) * N + d);
  }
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
  if (m_dqs)
    return dqs_jacobian(q).transpose() * f;
  return m_map.points_transpose_times(std::span(&f, 1));
}

Eigen::SparseMatrix<double> DragSpringEnergy::hessian_pattern() const {
  if (!m_dqs) {
    Eigen::SparseMatrix<double> H = m_hessian;
    std::fill(H.valuePtr(), H.valuePtr() + H.nonZeros(), 0.0);
    return H;
  }
  std::vector<Eigen::Triplet<double>> triplets;
  for (const Eigen::Index c : m_dqs_dofs)
    for (const Eigen::Index r : m_dqs_dofs)
      triplets.emplace_back(r, c, 0.0);
  Eigen::SparseMatrix<double> H(dof_count(), dof_count());
  H.setFromTriplets(triplets.begin(), triplets.end());
  return H;
}

Eigen::MatrixXd DragSpringEnergy::dqs_jacobian(const Eigen::VectorXd& q) const {
  kinematics::DqsMap::Evaluation e;
  m_dqs->evaluate(0, m_dqs->rigid_states(q), q, true, e);
  const int N = kinematics::dof_count(m_dqs->frame_type());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3, dof_count());
  const std::vector<std::int32_t>& frames = m_dqs->frames(0);
  for (std::size_t s = 0; s < frames.size(); ++s)
    J.middleCols(static_cast<Eigen::Index>(frames[s]) * N, N) = e.point_blocks[s];
  return J;
}

Eigen::SparseMatrix<double> DragSpringEnergy::dqs_hessian(const Eigen::VectorXd& q) const {
  const Eigen::MatrixXd J = dqs_jacobian(q);
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(m_dqs_dofs.size() * m_dqs_dofs.size());
  for (const Eigen::Index c : m_dqs_dofs)
    for (const Eigen::Index r : m_dqs_dofs)
      triplets.emplace_back(r, c, m_stiffness * J.col(r).dot(J.col(c)));
  Eigen::SparseMatrix<double> H(dof_count(), dof_count());
  H.setFromTriplets(triplets.begin(), triplets.end()); // every entry stored, zeros too: a fixed pattern
  return H;
}

} // namespace framesim::energy

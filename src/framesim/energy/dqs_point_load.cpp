#include "framesim/energy/dqs_point_load.hpp"

#include <utility>

#include "framesim/core/error.hpp"

namespace framesim::energy {

DqsPointLoad::DqsPointLoad(Eigen::VectorXd linear_force, kinematics::DqsMap map, std::vector<Eigen::Vector3d> forces)
    : m_linear(std::move(linear_force)), m_map(std::move(map)), m_forces(std::move(forces)) {
  FRAMESIM_CHECK(m_linear.size() == m_map.dof_count(), "generalised force of {} entries for {} DOFs", m_linear.size(),
                 m_map.dof_count());
  FRAMESIM_CHECK(m_forces.size() == m_map.point_count(), "{} forces for {} points", m_forces.size(),
                 m_map.point_count());
}

double DqsPointLoad::value(const Eigen::VectorXd& q) const {
  double e = -m_linear.dot(q);
  const std::vector<Eigen::Vector3d> x = m_map.points(q);
  for (std::size_t p = 0; p < x.size(); ++p)
    e -= m_forces[p].dot(x[p]);
  return e;
}

Eigen::VectorXd DqsPointLoad::gradient(const Eigen::VectorXd& q) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(dof_count());
  add_gradient(q, 1.0, g);
  return g;
}

void DqsPointLoad::add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const {
  FRAMESIM_CHECK(g.size() == dof_count(), "gradient of {} entries for {} DOFs", g.size(), dof_count());
  g.noalias() -= weight * m_linear;
  const std::vector<kinematics::RigidTransform> states = m_map.rigid_states(q);
  const int N = kinematics::dof_count(m_map.frame_type());
  kinematics::DqsMap::Evaluation e;
  for (std::size_t p = 0; p < m_map.point_count(); ++p) {
    m_map.evaluate(p, states, q, true, e);
    const std::vector<std::int32_t>& frames = m_map.frames(p);
    for (std::size_t s = 0; s < frames.size(); ++s)
      g.segment(static_cast<Eigen::Index>(frames[s]) * N, N).noalias() -=
          weight * (e.point_blocks[s].transpose() * m_forces[p]);
  }
}

} // namespace framesim::energy

#include "framesim/kinematics/rest_dofs.hpp"

namespace framesim::kinematics {

Eigen::VectorXd rest_dofs(FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions) {
  const int n = dof_count(type);
  const int m = monomial_count(type);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(frame_rest_positions.size()) * n);
  for (std::size_t i = 0; i < frame_rest_positions.size(); ++i) {
    auto qi = q.segment(static_cast<Eigen::Index>(i) * n, n);
    qi.head<3>() = frame_rest_positions[i];
    for (int r = 0; r < 3 && m > 0; ++r)
      qi[3 + m * r + r] = 1.0; // Q(r, r) = 1: the linear part is the identity
  }
  return q;
}

} // namespace framesim::kinematics

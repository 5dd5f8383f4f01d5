#include "framesim/energy/point_force_energy.hpp"

#include "framesim/kinematics/linear_map.hpp"

namespace framesim::energy {

LinearEnergy point_force_energy(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                                const kinematics::PointInfluences& point, const Eigen::Vector3d& force) {
  const kinematics::LinearMap map(type, frame_rest_positions, std::span(&point, 1), kinematics::MapOrder::POINT);
  return LinearEnergy(map.points_transpose_times(std::span(&force, 1)));
}

} // namespace framesim::energy

#pragma once
/// The points of a body that contact acts on, carried by its frames.
#include <vector>

#include "framesim/kinematics/linear_map.hpp"

namespace framesim::contact {

/// Material points on a body's surface (voxel-boundary points or embedded mesh vertices) with the frames that move
/// them: x_p(q) = J_p q through the constant point Jacobian of `map` (MapOrder::POINT), and the surface area each
/// point stands for, so that contact energies approximate surface integrals (∫ κ b(d) dA) whatever the density.
struct CollisionPoints {
  kinematics::LinearMap map;
  std::vector<double> areas; ///< #points, m², > 0
  [[nodiscard]] std::size_t size() const { return areas.size(); }
};

} // namespace framesim::contact

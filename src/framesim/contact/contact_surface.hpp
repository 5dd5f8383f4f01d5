#pragma once
/// One body's collision surface in a stacked multi-body DOF vector (body–body contact).
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "framesim/contact/collision_points.hpp"

namespace framesim::contact {

/// The collision points of one body with its surface triangulated over them, and where the body's DOFs sit in the
/// stacked DOF vector of all bodies: x_p = J_p q[dof_offset, dof_offset + points.map.dof_count()).
struct ContactSurface {
  CollisionPoints points;                             ///< map over the body's own DOFs (points.map.dof_count())
  std::vector<std::array<std::int32_t, 3>> triangles; ///< #triangles indices into points, outward CCW
  Eigen::Index dof_offset = 0;                        ///< first DOF of the body in the stacked vector
};

} // namespace framesim::contact

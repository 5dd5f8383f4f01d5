#pragma once
/// The 3-vectors of a frame's DOFs that a rotation of the frame field turns: its translation and each column of its
/// Q (kinematics/frame_type.hpp: q_i = [t, Q row 0, Q row 1, Q row 2], row-major).
#include <Eigen/Core>

#include "framesim/kinematics/frame_type.hpp"

namespace framesim::energy {

/// The DOF of component c (0..2) of 3-vector v (0: the translation; 1..M: column v − 1 of Q) of the frame whose
/// first DOF is `base`, among frames with `monomials` = kinematics::monomial_count(type) columns.
inline Eigen::Index frame_vector_dof(Eigen::Index base, int monomials, int v, int c) {
  return v == 0 ? base + c : base + 3 + static_cast<Eigen::Index>(c) * monomials + (v - 1);
}

} // namespace framesim::energy

#pragma once
/// The generalised mass matrix of the frame DOFs.
#include <span>

#include <Eigen/SparseCore>

#include "framesim/kinematics/linear_map.hpp"

namespace framesim::energy {

enum class MassLumping {
  CONSISTENT, ///< M_ij = Σ_p m_p J_i(p)ᵀ J_j(p): exact kinetic energy ½ q̇ᵀ M q̇ of the point masses
  BLOCK, ///< block-diagonal: M_ii = Σ_p m_p w_i(p) J̄_i(p)ᵀ J̄_i(p), J̄_i = J_i / w_i = [I₃ | I₃ ⊗ u_iᵀ]
};

/// Mass matrix of point masses moved by `map` (M_ij = Σ_voxels ρ V J_i(p)ᵀ J_j(p), J_i = ∂x(p)/∂q_i
/// = point_block). `masses`: map.point_count() masses m_p, kilograms (typically MassPoints::masses).
/// Returns dof_count() × dof_count(), symmetric PSD, kilograms (times m² for the A DOFs); pattern: one block per
/// frame pair sharing a point (CONSISTENT) or the diagonal blocks (BLOCK).
///
/// BLOCK lumping replaces Σ_j J_j by J̄_i in each block row (exact when all u_j coincide, i.e. Σ_j w_j = 1 with a
/// common offset), so it keeps the total mass and the momentum M·q̇ of every rigid translation, and it is
/// block-diagonal, symmetric and PSD; it adds rotational inertia (the frames' own A-inertia) compared with
/// CONSISTENT.
Eigen::SparseMatrix<double> mass_matrix(const kinematics::LinearMap& map, std::span<const double> masses,
                                        MassLumping lumping = MassLumping::CONSISTENT);

} // namespace framesim::energy

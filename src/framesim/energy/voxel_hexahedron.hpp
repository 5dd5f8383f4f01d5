#pragma once
/// The stiffness of one voxel as an 8-node hexahedron with incompatible modes: the fine-scale element of the
/// cell problems (relaxed_stiffness.hpp).
#include <Eigen/Core>

namespace framesim::energy {

using Matrix24d = Eigen::Matrix<double, 24, 24>;

/// Stiffness of a box voxel of sides `spacing` (metres) with Young's modulus E (pascals) and Poisson ratio ν, for
/// the linear law ψ = μ ε:ε + λ/2 tr(ε)² (constitutive::LinearElasticity).
///
/// The element is the trilinear hexahedron enriched with the nine incompatible modes (1 − ξ²), (1 − η²), (1 − ζ²)
/// per displacement component (Wilson et al. 1973; Taylor, Beresford & Wilson 1976), integrated with 2×2×2 Gauss
/// points and condensed: K = K_uu − K_ua K_aa⁻¹ K_au. On a box the modes' derivatives are exact, so the element
/// passes the patch test (a uniform strain gives V ψ(ε) exactly) and represents pure bending without the parasitic
/// shear of the plain trilinear element, which on a voxel grid of 20 voxels across a beam would stiffen it by
/// about 1.5%. Nodes are the voxel's corners in the order n = i + 2j + 4k for the corner at
/// (i·h_x, j·h_y, k·h_z) from the voxel's lower corner; DOFs are interleaved, 3n + component.
///
/// K is symmetric positive semi-definite with exactly the six rigid motions in its null space. K scales with E, so
/// callers cache unit_voxel_stiffness(spacing, ν) per Poisson ratio and multiply.
Matrix24d voxel_stiffness(const Eigen::Vector3d& spacing, double youngs_modulus, double poisson_ratio);

/// voxel_stiffness(spacing, 1, ν).
inline Matrix24d unit_voxel_stiffness(const Eigen::Vector3d& spacing, double poisson_ratio) {
  return voxel_stiffness(spacing, 1.0, poisson_ratio);
}

/// Corner n of the voxel (0..7) as (i, j, k) in {0, 1}³.
inline Eigen::Vector3i voxel_corner(int n) {
  return {n & 1, (n >> 1) & 1, (n >> 2) & 1};
}

} // namespace framesim::energy

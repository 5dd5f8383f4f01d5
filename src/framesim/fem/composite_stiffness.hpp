#pragma once
/// The composite bricks' linear elastic stiffness from the fine voxels they hold (docs/design/017-composite-fem.md).
#include <Eigen/SparseCore>

#include <vector>

#include "framesim/fem/composite_mesh.hpp"
#include "framesim/fem/hex_assembly.hpp"
#include "framesim/material/material_image.hpp"

namespace framesim::fem {

/// How a brick's stiffness comes from its fine voxels.
enum class CompositeStiffness {
  /// K_e = Tᵀ K_f T: every fine node follows the brick's shape functions (T), so the fine material is integrated
  /// against the brick's field. Since a brick's serendipity field restricted to a fine voxel lies in the fine
  /// voxel's own serendipity space, this equals the Hessian of the linear law over composite_gauss_samples with
  /// 3×3×3 points per voxel. An upper bound on the stiffness: the brick cannot bend its field around an inclusion.
  INTEGRATED,
  /// The fine nodes inside the brick and inside its material (every fine voxel around them inside) relax to the
  /// least fine energy, the others (on the brick's faces or on the material's free surface) follow the brick's
  /// shape functions: K_e = T_bᵀ K_bb T_b − (K_ib T_b)ᵀ K_ii⁻¹ (K_ib T_b), the static condensation of the brick's
  /// interior (the "mechanical" coarsening of Nesme et al. 2009), so soft material inside a brick can shear
  /// around a stiff inclusion. K_e ≤ INTEGRATED's in the energy norm, and ≥ the fine model's; the rigid motions
  /// are its only zero-energy modes.
  CONDENSED,
};

/// The bricks' stiffness under the linear law ψ = μ ε:ε + λ/2 tr(ε)², the fine model being one 20-node hexahedron
/// per inside fine voxel (hex20_unit_stiffness × the voxel's E, per ν): a symmetric PSD matrix over the bricks'
/// nodes, DOF 3n + i for component i of node n, both triangles stored. Bricks are condensed in parallel.
/// Throws InputError when a brick's interior material touches none of its faces (CONDENSED: K_ii is singular),
/// naming the brick's cell.
/// Precondition (checked): `material` is the image `mesh` was built from.
/// With `bricks`, each brick's 60×60 matrix (in mesh.coarse's element order) is also stored there.
Eigen::SparseMatrix<double> composite_stiffness(const CompositeMesh& mesh, const material::MaterialImage& material,
                                                CompositeStiffness kind, std::vector<ElementMatrix>* bricks = nullptr);

} // namespace framesim::fem

#pragma once
/// Assembly of element matrices of a 20-node hexahedral mesh into one sparse matrix over its nodes' DOFs.
#include <cstdint>
#include <functional>
#include <span>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "framesim/fem/hex20_element.hpp"
#include "framesim/fem/hex_mesh.hpp"
#include "framesim/material/material_image.hpp"

namespace framesim::fem {

/// A 60×60 element matrix: DOF 3a + i is component i of the element's node a (C3D20 order).
using ElementMatrix = Eigen::Matrix<double, 3 * HEX20_NODES, 3 * HEX20_NODES>;

/// Which triangles of a symmetric matrix are stored.
enum class Triangles {
  BOTH,  ///< the whole matrix (what energy terms and Newton take)
  LOWER, ///< row >= column only (what a Cholesky factorisation reads)
};

/// Σ_e of the element matrices element(e) of the mesh's elements, DOF 3n + i for component i of node n: a compressed
/// matrix of 3·nodes rows whose pattern is the nodes' adjacency (every 3×3 block of two nodes sharing an element,
/// stored even where the sum is zero), so that matrices of one mesh share their pattern. Elements are visited in
/// order, so the sum is deterministic. Memory: the matrix and one index per node pair; no triplet list.
/// `element` must return a symmetric matrix when `triangles` is LOWER (only its lower blocks are read).
Eigen::SparseMatrix<double> assemble_elements(const HexMesh& mesh,
                                              const std::function<void(std::int32_t, ElementMatrix&)>& element,
                                              Triangles triangles);

/// The trilinear field of the same mesh as a subspace of its 20-node field: 3·nodes × 3·corners, corner c (a node
/// that is a corner of some element, numbered in increasing node order) carrying 1 at itself and ½ at the
/// mid-edge nodes of the edges it ends, per component (DOF 3c + i to DOF 3n + i). Every 8-node hexahedron field
/// on the mesh is exactly P y, so Pᵀ K P is the 8-node elements' stiffness integrated by K's rule: the coarse level
/// of p-multigrid (solve::TwoLevelPreconditioner).
Eigen::SparseMatrix<double> corner_prolongation(const HexMesh& mesh);

/// The mesh's stiffness under the linear law: Σ_e E_e hex20_unit_stiffness(element_size, ν_e, gauss_points), E and
/// ν of the voxel that owns element e. With gauss_points >= 3 this is exactly the Hessian of the linear law over
/// gauss_samples(mesh, material, gauss_points). Elements flagged in `left_out` (empty, or one flag per element)
/// add nothing; the pattern is the same.
/// Precondition (checked): `mesh` was built from `material`.
Eigen::SparseMatrix<double> linear_stiffness(const HexMesh& mesh, const material::MaterialImage& material,
                                             int gauss_points, Triangles triangles,
                                             std::span<const std::uint8_t> left_out = {});

} // namespace framesim::fem

#pragma once
/// Material-aware harmonic weights: per frame, the solution of ∇·(E ∇w) = 0 with w = 1 on its sources and 0 on
/// the other frames' sources (docs/derivations/harmonic-weights.md).
#include <cstdint>
#include <span>

#include <Eigen/Core>

#include "framesim/material/material_image.hpp"
#include "framesim/placement/frame.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::shape_functions {

/// Face conductance between two voxel centres of Young's moduli `e_a` and `e_b`, per unit of face area over centre
/// distance: the series value 2 E_a E_b / (E_a + E_b) (the reciprocal of the mean compliance, exact for two
/// half-voxels of constant E in series). A rigid voxel (`a_rigid`) adds no compliance: 2 E_b, the conductance from
/// its face to b's centre.
double harmonic_face_conductance(double e_a, double e_b, bool a_rigid = false);

/// The harmonic weights of every frame at every voxel, before any truncation: #voxels × #frames, rows in grid
/// order, 0 on outside voxels. For tests and small grids (dense in frames).
///
/// Discretisation: 7-point finite volumes on the inside voxels, face conductances harmonic_face_conductance() times
/// face area over centre distance, zero flux through faces to outside voxels; the seed voxels of frame i are
/// Dirichlet nodes (w_i = 1 there, w_j = 0 for j ≠ i). The matrix on the remaining inside voxels is the same for
/// every frame, an irreducible M-matrix per connected part with a source: factorised once (CHOLMOD supernodal
/// Cholesky), one solve with one right-hand side per frame. Hence Σ_i w_i = 1 and 0 <= w_i <= 1 up to round-off.
///
/// @param rigid_owners  #voxels from rigid_region_owners(), or empty: a voxel with an owner is a rigid body (its
///                      faces to the free material conduct 2 E of the free voxel), as under
///                      ShapeFunctionOptions::rigid_regions. Its voxels must be seed voxels of their owner.
/// Throws InputError when a frame has a seed voxel outside the object or shared with another frame, and when an
/// inside voxel is connected (by faces) to no frame's seed voxel.
Eigen::MatrixXd harmonic_weight_fields(const material::MaterialImage& material,
                                       std::span<const placement::Frame> frames,
                                       std::span<const std::int32_t> rigid_owners = {});

/// Fills `out` (from allocate_shape_functions()) with the top-k harmonic weights of every inside voxel, normalised
/// to sum to 1 (gradients untouched): the fields of harmonic_weight_fields(), solved in blocks of frames so that
/// memory stays at a few right-hand sides per unknown; weights below MIN_VORONOI_WEIGHT are dropped, a frame's own
/// seed voxels carry that frame alone (w = 1). Reports progress per block. Throws as harmonic_weight_fields().
void harmonic_weights(const material::MaterialImage& material, std::span<const placement::Frame> frames,
                      std::span<const std::int32_t> rigid_owners, ShapeFunctions& out);

} // namespace framesim::shape_functions

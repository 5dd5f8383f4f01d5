#pragma once
/// Smoothed (stabilised conforming) weight gradients of the samples: Chen, Wu, Yoon & You 2001 (SCNI).
#include <cstdint>
#include <span>

#include "framesim/material/material_image.hpp"
#include "framesim/quadrature/samples.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::quadrature {

/// The weight of a face between voxel `a` and its inside neighbour `b`, as seen from either side: the
/// compliance-weighted interpolation w_f = (w_a s_b + w_b s_a)/(s_a + s_b), s = 1/E, and s = 0 in a rigid region
/// (ShapeFunctions::rigid_owner), so a face of a rigid voxel takes the rigid voxel's value; ½(w_a + w_b) when both
/// are rigid. Exact where w is linear in the compliance (1D). Symmetric in a and b.
/// @return the coefficients (α_a, α_b) of w_f = α_a w_a + α_b w_b, α_a + α_b = 1
std::pair<double, double> face_coefficients(const material::MaterialImage& material,
                                            const shape_functions::ShapeFunctions& sf, std::int64_t a, std::int64_t b);

/// Replaces the ∇w of every sample of `samples` by its smoothed gradient (docs/derivations/quadrature.md
/// "Smoothed gradients"; Chen et al. 2001, eq. 22):
///   ∇̃w_i,s = (1/V_s) Σ_{faces f between a voxel of s and a voxel not in s} w_i(f) n_f A_f,
/// n_f the outward unit normal, A_f the face area. Inside faces take face_coefficients(); a face on the object's
/// boundary (outside neighbour or grid border) takes w_a + ∇w_a·(½h n) with the voxel's fitted ∇w when
/// `boundary_extrapolation`, else w_a. Face values are single-valued, so the sums telescope:
/// Σ_s V_s ∇̃w_i,s = ∮_∂Ω w_i n dA for every frame i (the integration constraint), and Σ_i ∇̃w_i,s = 0 (Σ_i w_i(f) = 1
/// on every face). Frames seen on the sample's faces but not in its influence list are appended with w = 0 and
/// ∇²w = 0; the list stays sorted by decreasing weight (stable). w and ∇²w are left as they are.
/// Cost O(#voxels · 6 · k).
/// Preconditions: samples.voxel_sample partitions the inside voxels; material and sf share the grid.
void smooth_gradients(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf,
                      bool boundary_extrapolation, Samples& samples);

/// Sets Sample::rigid_frame of every sample: the rigid region frame owning all its voxels, -1 otherwise.
void mark_rigid_samples(const shape_functions::ShapeFunctions& sf, Samples& samples);

} // namespace framesim::quadrature

#pragma once
/// Weight gradients and Hessians by local least-squares polynomial fits that never straddle a material interface.
#include <cstdint>
#include <span>

#include "framesim/material/material_image.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::shape_functions {

/// Fits ∇w (and ∇²w when sf.has_hessians) of every influence of every inside voxel.
///
/// For voxel v and frame i, the fit uses the 26-neighbourhood restricted to voxels of v's material label that
/// also list frame i, and pins the value at v: it minimises Σ_u (w_i(u) − w_i(v) − ∇w·δ_u − ½ δ_uᵀ∇²w δ_u)² with
/// δ_u = x_u − x_v. A material interface is a kink of the weights (their slope is ∝ 1/E), so a fit across it would
/// hand the stiff side the soft side's slope; restricting to one label keeps the fit one-sided there. Directions
/// the neighbourhood does not span (a one-voxel-thick plate) get a zero derivative (least-norm solution). When a
/// quadratic fit is not determined the Hessian is left at zero and the linear fit gives the gradient.
/// Afterwards Σ∇w = 0 (and Σ∇²w = 0) is restored per voxel over its listed frames only.
///
/// Rigid regions (`rigid_owners`, #voxels from rigid_region_owners(), or empty for none): a voxel with an owner
/// is part of a rigid body, so all its derivatives are zero; a voxel without one never uses such voxels in its
/// fit, because the weights kink on the region's faces (constant inside, sloped outside), as at an interface.
/// Precondition: weights normalised (Σw = 1 per inside voxel).
void fit_weight_derivatives(const material::MaterialImage& material, ShapeFunctions& sf,
                            std::span<const std::int32_t> rigid_owners = {});

} // namespace framesim::shape_functions

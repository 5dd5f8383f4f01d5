#pragma once
/// Partition of unity: normalising weights and making their derivatives sum to zero.
#include <cstdint>
#include <span>
#include <vector>

#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::shape_functions {

/// Divides the weights of `voxel` by their sum (no-op when the voxel has no influence).
void normalize_weights(ShapeFunctions& sf, std::int64_t voxel);

/// Normalises raw kernel values and their derivatives by the quotient rule, with S = Σ w:
/// w̃ = w/S, ∇w̃ = (∇w − w̃∇S)/S, ∇²w̃ = (∇²w − w̃∇²S − ∇S∇w̃ᵀ − ∇w̃∇Sᵀ)/S.
/// Precondition: Σ w > 0.
void normalize_influences(std::span<Influence> influences);

/// Given weights that sum to one, removes the part of the derivatives that breaks Σ∇w = 0 (and Σ∇²w = 0 when
/// `hessians`): ∇w_j −= w_j Σ_i ∇w_i. Only the listed (really influencing) frames take part, so an exact
/// two-frame gradient pair is left untouched.
void enforce_derivative_partition(std::span<Influence> influences, bool hessians);

} // namespace framesim::shape_functions

#pragma once
/// Projection of a symmetric tangent onto the positive semi-definite cone.
#include "framesim/core/tensor_layout.hpp"

namespace framesim::constitutive {

/// The nearest (Frobenius) positive semi-definite matrix to the symmetric 9×9 tangent `dPdF`: its eigenvalues
/// below 0 are clamped to 0 (Teran et al. 2005 use the same clamping per sample, so Newton sees a descent
/// direction). A matrix that is already PSD (no eigenvalue below −64 eps·max|eigenvalue|, i.e. negative only by
/// round-off) is returned unchanged, bit for bit.
///
/// @param dPdF  9×9 ∂vec(P)/∂vec(F), pascals; symmetric up to round-off (it is symmetrised first)
/// @return      9×9, symmetric, PSD, pascals
Matrix9d project_psd(const Matrix9d& dPdF);

} // namespace framesim::constitutive

#pragma once
/// The samples' stiffness as corotated parts: one rotation per sample, its linear stiffness turned by it (stiffness
/// warping per sample; docs/derivations/quadrature.md, "One rotation per sample").
#include <span>
#include <vector>

#include <Eigen/Core>

#include "framesim/energy/elastic_energy.hpp"
#include "framesim/energy/stiffness_part.hpp"
#include "framesim/quadrature/sample.hpp"

namespace framesim::energy {

/// One StiffnessPart per sample that has integration points: ElasticEnergy::sample_stiffness (its points' stiffness
/// at rest: the moment cubature, reduced shear and the rigid regions' stiffening as `elastic` integrates them) on
/// its frames' DOFs, frames in increasing order, and as its gradient the deformation gradient map at the sample's
/// centre p_s. With CorotatedPartsEnergy (translations not projected: K_s sees none), sample s's energy is
/// Σ_j V_j ψ_lin(R_sᵀ F_j): the linear law of each point's deformation gradient turned back by R_s, the polar
/// rotation of F(p_s) — because F is linear in q, turning every 3-vector of q by R_sᵀ turns every F by R_sᵀ.
/// `samples` and `frame_rest_positions` are those `elastic` was built from.
[[nodiscard]] std::vector<StiffnessPart> sample_parts(const ElasticEnergy& elastic,
                                                      std::span<const Eigen::Vector3d> frame_rest_positions,
                                                      std::span<const quadrature::Sample> samples);

} // namespace framesim::energy

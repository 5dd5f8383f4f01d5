#pragma once
/// Stress measures for output: Cauchy stress from the first Piola stress, and the von Mises equivalent stress.
#include <cmath>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

#include "framesim/constitutive/constitutive_law.hpp"

namespace framesim::constitutive {

/// Cauchy stress σ = P Fᵀ / det F, 3×3, pascals. `P`: first Piola–Kirchhoff stress (Pa); `F`: deformation
/// gradient with det F > 0 (for det F <= 0 the nominal stress P Fᵀ is returned, so output stays finite).
inline Eigen::Matrix3d cauchy_stress(const Eigen::Matrix3d& P, const Eigen::Matrix3d& F) {
  const double J = F.determinant();
  const Eigen::Matrix3d tau = P * F.transpose();
  return J > 0.0 ? Eigen::Matrix3d(tau / J) : tau;
}

/// Von Mises equivalent stress √(3/2 s:s) of the deviator s = σ − tr(σ)/3 I, pascals (0 for any hydrostatic σ;
/// equals |σ₁₁| for uniaxial stress).
inline double von_mises_stress(const Eigen::Matrix3d& sigma) {
  const Eigen::Matrix3d sym = 0.5 * (sigma + sigma.transpose());
  const Eigen::Matrix3d s = sym - sym.trace() / 3.0 * Eigen::Matrix3d::Identity();
  return std::sqrt(1.5 * s.squaredNorm());
}

/// Von Mises stress of the Cauchy stress of each point: `F` and `laws` of the same length (checked by the caller),
/// pascals, one value per point (the surface pictures and the viewer's stress colours).
inline std::vector<double> von_mises_stresses(std::span<const Eigen::Matrix3d> F,
                                              std::span<const ConstitutiveLaw> laws) {
  std::vector<double> out(F.size());
  for (std::size_t p = 0; p < F.size(); ++p)
    out[p] = von_mises_stress(cauchy_stress(laws[p].first_piola(F[p]), F[p]));
  return out;
}

} // namespace framesim::constitutive

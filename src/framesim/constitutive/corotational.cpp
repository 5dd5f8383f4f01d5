#include "framesim/constitutive/corotational.hpp"

#include <algorithm>
#include <cmath>

#include "framesim/constitutive/polar_decomposition.hpp"
#include "framesim/constitutive/rotation_variant_svd.hpp"

namespace framesim::constitutive {

namespace {

double energy_of(const RotationVariantSvd& svd, const LameParameters& lame) {
  const double trace_strain = svd.sigma.sum() - 3.0;
  return lame.mu * (svd.sigma.array() - 1.0).square().sum() + 0.5 * lame.lambda * trace_strain * trace_strain;
}

Eigen::Matrix3d stress_of(const Eigen::Matrix3d& F, const Eigen::Matrix3d& R, const RotationVariantSvd& svd,
                          const LameParameters& lame) {
  return 2.0 * lame.mu * (F - R) + lame.lambda * (svd.sigma.sum() - 3.0) * R;
}

/// The tangent in closed form, with its eigensystem (Smith et al. 2019, "Analytic eigensystems for isotropic
/// distortion energies"): ∂R/∂F = Σ_k 2/(σ_a + σ_b) t_k t_kᵀ over the three twist modes t_k = vec(u_a v_bᵀ −
/// u_b v_aᵀ)/√2, which are orthonormal and orthogonal to vec(R). So H = 2μ I + λ r rᵀ + c ∂R/∂F, c = λ tr(S − I)
/// − 2μ, has the eigenvalues 2μ + 2c/(σ_a + σ_b) on the twist modes and 2μ, 2μ, 2μ, 2μ, 2μ, 2μ + 3λ > 0 on the
/// other six. The PSD projection clamps only the twist eigenvalues at 0: no 9×9 eigendecomposition.
Matrix9d tangent_of(const Eigen::Matrix3d& R, const RotationVariantSvd& svd, const LameParameters& lame, bool project) {
  const Vector9d r = flatten(R);
  Matrix9d H = 2.0 * lame.mu * Matrix9d::Identity();
  H.noalias() += lame.lambda * r * r.transpose();
  const double c = lame.lambda * (svd.sigma.sum() - 3.0) - 2.0 * lame.mu;
  const RotationDerivativeModes modes = rotation_derivative_modes(svd);
  for (int k = 0; k < 3; ++k) {
    const double twist = c * modes.eigenvalue[k]; // this mode's eigenvalue is 2μ + twist
    const double weight = project ? std::max(twist, -2.0 * lame.mu) : twist;
    const Vector9d& t = modes.twist[static_cast<std::size_t>(k)];
    H.noalias() += weight * t * t.transpose();
  }
  return H;
}

} // namespace

double Corotational::energy_density(const Eigen::Matrix3d& F, const LameParameters& lame) {
  return energy_of(rotation_variant_svd(F), lame);
}

Eigen::Matrix3d Corotational::first_piola(const Eigen::Matrix3d& F, const LameParameters& lame) {
  const RotationVariantSvd svd = rotation_variant_svd(F);
  return stress_of(F, svd.U * svd.V.transpose(), svd, lame);
}

Matrix9d Corotational::first_piola_derivative(const Eigen::Matrix3d& F, const LameParameters& lame, bool project_psd) {
  const RotationVariantSvd svd = rotation_variant_svd(F);
  return tangent_of(svd.U * svd.V.transpose(), svd, lame, project_psd);
}

StressEvaluation Corotational::energy_and_stress(const Eigen::Matrix3d& F, const LameParameters& lame) {
  const RotationVariantSvd svd = rotation_variant_svd(F);
  return {energy_of(svd, lame), stress_of(F, svd.U * svd.V.transpose(), svd, lame)};
}

StressEvaluation Corotational::energy_and_stress(const Eigen::Matrix3d& F, const LameParameters& lame,
                                                 RotationVariantSvd& svd) {
  svd = rotation_variant_svd(F);
  return {energy_of(svd, lame), stress_of(F, svd.U * svd.V.transpose(), svd, lame)};
}

Matrix9d Corotational::first_piola_derivative(const RotationVariantSvd& svd, const LameParameters& lame,
                                              bool project_psd) {
  return tangent_of(svd.U * svd.V.transpose(), svd, lame, project_psd);
}

LawEvaluation Corotational::evaluate(const Eigen::Matrix3d& F, const LameParameters& lame, bool project_psd) {
  const RotationVariantSvd svd = rotation_variant_svd(F);
  const Eigen::Matrix3d R = svd.U * svd.V.transpose();
  return {energy_of(svd, lame), stress_of(F, R, svd, lame), tangent_of(R, svd, lame, project_psd)};
}

} // namespace framesim::constitutive

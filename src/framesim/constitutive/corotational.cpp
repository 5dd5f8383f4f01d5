#include "framesim/constitutive/corotational.hpp"

#include "framesim/constitutive/polar_decomposition.hpp"
#include "framesim/constitutive/project_psd.hpp"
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

Matrix9d tangent_of(const Eigen::Matrix3d& R, const RotationVariantSvd& svd, const LameParameters& lame, bool project) {
  const Vector9d r = flatten(R);
  Matrix9d H = 2.0 * lame.mu * Matrix9d::Identity();
  H.noalias() += lame.lambda * r * r.transpose();
  H.noalias() += (lame.lambda * (svd.sigma.sum() - 3.0) - 2.0 * lame.mu) * rotation_derivative(svd);
  return project ? constitutive::project_psd(H) : H;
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

LawEvaluation Corotational::evaluate(const Eigen::Matrix3d& F, const LameParameters& lame, bool project_psd) {
  const RotationVariantSvd svd = rotation_variant_svd(F);
  const Eigen::Matrix3d R = svd.U * svd.V.transpose();
  return {energy_of(svd, lame), stress_of(F, R, svd, lame), tangent_of(R, svd, lame, project_psd)};
}

} // namespace framesim::constitutive

#include "framesim/constitutive/linear_elasticity.hpp"

namespace framesim::constitutive {

namespace {
Eigen::Matrix3d small_strain(const Eigen::Matrix3d& F) {
  return 0.5 * (F + F.transpose()) - Eigen::Matrix3d::Identity();
}
} // namespace

double LinearElasticity::energy_density(const Eigen::Matrix3d& F, const LameParameters& lame) {
  const Eigen::Matrix3d eps = small_strain(F);
  const double tr = eps.trace();
  return lame.mu * eps.squaredNorm() + 0.5 * lame.lambda * tr * tr;
}

Eigen::Matrix3d LinearElasticity::first_piola(const Eigen::Matrix3d& F, const LameParameters& lame) {
  const Eigen::Matrix3d eps = small_strain(F);
  return 2.0 * lame.mu * eps + lame.lambda * eps.trace() * Eigen::Matrix3d::Identity();
}

Matrix9d LinearElasticity::hooke_tangent(const LameParameters& lame) {
  Matrix9d H = lame.mu * Matrix9d::Identity();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      H(3 * i + j, 3 * j + i) += lame.mu; // δil δjk: the transpose map vec(F) -> vec(Fᵀ)
      H(4 * i, 4 * j) += lame.lambda;     // δij δkl: vec(I) vec(I)ᵀ
    }
  return H;
}

Matrix9d LinearElasticity::first_piola_derivative(const Eigen::Matrix3d& /*F*/, const LameParameters& lame,
                                                  bool /*project_psd*/) {
  return hooke_tangent(lame);
}

LawEvaluation LinearElasticity::evaluate(const Eigen::Matrix3d& F, const LameParameters& lame, bool /*project_psd*/) {
  const Eigen::Matrix3d eps = small_strain(F);
  const double tr = eps.trace();
  return {lame.mu * eps.squaredNorm() + 0.5 * lame.lambda * tr * tr,
          2.0 * lame.mu * eps + lame.lambda * tr * Eigen::Matrix3d::Identity(), hooke_tangent(lame)};
}

} // namespace framesim::constitutive

#include "framesim/constitutive/stable_neo_hookean.hpp"

#include <cmath>

#include "framesim/constitutive/determinant_derivatives.hpp"
#include "framesim/core/project_psd.hpp"

namespace framesim::constitutive {

namespace {

double energy_of(double I_C, double J, const StableNeoHookean::Parameters& p) {
  const double rest = 0.5 * p.lambda * (1.0 - p.alpha) * (1.0 - p.alpha) - 0.5 * p.mu * std::log(4.0);
  return 0.5 * p.mu * (I_C - 3.0) + 0.5 * p.lambda * (J - p.alpha) * (J - p.alpha) - 0.5 * p.mu * std::log(I_C + 1.0) -
         rest;
}

Eigen::Matrix3d stress_of(const Eigen::Matrix3d& F, double I_C, double J, const Eigen::Matrix3d& dJdF,
                          const StableNeoHookean::Parameters& p) {
  return p.mu * (1.0 - 1.0 / (I_C + 1.0)) * F + p.lambda * (J - p.alpha) * dJdF;
}

Matrix9d tangent_of(const Eigen::Matrix3d& F, double I_C, double J, const Eigen::Matrix3d& dJdF,
                    const StableNeoHookean::Parameters& p, bool project) {
  const Vector9d f = flatten(F);
  const Vector9d g = flatten(dJdF);
  const double inv = 1.0 / (I_C + 1.0);
  Matrix9d H = p.lambda * (J - p.alpha) * determinant_hessian(F);
  H.diagonal().array() += p.mu * (1.0 - inv);
  H.noalias() += (2.0 * p.mu * inv * inv) * f * f.transpose();
  H.noalias() += p.lambda * g * g.transpose();
  return project ? core::project_psd<9>(H) : H;
}

} // namespace

StableNeoHookean::Parameters StableNeoHookean::reparameterise(const LameParameters& lame) {
  Parameters p;
  p.mu = 4.0 * lame.mu / 3.0;
  p.lambda = lame.lambda + 5.0 * lame.mu / 6.0;
  p.alpha = 1.0 + 0.75 * p.mu / p.lambda;
  return p;
}

double StableNeoHookean::energy_density(const Eigen::Matrix3d& F, const LameParameters& lame) {
  return energy_of(F.squaredNorm(), F.determinant(), reparameterise(lame));
}

Eigen::Matrix3d StableNeoHookean::first_piola(const Eigen::Matrix3d& F, const LameParameters& lame) {
  return stress_of(F, F.squaredNorm(), F.determinant(), determinant_gradient(F), reparameterise(lame));
}

Matrix9d StableNeoHookean::first_piola_derivative(const Eigen::Matrix3d& F, const LameParameters& lame,
                                                  bool project_psd) {
  return tangent_of(F, F.squaredNorm(), F.determinant(), determinant_gradient(F), reparameterise(lame), project_psd);
}

LawEvaluation StableNeoHookean::evaluate(const Eigen::Matrix3d& F, const LameParameters& lame, bool project_psd) {
  const Parameters p = reparameterise(lame);
  const double I_C = F.squaredNorm();
  const double J = F.determinant();
  const Eigen::Matrix3d dJdF = determinant_gradient(F);
  return {energy_of(I_C, J, p), stress_of(F, I_C, J, dJdF, p), tangent_of(F, I_C, J, dJdF, p, project_psd)};
}

} // namespace framesim::constitutive

#include "framesim/constitutive/st_venant_kirchhoff.hpp"

#include "framesim/core/project_psd.hpp"

namespace framesim::constitutive {

namespace {

Eigen::Matrix3d green_strain(const Eigen::Matrix3d& F) {
  return 0.5 * (F.transpose() * F - Eigen::Matrix3d::Identity());
}

Eigen::Matrix3d second_piola(const Eigen::Matrix3d& E, const LameParameters& lame) {
  return 2.0 * lame.mu * E + lame.lambda * E.trace() * Eigen::Matrix3d::Identity();
}

Matrix9d tangent_of(const Eigen::Matrix3d& F, const Eigen::Matrix3d& S, const LameParameters& lame, bool project) {
  const Eigen::Matrix3d B = F * F.transpose();
  const Vector9d f = flatten(F);
  Matrix9d H = lame.lambda * f * f.transpose();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l) {
          double h = lame.mu * F(i, l) * F(k, j);
          if (i == k)
            h += S(l, j);
          if (j == l)
            h += lame.mu * B(i, k);
          H(3 * i + j, 3 * k + l) += h;
        }
  return project ? core::project_psd<9>(H) : H;
}

} // namespace

double StVenantKirchhoff::energy_density(const Eigen::Matrix3d& F, const LameParameters& lame) {
  const Eigen::Matrix3d E = green_strain(F);
  const double tr = E.trace();
  return lame.mu * E.squaredNorm() + 0.5 * lame.lambda * tr * tr;
}

Eigen::Matrix3d StVenantKirchhoff::first_piola(const Eigen::Matrix3d& F, const LameParameters& lame) {
  return F * second_piola(green_strain(F), lame);
}

Matrix9d StVenantKirchhoff::first_piola_derivative(const Eigen::Matrix3d& F, const LameParameters& lame,
                                                   bool project_psd) {
  return tangent_of(F, second_piola(green_strain(F), lame), lame, project_psd);
}

LawEvaluation StVenantKirchhoff::evaluate(const Eigen::Matrix3d& F, const LameParameters& lame, bool project_psd) {
  const Eigen::Matrix3d E = green_strain(F);
  const Eigen::Matrix3d S = second_piola(E, lame);
  const double tr = E.trace();
  return {lame.mu * E.squaredNorm() + 0.5 * lame.lambda * tr * tr, F * S, tangent_of(F, S, lame, project_psd)};
}

} // namespace framesim::constitutive

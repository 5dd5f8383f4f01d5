#include "framesim/constitutive/mooney_rivlin.hpp"

#include <cmath>
#include <limits>

#include "framesim/constitutive/determinant_derivatives.hpp"
#include "framesim/core/project_psd.hpp"

namespace framesim::constitutive {

namespace {

constexpr double NOT_A_NUMBER = std::numeric_limits<double>::quiet_NaN();

/// ψ as a function of (I1, I2, J) and its partial derivatives up to second order (the ones that are not zero:
/// ψ is linear in I1 and I2).
struct InvariantDerivatives {
  double psi = 0.0;
  double d1 = 0.0, d2 = 0.0, dJ = 0.0;    // ∂ψ/∂I1, ∂ψ/∂I2, ∂ψ/∂J
  double d1J = 0.0, d2J = 0.0, dJJ = 0.0; // ∂²ψ/∂I1∂J, ∂²ψ/∂I2∂J, ∂²ψ/∂J²
};

InvariantDerivatives invariant_derivatives(double I1, double I2, double J, const MooneyRivlin::Parameters& p) {
  const double j13 = 1.0 / std::cbrt(J); // J^(-1/3)
  const double j23 = j13 * j13;          // J^(-2/3)
  const double j43 = j23 * j23;          // J^(-4/3)
  const double inv_J = 1.0 / J;
  InvariantDerivatives d;
  d.psi = p.c10 * (j23 * I1 - 3.0) + p.c01 * (j43 * I2 - 3.0) + 0.5 * p.kappa * (J - 1.0) * (J - 1.0);
  d.d1 = p.c10 * j23;
  d.d2 = p.c01 * j43;
  d.dJ = (-2.0 / 3.0) * p.c10 * j23 * I1 * inv_J - (4.0 / 3.0) * p.c01 * j43 * I2 * inv_J + p.kappa * (J - 1.0);
  d.d1J = (-2.0 / 3.0) * p.c10 * j23 * inv_J;
  d.d2J = (-4.0 / 3.0) * p.c01 * j43 * inv_J;
  d.dJJ = (10.0 / 9.0) * p.c10 * j23 * I1 * inv_J * inv_J + (28.0 / 9.0) * p.c01 * j43 * I2 * inv_J * inv_J + p.kappa;
  return d;
}

/// The kinematic quantities of F the law needs.
struct Kinematics {
  double I1 = 0.0, I2 = 0.0, J = 0.0;
  Eigen::Matrix3d C, dI1, dI2, dJ; // FᵀF and ∂I1/∂F = 2F, ∂I2/∂F = 2(I1 F − F C), ∂J/∂F = cof F
};

Kinematics kinematics(const Eigen::Matrix3d& F) {
  Kinematics k;
  k.C = F.transpose() * F;
  k.I1 = k.C.trace();
  k.I2 = 0.5 * (k.I1 * k.I1 - k.C.squaredNorm());
  k.J = F.determinant();
  k.dI1 = 2.0 * F;
  k.dI2 = 2.0 * (k.I1 * F - F * k.C);
  k.dJ = determinant_gradient(F);
  return k;
}

Eigen::Matrix3d stress_of(const Kinematics& k, const InvariantDerivatives& d) {
  return d.d1 * k.dI1 + d.d2 * k.dI2 + d.dJ * k.dJ;
}

/// ∂²I2/∂F_ij∂F_kl = 2[2 F_ij F_kl + I1 δik δjl − δik C_lj − F_il F_kj − (FFᵀ)_ik δjl].
Matrix9d second_invariant_hessian(const Eigen::Matrix3d& F, const Kinematics& k) {
  const Eigen::Matrix3d B = F * F.transpose();
  const Vector9d f = flatten(F);
  Matrix9d H = 4.0 * f * f.transpose();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int a = 0; a < 3; ++a)
        for (int l = 0; l < 3; ++l) {
          double h = -2.0 * F(i, l) * F(a, j);
          if (i == a)
            h -= 2.0 * k.C(l, j);
          if (j == l)
            h -= 2.0 * B(i, a);
          if (i == a && j == l)
            h += 2.0 * k.I1;
          H(3 * i + j, 3 * a + l) += h;
        }
  return H;
}

Matrix9d tangent_of(const Eigen::Matrix3d& F, const Kinematics& k, const InvariantDerivatives& d, bool project) {
  const Vector9d g1 = flatten(k.dI1);
  const Vector9d g2 = flatten(k.dI2);
  const Vector9d gJ = flatten(k.dJ);
  Matrix9d H = d.d2 * second_invariant_hessian(F, k) + d.dJ * determinant_hessian(F);
  H.diagonal().array() += 2.0 * d.d1; // ∂²I1/∂F² = 2 I
  H.noalias() += d.d1J * (g1 * gJ.transpose() + gJ * g1.transpose());
  H.noalias() += d.d2J * (g2 * gJ.transpose() + gJ * g2.transpose());
  H.noalias() += d.dJJ * gJ * gJ.transpose();
  return project ? core::project_psd<9>(H) : H;
}

} // namespace

MooneyRivlin::Parameters MooneyRivlin::reparameterise(const LameParameters& lame) {
  return {0.25 * lame.mu, 0.25 * lame.mu, lame.lambda + 2.0 * lame.mu / 3.0};
}

double MooneyRivlin::energy_density(const Eigen::Matrix3d& F, const LameParameters& lame) {
  const Kinematics k = kinematics(F);
  if (!(k.J > 0.0))
    return std::numeric_limits<double>::infinity();
  return invariant_derivatives(k.I1, k.I2, k.J, reparameterise(lame)).psi;
}

Eigen::Matrix3d MooneyRivlin::first_piola(const Eigen::Matrix3d& F, const LameParameters& lame) {
  const Kinematics k = kinematics(F);
  if (!(k.J > 0.0))
    return Eigen::Matrix3d::Constant(NOT_A_NUMBER);
  return stress_of(k, invariant_derivatives(k.I1, k.I2, k.J, reparameterise(lame)));
}

Matrix9d MooneyRivlin::first_piola_derivative(const Eigen::Matrix3d& F, const LameParameters& lame, bool project_psd) {
  const Kinematics k = kinematics(F);
  if (!(k.J > 0.0))
    return Matrix9d::Constant(NOT_A_NUMBER);
  return tangent_of(F, k, invariant_derivatives(k.I1, k.I2, k.J, reparameterise(lame)), project_psd);
}

LawEvaluation MooneyRivlin::evaluate(const Eigen::Matrix3d& F, const LameParameters& lame, bool project_psd) {
  const Kinematics k = kinematics(F);
  if (!(k.J > 0.0))
    return {std::numeric_limits<double>::infinity(), Eigen::Matrix3d::Constant(NOT_A_NUMBER),
            Matrix9d::Constant(NOT_A_NUMBER)};
  const InvariantDerivatives d = invariant_derivatives(k.I1, k.I2, k.J, reparameterise(lame));
  return {d.psi, stress_of(k, d), tangent_of(F, k, d, project_psd)};
}

} // namespace framesim::constitutive

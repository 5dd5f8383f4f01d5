#include "framesim/constitutive/polar_decomposition.hpp"

#include <algorithm>
#include <cmath>

namespace framesim::constitutive {

PolarDecomposition polar_decomposition(const RotationVariantSvd& svd) {
  return {svd.U * svd.V.transpose(), svd.V * svd.sigma.asDiagonal() * svd.V.transpose()};
}

PolarDecomposition polar_decomposition(const Eigen::Matrix3d& F) {
  return polar_decomposition(rotation_variant_svd(F));
}

RotationDerivativeModes rotation_derivative_modes(const RotationVariantSvd& svd) {
  const double floor = 1e-12 * std::max(svd.sigma.cwiseAbs().maxCoeff(), 1.0);
  constexpr int PAIRS[3][2] = {{0, 1}, {1, 2}, {0, 2}};
  RotationDerivativeModes modes;
  for (int k = 0; k < 3; ++k) {
    const int a = PAIRS[k][0];
    const int b = PAIRS[k][1];
    // T = U (e_a e_bᵀ − e_b e_aᵀ) Vᵀ / √2 = (u_a v_bᵀ − u_b v_aᵀ) / √2.
    modes.twist[static_cast<std::size_t>(k)] = flatten(Eigen::Matrix3d(
        (svd.U.col(a) * svd.V.col(b).transpose() - svd.U.col(b) * svd.V.col(a).transpose()) / std::sqrt(2.0)));
    double sum = svd.sigma[a] + svd.sigma[b];
    if (std::abs(sum) < floor)
      sum = sum < 0.0 ? -floor : floor;
    modes.eigenvalue[k] = 2.0 / sum;
  }
  return modes;
}

Matrix9d rotation_derivative(const RotationVariantSvd& svd) {
  const RotationDerivativeModes modes = rotation_derivative_modes(svd);
  Matrix9d dRdF = Matrix9d::Zero();
  for (int k = 0; k < 3; ++k) {
    const Vector9d& t = modes.twist[static_cast<std::size_t>(k)];
    dRdF.noalias() += modes.eigenvalue[k] * t * t.transpose();
  }
  return dRdF;
}

} // namespace framesim::constitutive

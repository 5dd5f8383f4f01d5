// The incompatible-mode hexahedron of one voxel.
#include "framesim/energy/voxel_hexahedron.hpp"

#include <cmath>

#include <Eigen/Cholesky>

#include "framesim/constitutive/lame_parameters.hpp"

namespace framesim::energy {
namespace {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

/// Voigt elasticity of the linear law, engineering shears (ε = [xx, yy, zz, 2xy, 2yz, 2zx]).
Matrix6d voigt_elasticity(double lambda, double mu) {
  Matrix6d D = Matrix6d::Zero();
  D.topLeftCorner<3, 3>().setConstant(lambda);
  D.topLeftCorner<3, 3>().diagonal().array() += 2.0 * mu;
  D.bottomRightCorner<3, 3>().diagonal().setConstant(mu);
  return D;
}

/// Strain rows of one displacement-gradient column: for a field u_c = N(x) e_c, ε gets ∂N/∂x_d in these rows.
void add_strain_column(Eigen::Ref<Eigen::Matrix<double, 6, 3>> B, const Eigen::Vector3d& dN) {
  // Normal strains.
  B(0, 0) = dN.x();
  B(1, 1) = dN.y();
  B(2, 2) = dN.z();
  // Shears: 2ε_xy = ∂u_x/∂y + ∂u_y/∂x, 2ε_yz, 2ε_zx.
  B(3, 0) = dN.y();
  B(3, 1) = dN.x();
  B(4, 1) = dN.z();
  B(4, 2) = dN.y();
  B(5, 0) = dN.z();
  B(5, 2) = dN.x();
}

} // namespace

Matrix24d voxel_stiffness(const Eigen::Vector3d& spacing, double youngs_modulus, double poisson_ratio) {
  const constitutive::LameParameters lame = constitutive::lame_parameters(youngs_modulus, poisson_ratio);
  const Matrix6d D = voigt_elasticity(lame.lambda, lame.mu);
  // x = x_0 + (1 + ξ) h / 2: ∂ξ/∂x = 2 / h, det J = h_x h_y h_z / 8.
  const Eigen::Vector3d scale = (2.0 * spacing.cwiseInverse());
  const double det = spacing.prod() / 8.0;
  const double g = 1.0 / std::sqrt(3.0);
  Matrix24d Kuu = Matrix24d::Zero();
  Eigen::Matrix<double, 24, 9> Kua = Eigen::Matrix<double, 24, 9>::Zero();
  Eigen::Matrix<double, 9, 9> Kaa = Eigen::Matrix<double, 9, 9>::Zero();
  for (int gp = 0; gp < 8; ++gp) {
    const Eigen::Vector3d xi(voxel_corner(gp).cast<double>().array() * 2.0 * g - g);
    Eigen::Matrix<double, 6, 24> Bu = Eigen::Matrix<double, 6, 24>::Zero();
    for (int n = 0; n < 8; ++n) {
      const Eigen::Vector3d s = voxel_corner(n).cast<double>().array() * 2.0 - 1.0;   // corner in {−1, 1}³
      const Eigen::Vector3d f = (Eigen::Vector3d::Ones() + s.cwiseProduct(xi)) / 2.0; // 1D factors
      const Eigen::Vector3d dN(s.x() / 2.0 * f.y() * f.z() * scale.x(), f.x() * s.y() / 2.0 * f.z() * scale.y(),
                               f.x() * f.y() * s.z() / 2.0 * scale.z());
      add_strain_column(Bu.middleCols<3>(3 * n), dN);
    }
    // Incompatible modes P_d = 1 − ξ_d², ∂P_d/∂x_d = −2 ξ_d · 2 / h_d, times each displacement component.
    Eigen::Matrix<double, 6, 9> Ba = Eigen::Matrix<double, 6, 9>::Zero();
    for (int d = 0; d < 3; ++d) {
      Eigen::Vector3d dP = Eigen::Vector3d::Zero();
      dP(d) = -2.0 * xi(d) * scale(d);
      add_strain_column(Ba.middleCols<3>(3 * d), dP);
    }
    Kuu.noalias() += det * Bu.transpose() * D * Bu;
    Kua.noalias() += det * Bu.transpose() * D * Ba;
    Kaa.noalias() += det * Ba.transpose() * D * Ba;
  }
  const Eigen::LLT<Eigen::Matrix<double, 9, 9>> modes(Kaa);
  Matrix24d K = Kuu - Kua * modes.solve(Kua.transpose());
  return 0.5 * (K + K.transpose());
}

} // namespace framesim::energy

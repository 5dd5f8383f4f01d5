// The incompatible-mode voxel hexahedron: symmetry, its null space (the six rigid motions), the patch test, and
// exact pure bending, all derived from linear elasticity.
#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Eigenvalues>

#include "framesim/constitutive/lame_parameters.hpp"
#include "framesim/energy/voxel_hexahedron.hpp"

namespace framesim::energy {
namespace {

const Eigen::Vector3d SPACING(0.02, 0.03, 0.05); // a box, not a cube: the element's scaling is tested too

/// The nodal DOFs of a displacement field u(x) at the corners of the voxel [0, h].
template <class Field>
Eigen::Matrix<double, 24, 1> nodal(const Field& u) {
  Eigen::Matrix<double, 24, 1> d;
  for (int n = 0; n < 8; ++n)
    d.segment<3>(3 * n) = u(voxel_corner(n).cast<double>().cwiseProduct(SPACING));
  return d;
}

TEST(VoxelHexahedron, SymmetricWithTheRigidMotionsAsNullSpace) {
  for (const double nu : {0.0, 0.3, 0.45}) {
    const Matrix24d K = voxel_stiffness(SPACING, 2e6, nu);
    EXPECT_LT((K - K.transpose()).norm(), 1e-12 * K.norm());
    const Eigen::SelfAdjointEigenSolver<Matrix24d> eigen(K);
    const double largest = eigen.eigenvalues()(23);
    for (int i = 0; i < 6; ++i)
      EXPECT_LT(std::abs(eigen.eigenvalues()(i)), 1e-10 * largest) << "nu " << nu << " eigenvalue " << i;
    EXPECT_GT(eigen.eigenvalues()(6), 1e-3 * largest) << "nu " << nu << ": a seventh zero-energy mode";
    // An infinitesimal rotation and a translation have no energy.
    const Eigen::Vector3d w(0.3, -0.2, 0.5);
    const auto rigid = nodal([&](const Eigen::Vector3d& x) { return Eigen::Vector3d(w.cross(x) + w); });
    EXPECT_LT((K * rigid).norm(), 1e-10 * K.norm() * rigid.norm());
  }
}

TEST(VoxelHexahedron, PatchTestGivesTheUniformStrainEnergy) {
  const double E = 3e5;
  for (const double nu : {0.0, 0.25, 0.49}) {
    const Matrix24d K = voxel_stiffness(SPACING, E, nu);
    Eigen::Matrix3d grad;
    grad << 0.01, 0.004, -0.002, 0.001, -0.003, 0.006, 0.002, 0.005, 0.008;
    const auto d = nodal([&](const Eigen::Vector3d& x) { return Eigen::Vector3d(grad * x); });
    const Eigen::Matrix3d eps = 0.5 * (grad + grad.transpose());
    const constitutive::LameParameters lame = constitutive::lame_parameters(E, nu);
    const double psi = lame.mu * eps.squaredNorm() + 0.5 * lame.lambda * eps.trace() * eps.trace();
    const double energy = 0.5 * d.dot(K * d);
    EXPECT_NEAR(energy, SPACING.prod() * psi, 1e-12 * SPACING.prod() * psi) << "nu " << nu;
  }
}

TEST(VoxelHexahedron, PureBendingIsExact) {
  // Saint-Venant pure bending about y with curvature κ, neutral plane through the voxel's centre z_c:
  // u_x = κ x (z − z_c), u_y = −ν κ y (z − z_c), u_z = −κ/2 (x² + ν((z − z_c)² − y²)); σ_xx = E κ (z − z_c) is the
  // only stress, so ψ = E κ² (z − z_c)² / 2 and ∫ψ = E κ² h_x h_y h_z³ / 24. The incompatible modes carry the
  // quadratic terms, so the condensed element gets it exactly, where the trilinear element adds parasitic shear.
  const double E = 1e6;
  const double kappa = 0.7;
  const double zc = SPACING.z() / 2.0;
  for (const double nu : {0.0, 0.3}) {
    const Matrix24d K = voxel_stiffness(SPACING, E, nu);
    const auto d = nodal([&](const Eigen::Vector3d& p) {
      const double z = p.z() - zc;
      return Eigen::Vector3d(kappa * p.x() * z, -nu * kappa * p.y() * z,
                             -kappa / 2.0 * (p.x() * p.x() + nu * (z * z - p.y() * p.y())));
    });
    const double exact = E * kappa * kappa * SPACING.x() * SPACING.y() * std::pow(SPACING.z(), 3) / 24.0;
    EXPECT_NEAR(0.5 * d.dot(K * d), exact, 1e-10 * exact) << "nu " << nu;
  }
}

TEST(VoxelHexahedron, ScalesWithYoungsModulus) {
  const Matrix24d unit = unit_voxel_stiffness(SPACING, 0.3);
  EXPECT_LT((voxel_stiffness(SPACING, 7.5e4, 0.3) - 7.5e4 * unit).norm(), 1e-12 * 7.5e4 * unit.norm());
}

} // namespace
} // namespace framesim::energy

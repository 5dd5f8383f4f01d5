// mass_matrix / mass_points on a real heterogeneous scene: total mass, momentum of rigid translations, kinetic
// energy against the point masses, symmetry and PSD, for the consistent and the block-lumped matrix.
#include <gtest/gtest.h>

#include <random>

#include <Eigen/Eigenvalues>

#include "framesim/energy/mass_matrix.hpp"
#include "framesim/energy/mass_points.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "shape_functions/shape_test_scenes.hpp"
#include "support/finite_difference.hpp"

namespace framesim {
namespace {

using kinematics::FrameType;

struct MassScene {
  testing::RandomScene scene;
  shape_functions::ShapeFunctions sf;
  energy::MassPoints points;
};

MassScene mass_scene(std::uint64_t seed) {
  MassScene s;
  s.scene = testing::random_scene(seed, 10, 5);
  s.sf = shape_functions::build_shape_functions(s.scene.material, s.scene.frames, {});
  s.points = energy::mass_points(s.scene.material, s.sf);
  return s;
}

/// DOFs of a rigid translation velocity v: t_i = v, Q_i = 0.
Eigen::VectorXd translation(FrameType type, std::int32_t frames, const Eigen::Vector3d& v) {
  const int n = kinematics::dof_count(type);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(frames * n);
  for (std::int32_t i = 0; i < frames; ++i)
    q.segment<3>(i * n) = v;
  return q;
}

class EnergyMassMatrix : public ::testing::TestWithParam<std::tuple<FrameType, energy::MassLumping>> {};

TEST_P(EnergyMassMatrix, TotalMassMomentumSymmetryPsd) {
  const auto [type, lumping] = GetParam();
  const MassScene s = mass_scene(4);
  double expected_mass = 0.0;
  for (std::int64_t v = 0; v < s.scene.material.grid.voxel_count(); ++v)
    if (s.scene.material.inside[static_cast<std::size_t>(v)])
      expected_mass += s.scene.material.density[static_cast<std::size_t>(v)] * s.scene.material.grid.voxel_volume();
  EXPECT_NEAR(s.points.total_mass(), expected_mass, 1e-12 * expected_mass);

  const kinematics::LinearMap map(type, s.sf.frame_positions, s.points.points, kinematics::MapOrder::POINT);
  const Eigen::SparseMatrix<double> M = energy::mass_matrix(map, s.points.masses, lumping);
  const Eigen::Vector3d v(0.3, -1.2, 0.7);
  const Eigen::VectorXd tau = translation(type, map.frame_count(), v);
  // Kinetic energy of a translation: ½ m |v|²; the momentum (sum of the translation rows of M τ) is m v.
  // Both are sums of ~1e3 positive terms: relative 1e-12.
  EXPECT_NEAR(tau.dot(M * tau), expected_mass * v.squaredNorm(), 1e-12 * expected_mass * v.squaredNorm());
  const Eigen::VectorXd Mtau = M * tau;
  const int n = kinematics::dof_count(type);
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
  for (std::int32_t i = 0; i < map.frame_count(); ++i)
    momentum += Mtau.segment<3>(i * n);
  EXPECT_LT((momentum - expected_mass * v).norm(), 1e-12 * expected_mass * v.norm());

  const Eigen::MatrixXd Md(M);
  EXPECT_LT(testing::relative_error(Md, Md.transpose()), 1e-14);
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Md).eigenvalues();
  EXPECT_GE(eig.minCoeff(), -1e-13 * eig.maxCoeff());

  if (lumping == energy::MassLumping::CONSISTENT) {
    // ½ q̇ᵀ M q̇ = ½ Σ_p m_p |J_x(p) q̇|² for any q̇ (the definition, through the independent map.points()).
    std::mt19937_64 rng(9);
    std::normal_distribution<double> nd(0.0, 1.0);
    Eigen::VectorXd qdot(map.dof_count());
    for (Eigen::Index i = 0; i < qdot.size(); ++i)
      qdot[i] = nd(rng);
    const std::vector<Eigen::Vector3d> xdot = map.points(qdot);
    double kinetic = 0.0;
    for (std::size_t p = 0; p < xdot.size(); ++p)
      kinetic += s.points.masses[p] * xdot[p].squaredNorm();
    EXPECT_NEAR(qdot.dot(M * qdot), kinetic, 1e-12 * kinetic);
    // Entry by entry: M = J_xᵀ diag(m ⊗ 1₃) J_x from the map's sparse Jacobian (independent of the Kronecker
    // assembly), with every pair of frames sharing a point in the pattern.
    Eigen::VectorXd m3(3 * static_cast<Eigen::Index>(s.points.masses.size()));
    for (std::size_t p = 0; p < s.points.masses.size(); ++p)
      m3.segment<3>(3 * static_cast<Eigen::Index>(p)).setConstant(s.points.masses[p]);
    const Eigen::SparseMatrix<double> J = map.point_matrix();
    const Eigen::MatrixXd expected = Eigen::MatrixXd(J.transpose() * m3.asDiagonal() * J);
    EXPECT_LT((Md - expected).cwiseAbs().maxCoeff(), 1e-13 * expected.cwiseAbs().maxCoeff());
  } else {
    // Block-diagonal: no coupling between frames.
    for (Eigen::Index c = 0; c < M.outerSize(); ++c)
      for (Eigen::SparseMatrix<double>::InnerIterator it(M, c); it; ++it)
        EXPECT_EQ(it.row() / n, c / n);
  }
}

INSTANTIATE_TEST_SUITE_P(Energy, EnergyMassMatrix,
                         ::testing::Combine(::testing::Values(FrameType::AFFINE, FrameType::QUADRATIC),
                                            ::testing::Values(energy::MassLumping::CONSISTENT,
                                                              energy::MassLumping::BLOCK)));

} // namespace
} // namespace framesim

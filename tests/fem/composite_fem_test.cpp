// The composite coarse FEM's bricks: with one voxel per brick they are the FEM; integrated against the bricks'
// field they are the Gauss-point Hessian of the fine material, and on homogeneous material the FEM of the coarser
// grid; condensed they are softer but keep the rigid motions; loads and held regions follow the fine voxels.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "framesim/core/error.hpp"
#include "framesim/energy/elastic_energy.hpp"
#include "framesim/fem/composite_mesh.hpp"
#include "framesim/fem/composite_stiffness.hpp"
#include "framesim/fem/fem_discretization.hpp"
#include "framesim/fem/hex_mesh.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "support/random_material.hpp"

namespace framesim::fem {
namespace {

material::MaterialImage box(const Eigen::Vector3i& dims, double h, unsigned seed = 0) {
  return testing::box_material(dims, h, seed);
}

Eigen::MatrixXd dense(const Eigen::SparseMatrix<double>& K) {
  return Eigen::MatrixXd(K);
}

/// The Hessian of the linear law over `samples` on the carriers `nodes`, at rest.
Eigen::MatrixXd gauss_point_hessian(std::span<const Eigen::Vector3d> nodes, const quadrature::Samples& samples) {
  energy::ElasticEnergyOptions options;
  options.law = constitutive::LawKind::LINEAR;
  options.moment_integration = false;
  const energy::ElasticEnergy energy(kinematics::FrameType::NODE, nodes, samples.samples, options);
  return dense(energy.hessian(kinematics::rest_dofs(kinematics::FrameType::NODE, nodes)));
}

double relative_difference(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).norm() / b.norm();
}

TEST(CompositeFem, WithOneVoxelPerBrickBothKindsAreTheFem) {
  const material::MaterialImage m = box({3, 2, 2}, 0.05, 11);
  const CompositeMesh mesh = build_composite_mesh(m, 1, Eigen::Vector3i::Zero());
  const HexMesh fem = build_hex_mesh(m, 1);
  ASSERT_EQ(mesh.coarse.nodes, fem.nodes) << "one brick per voxel: the FEM's mesh, node for node";
  const Eigen::MatrixXd reference = gauss_point_hessian(fem.nodes, gauss_samples(fem, m, 3));
  for (const CompositeStiffness kind : {CompositeStiffness::INTEGRATED, CompositeStiffness::CONDENSED})
    EXPECT_LT(relative_difference(dense(composite_stiffness(mesh, m, kind)), reference), 1e-12);
}

TEST(CompositeFem, IntegratedBricksAreTheGaussPointHessianOfTheFineMaterial) {
  // A brick's serendipity field restricted to a fine voxel lies in the voxel's own serendipity space, so the fine
  // 20-node hexahedra integrate it exactly, as do 3×3×3 Gauss points per voxel.
  const material::MaterialImage m = box({5, 4, 3}, 0.02, 5);
  const CompositeMesh mesh = build_composite_mesh(m, 3, Eigen::Vector3i(1, 0, 2));
  const Eigen::MatrixXd integrated = dense(composite_stiffness(mesh, m, CompositeStiffness::INTEGRATED));
  const Eigen::MatrixXd reference = gauss_point_hessian(mesh.coarse.nodes, composite_gauss_samples(mesh, m, 3));
  EXPECT_LT(relative_difference(integrated, reference), 1e-12);
  // Two points per voxel axis do not integrate the quartic ∇N_a·∇N_b exactly, but nearly.
  const Eigen::MatrixXd two = gauss_point_hessian(mesh.coarse.nodes, composite_gauss_samples(mesh, m, 2));
  EXPECT_LT(relative_difference(two, reference), 1e-2);
  EXPECT_GT(relative_difference(two, reference), 1e-12);
}

TEST(CompositeFem, OnHomogeneousMaterialIntegratedBricksAreTheCoarseGridsFem) {
  const double h = 0.03;
  const int c = 2;
  const material::MaterialImage fine = box({4, 2, 6}, h);
  material::MaterialImage coarse = box({2, 1, 3}, c * h);
  coarse.grid.origin = fine.grid.origin;
  const CompositeMesh mesh = build_composite_mesh(fine, c, Eigen::Vector3i::Zero());
  const HexMesh fem = build_hex_mesh(coarse, 1);
  ASSERT_EQ(mesh.coarse.nodes.size(), fem.nodes.size());
  for (std::size_t n = 0; n < fem.nodes.size(); ++n)
    ASSERT_LT((mesh.coarse.nodes[n] - fem.nodes[n]).norm(), 1e-12);
  const Eigen::MatrixXd reference = gauss_point_hessian(fem.nodes, gauss_samples(fem, coarse, 3));
  EXPECT_LT(relative_difference(dense(composite_stiffness(mesh, fine, CompositeStiffness::INTEGRATED)), reference),
            1e-12);
  // Condensation relaxes the bricks' interiors: softer than the coarse FEM even here.
  EXPECT_GT(relative_difference(dense(composite_stiffness(mesh, fine, CompositeStiffness::CONDENSED)), reference),
            1e-3);
}

TEST(CompositeFem, CondensedBricksAreSymmetricSofterAndKeepTheRigidMotions) {
  const material::MaterialImage m = box({6, 5, 4}, 0.02, 3);
  const CompositeMesh mesh = build_composite_mesh(m, 3, Eigen::Vector3i(0, 2, 1));
  const Eigen::MatrixXd integrated = dense(composite_stiffness(mesh, m, CompositeStiffness::INTEGRATED));
  const Eigen::MatrixXd condensed = dense(composite_stiffness(mesh, m, CompositeStiffness::CONDENSED));
  const double scale = integrated.norm();
  EXPECT_LT((condensed - condensed.transpose()).norm(), 1e-14 * scale);
  // Least energy given the faces: K_int − K_cond is PSD, and K_cond itself PSD.
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> difference(integrated - condensed);
  EXPECT_GT(difference.eigenvalues().minCoeff(), -1e-10 * scale);
  EXPECT_GT(difference.eigenvalues().maxCoeff(), 1e-3 * scale) << "condensation must relax something";
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> spectrum(condensed);
  EXPECT_GT(spectrum.eigenvalues().minCoeff(), -1e-10 * scale);
  // Translations and infinitesimal rotations of the node positions cost nothing; exactly six zero modes.
  const auto n = static_cast<Eigen::Index>(mesh.coarse.nodes.size());
  Eigen::MatrixXd rigid = Eigen::MatrixXd::Zero(3 * n, 6);
  for (Eigen::Index a = 0; a < n; ++a) {
    const Eigen::Vector3d x = mesh.coarse.nodes[static_cast<std::size_t>(a)];
    rigid.block<3, 3>(3 * a, 0).setIdentity();
    for (int r = 0; r < 3; ++r)
      rigid.block<3, 1>(3 * a, 3 + r) = Eigen::Vector3d::Unit(r).cross(x);
  }
  EXPECT_LT((condensed * rigid).norm(), 1e-9 * scale * rigid.norm());
  EXPECT_GT(spectrum.eigenvalues()[6], 1e-8 * spectrum.eigenvalues().maxCoeff()) << "a seventh zero mode";
}

TEST(CompositeFem, PointsMassAndFacesFollowTheFineVoxels) {
  const material::MaterialImage m = box({5, 4, 3}, 0.02, 9);
  const CompositeMesh mesh = build_composite_mesh(m, 2, Eigen::Vector3i(1, 1, 0));
  double mass = 0.0;
  for (std::size_t v = 0; v < m.inside.size(); ++v)
    mass += m.inside[v] != 0 ? m.density[v] * m.grid.voxel_volume() : 0.0;
  for (int n = 1; n <= 3; ++n) {
    const quadrature::Samples samples = composite_gauss_samples(mesh, m, n);
    EXPECT_EQ(samples.size(), static_cast<std::size_t>(n * n * n * m.inside_count()));
    const energy::MassPoints points = composite_mass_points(samples);
    EXPECT_NEAR(points.total_mass(), mass, 1e-12 * mass);
  }
  // The bricks interpolate: their influences at any fine point sum to 1 and reproduce the point.
  const quadrature::Samples samples = composite_gauss_samples(mesh, m, 2);
  for (const quadrature::Sample& s : samples.samples) {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    double w = 0.0;
    for (const shape_functions::Influence& f : s.influences) {
      x += f.weight * mesh.coarse.nodes[static_cast<std::size_t>(f.frame)];
      w += f.weight;
    }
    ASSERT_NEAR(w, 1.0, 1e-12);
    ASSERT_LT((x - s.position).norm(), 1e-12);
  }
  // The +x boundary faces: the fine faces' areas, not the bricks'.
  const Eigen::AlignedBox3d everywhere(Eigen::Vector3d::Constant(-10.0), Eigen::Vector3d::Constant(10.0));
  const FacePoints face = composite_face_points(mesh, m, 0, 1, everywhere, 2);
  double area = 0.0;
  for (double a : face.areas)
    area += a;
  EXPECT_NEAR(area, 4 * 3 * 0.02 * 0.02, 1e-15) << "the +x face, the outside corner voxel's neighbour included";
}

TEST(CompositeFem, ARegionHoldsTheBrickNodesInItsVoxelsExtent) {
  const material::MaterialImage m = box({6, 3, 3}, 0.05);
  const Eigen::Vector3d lo = m.grid.origin;
  // The first voxel layer: with offset 1 a brick boundary lies on its far face, whose 8 brick nodes (4 corners,
  // 4 mid-edge nodes; the face centre is not a node) it holds, and nothing else.
  const Eigen::AlignedBox3d layer(lo, lo + Eigen::Vector3d(0.05, 0.15, 0.15));
  const CompositeMesh aligned = build_composite_mesh(m, 3, Eigen::Vector3i(1, 0, 0));
  const std::vector<std::int32_t> held = composite_nodes_in(aligned, m, layer);
  EXPECT_EQ(held.size(), 8U);
  for (std::int32_t n : held)
    EXPECT_NEAR(aligned.coarse.nodes[static_cast<std::size_t>(n)].x(), lo.x() + 0.05, 1e-12);
  // With one voxel per brick: the nodes of the layer's voxels, as the FEM holds them.
  const CompositeMesh fine = build_composite_mesh(m, 1, Eigen::Vector3i::Zero());
  EXPECT_EQ(composite_nodes_in(fine, m, layer), nodes_of_voxels_in(build_hex_mesh(m, 1), layer));
  // A layer strictly inside a brick of 5 voxels (its nodes at x = 0, 0.125, 0.25 m) holds nothing.
  const Eigen::AlignedBox3d middle(lo + Eigen::Vector3d(0.05, 0, 0), lo + Eigen::Vector3d(0.1, 0.15, 0.15));
  EXPECT_TRUE(composite_nodes_in(build_composite_mesh(m, 5, Eigen::Vector3i::Zero()), m, middle).empty());
}

TEST(CompositeFem, BadCoarseningsAndOffsetsAreInputErrors) {
  const material::MaterialImage m = box({2, 2, 2}, 0.05);
  EXPECT_THROW((void)build_composite_mesh(m, 0, Eigen::Vector3i::Zero()), InputError);
  EXPECT_THROW((void)build_composite_mesh(m, 65, Eigen::Vector3i::Zero()), InputError);
  EXPECT_THROW((void)build_composite_mesh(m, 2, Eigen::Vector3i(0, 2, 0)), InputError);
  EXPECT_THROW((void)build_composite_mesh(m, 2, Eigen::Vector3i(-1, 0, 0)), InputError);
  material::MaterialImage empty = material::MaterialImage::empty(m.grid);
  EXPECT_THROW((void)build_composite_mesh(empty, 2, Eigen::Vector3i::Zero()), InputError);
}

} // namespace
} // namespace framesim::fem

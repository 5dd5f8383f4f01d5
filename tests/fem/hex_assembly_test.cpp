// Element-by-element assembly of the FEM's stiffness: the same matrix as the Hessian of the linear law over the
// Gauss points, its lower triangle on request, every stored entry a pair of nodes that share an element.
#include <gtest/gtest.h>

#include <set>
#include <utility>

#include "framesim/energy/elastic_energy.hpp"
#include "framesim/fem/fem_discretization.hpp"
#include "framesim/fem/hex_assembly.hpp"
#include "framesim/fem/hex_mesh.hpp"
#include "framesim/kinematics/linear_map.hpp"
#include "support/random_material.hpp"

namespace framesim::fem {
namespace {

Eigen::MatrixXd gauss_point_hessian(const HexMesh& mesh, const material::MaterialImage& m, int gauss_points) {
  energy::ElasticEnergyOptions options;
  options.law = constitutive::LawKind::LINEAR;
  options.moment_integration = false;
  const quadrature::Samples samples = gauss_samples(mesh, m, gauss_points);
  const energy::ElasticEnergy energy(kinematics::FrameType::NODE, mesh.nodes, samples.samples, options);
  return Eigen::MatrixXd(energy.hessian(kinematics::rest_dofs(kinematics::FrameType::NODE, mesh.nodes)));
}

TEST(HexAssembly, LinearStiffnessIsTheGaussPointHessian) {
  const material::MaterialImage m = testing::box_material({3, 2, 2}, 0.1, 7);
  for (const int subdivision : {1, 2})
    for (const int n : {2, 3}) {
      const HexMesh mesh = build_hex_mesh(m, subdivision);
      const Eigen::MatrixXd K(linear_stiffness(mesh, m, n, Triangles::BOTH));
      const Eigen::MatrixXd reference = gauss_point_hessian(mesh, m, n);
      EXPECT_LT((K - reference).norm(), 1e-12 * reference.norm())
          << "subdivision " << subdivision << ", " << n << " Gauss points";
    }
}

TEST(HexAssembly, LowerTriangleIsTheLowerPartOfTheWholeMatrix) {
  const material::MaterialImage m = testing::box_material({2, 3, 2}, 0.05, 3);
  const HexMesh mesh = build_hex_mesh(m, 1);
  const Eigen::SparseMatrix<double> both = linear_stiffness(mesh, m, 3, Triangles::BOTH);
  const Eigen::SparseMatrix<double> lower = linear_stiffness(mesh, m, 3, Triangles::LOWER);
  ASSERT_TRUE(lower.isCompressed());
  Eigen::SparseMatrix<double> expected = both.triangularView<Eigen::Lower>();
  expected.makeCompressed();
  ASSERT_EQ(lower.nonZeros(), expected.nonZeros());
  for (Eigen::Index c = 0; c < lower.outerSize(); ++c) {
    Eigen::SparseMatrix<double>::InnerIterator a(lower, c);
    Eigen::SparseMatrix<double>::InnerIterator b(expected, c);
    for (; a && b; ++a, ++b) {
      EXPECT_EQ(a.row(), b.row());
      EXPECT_EQ(a.value(), b.value()); // the same sums in the same order
    }
    EXPECT_FALSE(a || b) << "column " << c;
  }
}

TEST(HexAssembly, EveryStoredEntryCouplesTwoNodesOfOneElement) {
  const material::MaterialImage m = testing::box_material({3, 2, 1}, 0.1, 5); // one outside voxel
  const HexMesh mesh = build_hex_mesh(m, 1);
  std::set<std::pair<std::int32_t, std::int32_t>> shared;
  for (const auto& e : mesh.elements)
    for (const std::int32_t a : e)
      for (const std::int32_t b : e)
        shared.emplace(a, b);
  int count = 0;
  const Eigen::SparseMatrix<double> K = assemble_elements(
      mesh, [](std::int32_t, ElementMatrix& Ke) { Ke.setOnes(); }, Triangles::BOTH);
  for (Eigen::Index c = 0; c < K.outerSize(); ++c)
    for (Eigen::SparseMatrix<double>::InnerIterator it(K, c); it; ++it) {
      EXPECT_TRUE(shared.count({static_cast<std::int32_t>(it.row() / 3), static_cast<std::int32_t>(c / 3)}) == 1);
      EXPECT_GE(it.value(), 1.0); // every stored entry received at least one element's block
      ++count;
    }
  EXPECT_EQ(count, 9 * static_cast<int>(shared.size()));
}

} // namespace
} // namespace framesim::fem

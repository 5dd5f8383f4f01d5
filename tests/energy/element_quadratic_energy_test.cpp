// The element-by-element quadratic energy of the linear FEMs: the same energy as the assembled quadratic form,
// its gradient the derivative of its value, its Hessian the assembled matrix, and translations of stiff elements
// exactly free of energy and force.
#include <gtest/gtest.h>

#include <random>

#include "framesim/energy/element_quadratic_energy.hpp"
#include "framesim/energy/quadratic_energy.hpp"
#include "framesim/fem/hex_assembly.hpp"
#include "framesim/fem/hex_mesh.hpp"
#include "support/finite_difference.hpp"
#include "support/random_material.hpp"

namespace framesim::energy {
namespace {

struct Case {
  fem::HexMesh mesh;
  QuadraticElements elements;
  Eigen::SparseMatrix<double> K;
};

Case fem_case(unsigned seed) {
  const material::MaterialImage m = testing::box_material({3, 2, 2}, 0.1, seed);
  Case c;
  c.mesh = fem::build_hex_mesh(m, 1);
  c.K = fem::linear_stiffness(c.mesh, m, 3, fem::Triangles::BOTH);
  c.elements.nodes_per_element = fem::HEX20_NODES;
  for (std::size_t e = 0; e < c.mesh.elements.size(); ++e) {
    c.elements.nodes.insert(c.elements.nodes.end(), c.mesh.elements[e].begin(), c.mesh.elements[e].end());
    const auto v = static_cast<std::size_t>(c.mesh.element_voxel[e]);
    c.elements.references.emplace_back(fem::hex20_unit_stiffness(c.mesh.element_size, m.poisson_ratio[v]));
    c.elements.reference.push_back(static_cast<std::int32_t>(e));
    c.elements.scale.push_back(m.youngs_modulus[v]);
  }
  return c;
}

Eigen::VectorXd random_vector(Eigen::Index n, unsigned seed, double scale) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd x(n);
  for (Eigen::Index i = 0; i < n; ++i)
    x[i] = u(rng);
  return x;
}

TEST(ElementQuadraticEnergy, IsTheAssembledQuadraticFormWithItsDerivatives) {
  Case c = fem_case(4);
  const Eigen::VectorXd centre = random_vector(c.K.rows(), 1, 1.0);
  const Eigen::VectorXd q = centre + random_vector(c.K.rows(), 2, 1e-3);
  QuadraticEnergy assembled(c.K);
  assembled.set_centre(centre);
  ElementQuadraticEnergy elements(c.elements, c.K);
  elements.set_centre(centre);
  EXPECT_NEAR(elements.value(q), assembled.value(q), 1e-11 * assembled.value(q));
  const Eigen::VectorXd g = elements.gradient(q);
  EXPECT_LT((g - assembled.gradient(q)).norm(), 1e-10 * g.norm());
  const Eigen::VectorXd fd =
      testing::finite_difference_gradient([&](const Eigen::VectorXd& x) { return elements.value(x); }, q, 1e-7);
  EXPECT_LT((fd - g).norm(), 1e-5 * g.norm());
  EXPECT_EQ((elements.hessian(q) - c.K).norm(), 0.0);
  Eigen::VectorXd added = Eigen::VectorXd::Zero(q.size());
  elements.add_gradient(q, 2.0, added);
  EXPECT_LT((added - 2.0 * g).norm(), 1e-14 * g.norm());
  // Every element's forces balance: the gradient sums to zero per component.
  for (int i = 0; i < 3; ++i) {
    double sum = 0.0, size = 0.0;
    for (Eigen::Index n = 0; n < g.size() / 3; ++n)
      sum += g[3 * n + i], size += std::abs(g[3 * n + i]);
    EXPECT_LT(std::abs(sum), 1e-13 * size);
  }
}

TEST(ElementQuadraticEnergy, TranslationsOfStiffElementsCostNothingExactly) {
  Case c = fem_case(9);
  for (double& s : c.elements.scale)
    s *= 1e6; // up to 1e13 Pa
  c.K *= 1e6;
  ElementQuadraticEnergy elements(c.elements, c.K);
  QuadraticEnergy assembled(c.K);
  Eigen::VectorXd q(c.K.rows());
  for (Eigen::Index n = 0; n < q.size() / 3; ++n)
    q.segment<3>(3 * n) = Eigen::Vector3d(0.37, -1.1, 2.3e-3);
  EXPECT_EQ(elements.value(q), 0.0);
  EXPECT_EQ(elements.gradient(q).norm(), 0.0);
  // The assembled form sums stiff entries against the translation and keeps their round-off.
  EXPECT_GT(assembled.gradient(q).norm(), 0.0);
}

TEST(ElementQuadraticEnergy, BadElementsAreRejected) {
  Case c = fem_case(2);
  QuadraticElements wrong = c.elements;
  wrong.reference.back() = 99;
  EXPECT_ANY_THROW(ElementQuadraticEnergy(wrong, c.K));
  wrong = c.elements;
  wrong.nodes.pop_back();
  EXPECT_ANY_THROW(ElementQuadraticEnergy(wrong, c.K));
}

} // namespace
} // namespace framesim::energy

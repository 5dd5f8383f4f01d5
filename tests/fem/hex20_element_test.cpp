// The 20-node serendipity brick: node order, interpolation, partition of unity, completeness, derivatives.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "framesim/fem/hex20_element.hpp"
#include "support/finite_difference.hpp"

namespace framesim {
namespace {

using fem::HEX20_NODES;

std::vector<Eigen::Vector3d> random_natural_points(std::uint64_t seed, int count) {
  std::mt19937_64 rng(seed);
  // Slightly beyond the cube too: the polynomials' identities hold everywhere.
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < count; ++i)
    out.emplace_back(u(rng), u(rng), u(rng));
  return out;
}

TEST(Hex20, NodeOrderIsC3D20) {
  const auto& nodes = fem::hex20_node_coordinates();
  const Eigen::Vector3d corners[8] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                      {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  for (int a = 0; a < 8; ++a)
    EXPECT_EQ(nodes[static_cast<std::size_t>(a)], corners[a]) << "corner " << a;
  const int edges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                            {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  for (int m = 0; m < 12; ++m)
    EXPECT_EQ(nodes[static_cast<std::size_t>(8 + m)], 0.5 * (corners[edges[m][0]] + corners[edges[m][1]]))
        << "mid-edge node " << 8 + m;
}

TEST(Hex20, KroneckerDeltaAtNodes) {
  const auto& nodes = fem::hex20_node_coordinates();
  for (int b = 0; b < HEX20_NODES; ++b) {
    const Eigen::Matrix<double, HEX20_NODES, 1> n = fem::hex20_shape_functions(nodes[static_cast<std::size_t>(b)]);
    for (int a = 0; a < HEX20_NODES; ++a)
      EXPECT_NEAR(n[a], a == b ? 1.0 : 0.0, 1e-15) << "N_" << a << " at node " << b;
  }
}

TEST(Hex20, PartitionOfUnity) {
  const std::uint64_t seed = 20;
  SCOPED_TRACE(::testing::Message() << "seed " << seed);
  for (const Eigen::Vector3d& xi : random_natural_points(seed, 50)) {
    EXPECT_NEAR(fem::hex20_shape_functions(xi).sum(), 1.0, 1e-14);
    const Eigen::Vector3d column_sums = fem::hex20_shape_gradients(xi).colwise().sum().transpose();
    EXPECT_LT(column_sums.cwiseAbs().maxCoeff(), 1e-14);
  }
}

// The 20 monomials ξ^i η^j ζ^k spanning the serendipity space: superlinear degree <= 2, the degree counted
// without the variables that enter linearly (Arnold & Awanou 2011).
struct Monomial {
  int i, j, k;
};
const std::vector<Monomial> SERENDIPITY = {
    {0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {2, 0, 0}, {0, 2, 0}, {0, 0, 2}, {1, 1, 0}, {0, 1, 1}, {1, 0, 1},
    {1, 1, 1}, {2, 1, 0}, {2, 0, 1}, {1, 2, 0}, {0, 2, 1}, {1, 0, 2}, {0, 1, 2}, {2, 1, 1}, {1, 2, 1}, {1, 1, 2},
};

double monomial(const Monomial& m, const Eigen::Vector3d& xi) {
  return std::pow(xi.x(), m.i) * std::pow(xi.y(), m.j) * std::pow(xi.z(), m.k);
}

double interpolant(const Monomial& m, const Eigen::Vector3d& xi) {
  const auto& nodes = fem::hex20_node_coordinates();
  const Eigen::Matrix<double, HEX20_NODES, 1> n = fem::hex20_shape_functions(xi);
  double sum = 0.0;
  for (int a = 0; a < HEX20_NODES; ++a)
    sum += n[a] * monomial(m, nodes[static_cast<std::size_t>(a)]);
  return sum;
}

TEST(Hex20, ReproducesTheSerendipitySpace) {
  const std::uint64_t seed = 21;
  SCOPED_TRACE(::testing::Message() << "seed " << seed);
  for (const Eigen::Vector3d& xi : random_natural_points(seed, 20))
    for (const Monomial& m : SERENDIPITY)
      EXPECT_NEAR(interpolant(m, xi), monomial(m, xi), 1e-13) << "ξ^" << m.i << " η^" << m.j << " ζ^" << m.k;
}

TEST(Hex20, DoesNotReproduceMonomialsOutsideTheSpace) {
  // ξ³, ξ²η² and ξηζ³-like terms are not in the 20-dimensional space: interpolation differs somewhere.
  const Eigen::Vector3d xi(0.3, -0.4, 0.7);
  for (const Monomial& m : std::vector<Monomial>{{3, 0, 0}, {2, 2, 0}, {0, 2, 2}, {2, 2, 2}})
    EXPECT_GT(std::abs(interpolant(m, xi) - monomial(m, xi)), 1e-3) << "ξ^" << m.i << " η^" << m.j << " ζ^" << m.k;
}

TEST(Hex20, GradientsMatchFiniteDifferences) {
  const std::uint64_t seed = 22;
  SCOPED_TRACE(::testing::Message() << "seed " << seed);
  const std::function<Eigen::VectorXd(const Eigen::VectorXd&)> n = [](const Eigen::VectorXd& x) {
    return Eigen::VectorXd(fem::hex20_shape_functions(Eigen::Vector3d(x)));
  };
  for (const Eigen::Vector3d& xi : random_natural_points(seed, 20)) {
    const Eigen::MatrixXd numeric = testing::finite_difference_jacobian(n, Eigen::VectorXd(xi));
    const Eigen::MatrixXd analytic = fem::hex20_shape_gradients(xi);
    // Cubic polynomials of O(1) coefficients: h = 1e-6 leaves truncation ~1e-12 and round-off ~1e-10.
    EXPECT_LT(testing::relative_error(analytic, numeric), 1e-7);
  }
}

} // namespace
} // namespace framesim

#include "framesim/fem/hex20_element.hpp"

#include "framesim/fem/gauss_rule.hpp"

namespace framesim::fem {

const std::array<Eigen::Vector3d, HEX20_NODES>& hex20_node_coordinates() {
  static const std::array<Eigen::Vector3d, HEX20_NODES> nodes = {
      Eigen::Vector3d(-1, -1, -1), Eigen::Vector3d(1, -1, -1), Eigen::Vector3d(1, 1, -1), Eigen::Vector3d(-1, 1, -1),
      Eigen::Vector3d(-1, -1, 1),  Eigen::Vector3d(1, -1, 1),  Eigen::Vector3d(1, 1, 1),  Eigen::Vector3d(-1, 1, 1),
      Eigen::Vector3d(0, -1, -1),  Eigen::Vector3d(1, 0, -1),  Eigen::Vector3d(0, 1, -1), Eigen::Vector3d(-1, 0, -1),
      Eigen::Vector3d(0, -1, 1),   Eigen::Vector3d(1, 0, 1),   Eigen::Vector3d(0, 1, 1),  Eigen::Vector3d(-1, 0, 1),
      Eigen::Vector3d(-1, -1, 0),  Eigen::Vector3d(1, -1, 0),  Eigen::Vector3d(1, 1, 0),  Eigen::Vector3d(-1, 1, 0),
  };
  return nodes;
}

namespace {

// The axis along which a mid-edge node has natural coordinate 0; -1 for a corner.
int zero_axis(const Eigen::Vector3d& node) {
  for (int j = 0; j < 3; ++j)
    if (node[j] == 0.0)
      return j;
  return -1;
}

} // namespace

Eigen::Matrix<double, HEX20_NODES, 1> hex20_shape_functions(const Eigen::Vector3d& xi) {
  const auto& nodes = hex20_node_coordinates();
  Eigen::Matrix<double, HEX20_NODES, 1> n;
  for (int a = 0; a < HEX20_NODES; ++a) {
    const Eigen::Vector3d& c = nodes[static_cast<std::size_t>(a)];
    const int k = zero_axis(c);
    if (k < 0) {
      const Eigen::Array3d s = 1.0 + xi.array() * c.array();
      n[a] = 0.125 * s.prod() * (xi.dot(c) - 2.0);
    } else {
      double value = 0.25 * (1.0 - xi[k] * xi[k]);
      for (int j = 0; j < 3; ++j)
        if (j != k)
          value *= 1.0 + xi[j] * c[j];
      n[a] = value;
    }
  }
  return n;
}

Eigen::Matrix<double, HEX20_NODES, 3> hex20_shape_gradients(const Eigen::Vector3d& xi) {
  const auto& nodes = hex20_node_coordinates();
  Eigen::Matrix<double, HEX20_NODES, 3> dn;
  for (int a = 0; a < HEX20_NODES; ++a) {
    const Eigen::Vector3d& c = nodes[static_cast<std::size_t>(a)];
    const Eigen::Array3d s = 1.0 + xi.array() * c.array();
    const int k = zero_axis(c);
    if (k < 0) {
      // ∂/∂ξ_j of ⅛ Π s · (ξ·c − 2) = ⅛ c_j Π_{i≠j} s_i · (ξ·c − 2 + s_j).
      const double g = xi.dot(c) - 2.0;
      for (int j = 0; j < 3; ++j) {
        const int j1 = (j + 1) % 3;
        const int j2 = (j + 2) % 3;
        dn(a, j) = 0.125 * c[j] * s[j1] * s[j2] * (g + s[j]);
      }
    } else {
      const int k1 = (k + 1) % 3;
      const int k2 = (k + 2) % 3;
      const double bubble = 1.0 - xi[k] * xi[k];
      dn(a, k) = -0.5 * xi[k] * s[k1] * s[k2];
      dn(a, k1) = 0.25 * bubble * c[k1] * s[k2];
      dn(a, k2) = 0.25 * bubble * s[k1] * c[k2];
    }
  }
  return dn;
}

Eigen::Matrix<double, 3 * HEX20_NODES, 3 * HEX20_NODES> hex20_unit_stiffness(const Eigen::Vector3d& size, double nu,
                                                                             int gauss_points) {
  const double lambda = nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
  const double mu = 1.0 / (2.0 * (1.0 + nu));
  const HexGaussRule rule = hex_gauss_rule(gauss_points);
  const double det = size.prod() / 8.0;
  const Eigen::Vector3d scale = 2.0 * size.cwiseInverse(); // ∂ξ/∂x
  Eigen::Matrix<double, 3 * HEX20_NODES, 3 * HEX20_NODES> K;
  K.setZero();
  for (std::size_t g = 0; g < rule.points.size(); ++g) {
    const Eigen::Matrix<double, HEX20_NODES, 3> grad = hex20_shape_gradients(rule.points[g]) * scale.asDiagonal();
    const double w = rule.weights[g] * det;
    for (int a = 0; a < HEX20_NODES; ++a)
      for (int b = 0; b < HEX20_NODES; ++b) {
        const Eigen::Vector3d ga = grad.row(a).transpose();
        const Eigen::Vector3d gb = grad.row(b).transpose();
        K.block<3, 3>(3 * a, 3 * b) += w * (lambda * ga * gb.transpose() + mu * gb * ga.transpose() +
                                            mu * ga.dot(gb) * Eigen::Matrix3d::Identity());
      }
  }
  return K;
}

} // namespace framesim::fem

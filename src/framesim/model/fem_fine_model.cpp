// The relaxed stiffness's fine model on the reference FEM's 20-node hexahedra.
#include "framesim/model/fem_fine_model.hpp"

#include <map>
#include <memory>
#include <vector>

#include "framesim/core/error.hpp"
#include "framesim/fem/gauss_rule.hpp"
#include "framesim/fem/hex20_element.hpp"
#include "framesim/fem/hex_mesh.hpp"

namespace framesim::model {
namespace {

using Matrix60d = Eigen::Matrix<double, 3 * fem::HEX20_NODES, 3 * fem::HEX20_NODES>;

/// The HRZ shares of a brick's volume per node: Σ_g w_g N_a², normalised to sum 1.
Eigen::Matrix<double, fem::HEX20_NODES, 1> volume_shares() {
  const fem::HexGaussRule rule = fem::hex_gauss_rule(3);
  Eigen::Matrix<double, fem::HEX20_NODES, 1> m = Eigen::Matrix<double, fem::HEX20_NODES, 1>::Zero();
  for (std::size_t g = 0; g < rule.points.size(); ++g)
    m += rule.weights[g] * fem::hex20_shape_functions(rule.points[g]).cwiseAbs2();
  return m / m.sum();
}

} // namespace

energy::FineModel fem_fine_model(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                                 const material::MaterialImage& material,
                                 const shape_functions::ShapeFunctions& shape_functions, int subdivision) {
  auto mesh = std::make_shared<const fem::HexMesh>(fem::build_hex_mesh(material, subdivision));
  energy::FineModel f;
  f.element = "hex20";
  f.nodes = mesh->nodes;
  const auto fine = static_cast<Eigen::Index>(3 * f.nodes.size());
  std::map<double, Matrix60d> unit;
  const Eigen::Matrix<double, fem::HEX20_NODES, 1> shares = volume_shares();
  const double volume = mesh->element_size.prod();
  f.K.resize(fine, fine);
  f.K.reserve(Eigen::VectorXi::Constant(fine, 3 * 81));
  f.D = Eigen::VectorXd::Zero(fine);
  for (std::int32_t e = 0; e < mesh->element_count(); ++e) {
    const auto v = static_cast<std::size_t>(mesh->element_voxel[static_cast<std::size_t>(e)]);
    const double nu = material.poisson_ratio[v];
    auto it = unit.find(nu);
    if (it == unit.end())
      it = unit.emplace(nu, fem::hex20_unit_stiffness(mesh->element_size, nu)).first;
    const double E = material.youngs_modulus[v];
    const auto& nodes = mesh->elements[static_cast<std::size_t>(e)];
    for (int a = 0; a < fem::HEX20_NODES; ++a) {
      const Eigen::Index na = nodes[static_cast<std::size_t>(a)];
      f.D.segment<3>(3 * na).array() += volume * shares(a);
      for (int b = 0; b < fem::HEX20_NODES; ++b) {
        const Eigen::Index nb = nodes[static_cast<std::size_t>(b)];
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c)
            if (3 * na + r >= 3 * nb + c)
              f.K.coeffRef(3 * na + r, 3 * nb + c) += E * it->second(3 * a + r, 3 * b + c);
      }
    }
  }
  f.K.makeCompressed();
  std::vector<kinematics::PointInfluences> points(f.nodes.size());
  f.region_of.assign(f.nodes.size(), -1);
  for (std::size_t n = 0; n < f.nodes.size(); ++n)
    points[n] = energy::node_influences(material, shape_functions, f.nodes[n], f.region_of[n]);
  f.Phi = energy::frame_basis(type, frame_rest_positions, points);
  f.locate = [mesh](const Eigen::Vector3d& p, std::vector<energy::NodeWeight>& out) {
    const std::optional<fem::ElementPoint> at = fem::locate(*mesh, p);
    if (!at)
      return false;
    const Eigen::Matrix<double, fem::HEX20_NODES, 1> N = fem::hex20_shape_functions(at->xi);
    out.clear();
    const auto& nodes = mesh->elements[static_cast<std::size_t>(at->element)];
    for (int a = 0; a < fem::HEX20_NODES; ++a)
      out.push_back({nodes[static_cast<std::size_t>(a)], N(a)});
    return true;
  };
  return f;
}

} // namespace framesim::model

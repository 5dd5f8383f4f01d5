// The relaxed stiffness's fine model on the reference FEM's 20-node hexahedra.
#include "framesim/model/fem_fine_model.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "framesim/core/error.hpp"
#include "framesim/fem/gauss_rule.hpp"
#include "framesim/fem/hex20_element.hpp"
#include "framesim/fem/hex_assembly.hpp"
#include "framesim/fem/hex_mesh.hpp"

namespace framesim::model {
namespace {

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
                                 const shape_functions::ShapeFunctions& shape_functions, int subdivision,
                                 std::span<const std::int32_t> part_of_voxel) {
  FRAMESIM_CHECK(part_of_voxel.empty() || part_of_voxel.size() == static_cast<std::size_t>(material.grid.voxel_count()),
                 "{} voxel parts for {} voxels", part_of_voxel.size(), material.grid.voxel_count());
  auto mesh = std::make_shared<const fem::HexMesh>(fem::build_hex_mesh(material, subdivision));
  energy::FineModel f;
  f.element = "hex20";
  f.nodes = mesh->nodes;
  const auto fine = static_cast<Eigen::Index>(3 * f.nodes.size());
  std::vector<kinematics::PointInfluences> points(f.nodes.size());
  f.region_of.assign(f.nodes.size(), -1);
  for (std::size_t n = 0; n < f.nodes.size(); ++n)
    points[n] = energy::node_influences(material, shape_functions, f.nodes[n], f.region_of[n]);
  f.Phi = energy::frame_basis(type, frame_rest_positions, points);
  // Elements whose nodes one region frame holds are RigidElements (energy::RigidElement), not in K.
  const double volume = mesh->element_size.prod();
  std::vector<std::uint8_t> rigid(mesh->elements.size(), 0);
  for (std::size_t e = 0; e < mesh->elements.size(); ++e) {
    const std::int32_t holder = energy::holding_frame(f.region_of, mesh->elements[e]);
    if (holder < 0)
      continue;
    rigid[e] = 1;
    const auto v = static_cast<std::size_t>(mesh->element_voxel[e]);
    f.rigid_elements.push_back({holder, volume, material.youngs_modulus[v], material.poisson_ratio[v]});
  }
  f.K = fem::linear_stiffness(*mesh, material, 3, fem::Triangles::LOWER, rigid);
  const Eigen::Matrix<double, fem::HEX20_NODES, 1> shares = volume_shares();
  f.D = Eigen::VectorXd::Zero(fine);
  for (const auto& nodes : mesh->elements)
    for (int a = 0; a < fem::HEX20_NODES; ++a)
      f.D.segment<3>(3 * static_cast<Eigen::Index>(nodes[static_cast<std::size_t>(a)])).array() += volume * shares(a);
  if (!part_of_voxel.empty()) {
    // ∫ ∂N_a/∂x_c dV over a brick, by the 3×3×3 rule (exact: the derivatives have degree <= 2 per axis).
    const fem::HexGaussRule rule = fem::hex_gauss_rule(3);
    Eigen::MatrixX3d gradients = Eigen::MatrixX3d::Zero(fem::HEX20_NODES, 3);
    for (std::size_t g = 0; g < rule.points.size(); ++g)
      gradients += rule.weights[g] * fem::hex20_shape_gradients(rule.points[g]);
    for (int c = 0; c < 3; ++c)
      gradients.col(c) *= (2.0 / mesh->element_size(c)) * (volume / 8.0); // ∂ξ/∂x and det J
    std::map<double, fem::ElementMatrix> unit;
    std::vector<std::int32_t> element_part(mesh->elements.size(), -1);
    for (std::size_t e = 0; e < mesh->elements.size(); ++e)
      if (rigid[e] == 0)
        element_part[e] = part_of_voxel[static_cast<std::size_t>(mesh->element_voxel[e])];
    f.parts = energy::fine_parts(
        f.nodes.size(), element_part,
        [&](std::size_t e, energy::PartElement& out) {
          const auto v = static_cast<std::size_t>(mesh->element_voxel[e]);
          const double nu = material.poisson_ratio[v];
          auto it = unit.find(nu);
          if (it == unit.end())
            it = unit.emplace(nu, fem::hex20_unit_stiffness(mesh->element_size, nu, 3)).first;
          out.nodes = mesh->elements[e];
          out.K = material.youngs_modulus[v] * it->second;
          out.integrated_gradients = gradients;
          out.volume = volume;
        },
        f.node_part);
  }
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

// The fine models' shared pieces (node influences, the frames' basis at the nodes) and the voxels' own fine model.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <memory>

#include "framesim/core/error.hpp"
#include "framesim/energy/fine_model.hpp"
#include "framesim/energy/voxel_hexahedron.hpp"
#include "framesim/kinematics/linear_map.hpp"

namespace framesim::energy {
namespace {

/// Distinct Poisson ratios above this count are not cached: each voxel's element is computed when needed.
constexpr std::size_t MAX_CACHED_RATIOS = 1024;

/// The corner lattice of a voxel grid: node (i, j, k) at origin + (i, j, k)·spacing, x fastest.
std::int64_t lattice_index(const Eigen::Vector3i& dims, const Eigen::Vector3i& n) {
  return std::int64_t{n.x()} + std::int64_t{dims.x()} * (std::int64_t{n.y()} + std::int64_t{dims.y()} * n.z());
}

} // namespace

kinematics::PointInfluences node_influences(const material::MaterialImage& material,
                                            const shape_functions::ShapeFunctions& shape_functions,
                                            const Eigen::Vector3d& p, std::int32_t& region) {
  const geometry::VoxelGrid& grid = material.grid;
  // The voxels whose closed box holds p: per axis the voxel p lies in and, on a voxel boundary (within
  // round-off), its neighbour on the other side.
  const Eigen::Vector3d local = (p - grid.origin).cwiseQuotient(grid.spacing);
  std::array<std::array<int, 2>, 3> range{};
  std::array<int, 3> count{};
  for (int a = 0; a < 3; ++a) {
    const double nearest = std::round(local(a));
    if (std::abs(local(a) - nearest) < 1e-9) {
      range[static_cast<std::size_t>(a)] = {static_cast<int>(nearest) - 1, static_cast<int>(nearest)};
      count[static_cast<std::size_t>(a)] = 2;
    } else {
      range[static_cast<std::size_t>(a)] = {static_cast<int>(std::floor(local(a))), 0};
      count[static_cast<std::size_t>(a)] = 1;
    }
  }
  std::vector<std::int64_t> voxels;
  for (int i = 0; i < count[0]; ++i)
    for (int j = 0; j < count[1]; ++j)
      for (int k = 0; k < count[2]; ++k) {
        const Eigen::Vector3i ijk(range[0][static_cast<std::size_t>(i)], range[1][static_cast<std::size_t>(j)],
                                  range[2][static_cast<std::size_t>(k)]);
        if (grid.contains(ijk) && material.inside[static_cast<std::size_t>(grid.index(ijk))] != 0)
          voxels.push_back(grid.index(ijk));
      }
  FRAMESIM_CHECK(!voxels.empty(), "fine node [{}, {}, {}] touches no inside voxel", p.x(), p.y(), p.z());
  kinematics::PointInfluences out;
  out.rest_position = p;
  region = -1;
  for (const std::int64_t v : voxels)
    if (region < 0)
      region = shape_functions.rigid_owner_of(v);
  if (region >= 0) { // a held node moves with its region
    out.influences.push_back({region, 1.0});
    return out;
  }
  double total = 0.0;
  for (const std::int64_t v : voxels) {
    const double E = material.youngs_modulus[static_cast<std::size_t>(v)];
    total += E;
    for (int s = 0; s < shape_functions.influences; ++s) {
      const std::size_t slot = shape_functions.slot(v, s);
      const std::int32_t frame = shape_functions.frames[slot];
      if (frame < 0)
        break;
      const auto it =
          std::find_if(out.influences.begin(), out.influences.end(), [&](const auto& i) { return i.frame == frame; });
      if (it == out.influences.end())
        out.influences.push_back({frame, E * shape_functions.weights[slot]});
      else
        it->weight += E * shape_functions.weights[slot];
    }
  }
  for (shape_functions::Influence& i : out.influences)
    i.weight /= total;
  return out;
}

Eigen::SparseMatrix<double> frame_basis(kinematics::FrameType type,
                                        std::span<const Eigen::Vector3d> frame_rest_positions,
                                        const std::vector<kinematics::PointInfluences>& nodes) {
  const int dofs = kinematics::dof_count(type);
  const kinematics::LinearMap map(type, frame_rest_positions, nodes, kinematics::MapOrder::POINT);
  std::vector<Eigen::Triplet<double>> triplets;
  for (std::size_t p = 0; p < nodes.size(); ++p)
    for (int s = 0; s < map.influence_count(p); ++s) {
      const kinematics::PointBlock block = map.point_block(p, s);
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < dofs; ++c)
          if (block(r, c) != 0.0)
            triplets.emplace_back(static_cast<Eigen::Index>(3 * p) + r,
                                  static_cast<Eigen::Index>(map.frame(p, s)) * dofs + c, block(r, c));
    }
  Eigen::SparseMatrix<double> Phi(static_cast<Eigen::Index>(3 * nodes.size()),
                                  static_cast<Eigen::Index>(frame_rest_positions.size()) * dofs);
  Phi.setFromTriplets(triplets.begin(), triplets.end());
  return Phi;
}

FineModel voxel_fine_model(kinematics::FrameType type, std::span<const Eigen::Vector3d> frame_rest_positions,
                           const material::MaterialImage& material,
                           const shape_functions::ShapeFunctions& shape_functions, double rigid_stiffening,
                           std::span<const std::int32_t> part_of_voxel) {
  FRAMESIM_CHECK(part_of_voxel.empty() || part_of_voxel.size() == static_cast<std::size_t>(material.grid.voxel_count()),
                 "{} voxel parts for {} voxels", part_of_voxel.size(), material.grid.voxel_count());
  const geometry::VoxelGrid& grid = material.grid;
  const std::int64_t voxels = grid.voxel_count();
  const Eigen::Vector3i lattice = grid.dims + Eigen::Vector3i::Ones();

  // The nodes: corners of inside voxels, numbered in lattice order.
  auto node_of = std::make_shared<std::vector<std::int32_t>>(static_cast<std::size_t>(lattice.prod()), -1);
  double stiffest = 0.0;
  for (std::int64_t v = 0; v < voxels; ++v) {
    if (material.inside[static_cast<std::size_t>(v)] == 0)
      continue;
    if (shape_functions.rigid_owner_of(v) < 0)
      stiffest = std::max(stiffest, material.youngs_modulus[static_cast<std::size_t>(v)]);
    for (int n = 0; n < 8; ++n)
      (*node_of)[static_cast<std::size_t>(lattice_index(lattice, grid.coords(v) + voxel_corner(n)))] = 0;
  }
  if (!(stiffest > 0.0))
    stiffest = std::numeric_limits<double>::infinity();
  FineModel f;
  f.element = "hex8";
  for (std::size_t id = 0; id < node_of->size(); ++id)
    if ((*node_of)[id] == 0) {
      (*node_of)[id] = static_cast<std::int32_t>(f.nodes.size());
      const auto i = static_cast<std::int64_t>(id);
      const Eigen::Vector3d n(static_cast<double>(i % lattice.x()),
                              static_cast<double>((i / lattice.x()) % lattice.y()),
                              static_cast<double>(i / (std::int64_t{lattice.x()} * lattice.y())));
      f.nodes.push_back(grid.origin + n.cwiseProduct(grid.spacing));
    }
  FRAMESIM_CHECK(!f.nodes.empty(), "relaxed stiffness: the object has no inside voxel");
  const auto fine = static_cast<Eigen::Index>(3 * f.nodes.size());

  // The frames' basis at the nodes, and the region frames that hold nodes.
  std::vector<kinematics::PointInfluences> points(f.nodes.size());
  f.region_of.assign(f.nodes.size(), -1);
  for (std::size_t p = 0; p < f.nodes.size(); ++p)
    points[p] = node_influences(material, shape_functions, f.nodes[p], f.region_of[p]);
  f.Phi = frame_basis(type, frame_rest_positions, points);

  // Stiffness (lower triangle) and lumped nodal volumes; a voxel whose corners one region frame holds is a
  // RigidElement instead.
  std::map<double, Matrix24d> unit_elements;
  for (std::int64_t v = 0; v < voxels && unit_elements.size() <= MAX_CACHED_RATIOS; ++v)
    if (material.inside[static_cast<std::size_t>(v)] != 0) {
      const double nu = material.poisson_ratio[static_cast<std::size_t>(v)];
      if (!unit_elements.contains(nu))
        unit_elements.emplace(nu, unit_voxel_stiffness(grid.spacing, nu));
    }
  const bool cached = unit_elements.size() <= MAX_CACHED_RATIOS;
  f.K.resize(fine, fine);
  f.K.reserve(Eigen::VectorXi::Constant(fine, 81));
  f.D = Eigen::VectorXd::Zero(fine);
  const double voxel_volume = grid.spacing.prod();
  struct Element {
    std::int64_t voxel;
    std::array<std::int32_t, 8> corner;
    double stiffening;
  };
  std::vector<Element> elements; // those in K, for the parts
  for (std::int64_t v = 0; v < voxels; ++v) {
    const auto i = static_cast<std::size_t>(v);
    if (material.inside[i] == 0)
      continue;
    const double E = material.youngs_modulus[i];
    const double stiffening =
        shape_functions.rigid_owner_of(v) >= 0 ? std::max(E, rigid_stiffening * std::min(E, stiffest)) / E : 1.0;
    std::array<Eigen::Index, 8> corner;
    for (int n = 0; n < 8; ++n)
      corner[static_cast<std::size_t>(n)] =
          (*node_of)[static_cast<std::size_t>(lattice_index(lattice, grid.coords(v) + voxel_corner(n)))];
    for (int a = 0; a < 8; ++a)
      f.D.segment<3>(3 * corner[static_cast<std::size_t>(a)]).array() += voxel_volume / 8.0;
    if (const std::int32_t holder = holding_frame(f.region_of, corner); holder >= 0) {
      f.rigid_elements.push_back({holder, voxel_volume, stiffening * E, material.poisson_ratio[i]});
      continue;
    }
    const Matrix24d Ke = cached ? Matrix24d(stiffening * E * unit_elements.at(material.poisson_ratio[i]))
                                : Matrix24d(stiffening * voxel_stiffness(grid.spacing, E, material.poisson_ratio[i]));
    if (!part_of_voxel.empty()) {
      Element& element = elements.emplace_back(Element{v, {}, stiffening});
      for (int n = 0; n < 8; ++n)
        element.corner[static_cast<std::size_t>(n)] = static_cast<std::int32_t>(corner[static_cast<std::size_t>(n)]);
    }
    for (int a = 0; a < 8; ++a) {
      for (int b = 0; b < 8; ++b)
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) {
            const Eigen::Index row = 3 * corner[static_cast<std::size_t>(a)] + r;
            const Eigen::Index col = 3 * corner[static_cast<std::size_t>(b)] + c;
            if (row >= col)
              f.K.coeffRef(row, col) += Ke(3 * a + r, 3 * b + c);
          }
    }
  }
  f.K.makeCompressed();

  if (!part_of_voxel.empty()) {
    // ∫ ∂N_a/∂x_c dV over a voxel: the trilinear N_a's derivative is linear in the other coordinates, so its mean
    // is its value at the centre, s_c / (4 h_c) with s_c = ±1 the corner's side (incompatible modes have zero mean
    // gradient).
    Eigen::MatrixX3d gradients(8, 3);
    for (int n = 0; n < 8; ++n)
      for (int c = 0; c < 3; ++c)
        gradients(n, c) = voxel_volume * (2.0 * voxel_corner(n)(c) - 1.0) / (4.0 * grid.spacing(c));
    std::vector<std::int32_t> element_part(elements.size());
    for (std::size_t e = 0; e < elements.size(); ++e)
      element_part[e] = part_of_voxel[static_cast<std::size_t>(elements[e].voxel)];
    f.parts = fine_parts(
        f.nodes.size(), element_part,
        [&](std::size_t e, PartElement& out) {
          const Element& element = elements[e];
          const auto i = static_cast<std::size_t>(element.voxel);
          out.nodes = element.corner;
          out.K = cached
                      ? Eigen::MatrixXd(element.stiffening * material.youngs_modulus[i] *
                                        unit_elements.at(material.poisson_ratio[i]))
                      : Eigen::MatrixXd(element.stiffening * voxel_stiffness(grid.spacing, material.youngs_modulus[i],
                                                                             material.poisson_ratio[i]));
          out.integrated_gradients = gradients;
          out.volume = voxel_volume;
        },
        f.node_part);
  }

  // A point's voxel: the inside voxel it lies in, else (a point on a face, edge or corner of the object, or just
  // off it) the inside voxel among the 27 around it whose centre is nearest, with the point clamped to it.
  f.locate = [grid, inside = material.inside, node_of](const Eigen::Vector3d& point, std::vector<NodeWeight>& out) {
    const Eigen::Vector3i lat = grid.dims + Eigen::Vector3i::Ones();
    const auto is_inside = [&](const Eigen::Vector3i& ijk) {
      return grid.contains(ijk) && inside[static_cast<std::size_t>(grid.index(ijk))] != 0;
    };
    const Eigen::Vector3d local = (point - grid.origin).cwiseQuotient(grid.spacing);
    if (!local.allFinite())
      return false;
    Eigen::Vector3i voxel =
        local.array().floor().cwiseMax(-2.0).cwiseMin(grid.dims.cast<double>().array() + 1.0).cast<int>();
    if (!is_inside(voxel)) {
      double best = std::numeric_limits<double>::infinity();
      const Eigen::Vector3i around = voxel;
      for (int n = 0; n < 27; ++n) {
        const Eigen::Vector3i candidate = around + Eigen::Vector3i(n % 3 - 1, (n / 3) % 3 - 1, n / 9 - 1);
        const double distance = (candidate.cast<double>().array() + 0.5 - local.array()).matrix().squaredNorm();
        if (is_inside(candidate) && distance < best) {
          best = distance;
          voxel = candidate;
        }
      }
      if (!(best < 3.0))
        return false;
    }
    const Eigen::Vector3d t = (local - voxel.cast<double>()).cwiseMax(0.0).cwiseMin(1.0);
    out.clear();
    for (int n = 0; n < 8; ++n) {
      const Eigen::Vector3i c = voxel_corner(n);
      const double w = (c.x() ? t.x() : 1.0 - t.x()) * (c.y() ? t.y() : 1.0 - t.y()) * (c.z() ? t.z() : 1.0 - t.z());
      const std::int32_t id = (*node_of)[static_cast<std::size_t>(lattice_index(lat, voxel + c))];
      FRAMESIM_CHECK(id >= 0, "corner of inside voxel without a node");
      out.push_back({id, w});
    }
    return true;
  };
  return f;
}

} // namespace framesim::energy

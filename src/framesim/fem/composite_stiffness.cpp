#include "framesim/fem/composite_stiffness.hpp"

#include <map>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/fem/hex20_element.hpp"
#include "framesim/fem/hex_assembly.hpp"

namespace framesim::fem {

namespace {

constexpr int BRICK_DOFS = 3 * HEX20_NODES;
using Matrix60d = ElementMatrix;
using BrickBasis = Eigen::Matrix<double, Eigen::Dynamic, BRICK_DOFS>;

/// One brick's fine model: the fine nodes of its inside voxels on the brick's half-voxel lattice (0..2c per axis)
/// and their stiffness.
struct BrickFineModel {
  std::vector<Eigen::Vector3i> lattice; ///< #fine nodes
  std::vector<int> voxels;              ///< #fine nodes: how many of the brick's inside voxels hold the node
  Eigen::SparseMatrix<double> K;        ///< 3·#fine nodes square, both triangles
};

BrickFineModel brick_fine_model(const CompositeMesh& mesh, const material::MaterialImage& material,
                                std::span<const std::int64_t> voxels, const Eigen::Vector3i& first_voxel,
                                const std::map<double, Matrix60d>& unit) {
  const int side = 2 * mesh.coarsening + 1;
  std::vector<std::int32_t> local(static_cast<std::size_t>(side) * side * side, -1);
  const auto& reference = hex20_node_coordinates();
  BrickFineModel out;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(voxels.size() * BRICK_DOFS * BRICK_DOFS);
  std::array<std::int32_t, HEX20_NODES> nodes{};
  for (const std::int64_t v : voxels) {
    const Eigen::Vector3i base = 2 * (mesh.fine.coords(v) - first_voxel);
    for (int a = 0; a < HEX20_NODES; ++a) {
      const Eigen::Vector3i l = base + (reference[static_cast<std::size_t>(a)].array() + 1.0).cast<int>().matrix();
      std::int32_t& slot = local[static_cast<std::size_t>(l.x() + side * (l.y() + side * l.z()))];
      if (slot < 0) {
        slot = static_cast<std::int32_t>(out.lattice.size());
        out.lattice.push_back(l);
        out.voxels.push_back(0);
      }
      ++out.voxels[static_cast<std::size_t>(slot)];
      nodes[static_cast<std::size_t>(a)] = slot;
    }
    const auto u = static_cast<std::size_t>(v);
    const Matrix60d& k = unit.at(material.poisson_ratio[u]);
    const double E = material.youngs_modulus[u];
    for (int a = 0; a < HEX20_NODES; ++a)
      for (int b = 0; b < HEX20_NODES; ++b)
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c)
            triplets.emplace_back(3 * nodes[static_cast<std::size_t>(a)] + r,
                                  3 * nodes[static_cast<std::size_t>(b)] + c, E * k(3 * a + r, 3 * b + c));
  }
  const auto n = static_cast<Eigen::Index>(3 * out.lattice.size());
  out.K.resize(n, n);
  out.K.setFromTriplets(triplets.begin(), triplets.end());
  return out;
}

/// The brick's stiffness from its fine model (see CompositeStiffness).
Matrix60d condense(const BrickFineModel& fine, int coarsening, CompositeStiffness kind, const std::string& cell) {
  const auto nodes = static_cast<Eigen::Index>(fine.lattice.size());
  const int side = 2 * coarsening;
  // T: the brick's shape functions at the fine nodes (natural coordinate l/c − 1 per axis); the rows of the
  // relaxed nodes are zero when condensing. A node relaxes when it lies off the brick's faces and inside the
  // material: all fine voxels around it (8 for a voxel corner, 4 for a voxel mid-edge node) are inside. The
  // material's own free surface follows the brick: relaxing it too would let the brick nodes that a partly filled
  // brick's material does not surround move at no cost (a brick holding one corner voxel has 19 face nodes for
  // its 60 DOFs), i.e. spurious zero-energy modes.
  BrickBasis T = BrickBasis::Zero(3 * nodes, BRICK_DOFS);
  std::vector<Eigen::Index> interior;
  for (Eigen::Index i = 0; i < nodes; ++i) {
    const Eigen::Vector3i& l = fine.lattice[static_cast<std::size_t>(i)];
    const bool on_face = (l.array() == 0).any() || (l.array() == side).any();
    const int odd = (l.x() % 2) + (l.y() % 2) + (l.z() % 2); // lattice coordinates are non-negative
    const bool surrounded = fine.voxels[static_cast<std::size_t>(i)] == (odd == 0 ? 8 : 4);
    if (kind == CompositeStiffness::CONDENSED && !on_face && surrounded) {
      for (int r = 0; r < 3; ++r)
        interior.push_back(3 * i + r);
      continue;
    }
    const Eigen::Matrix<double, HEX20_NODES, 1> N =
        hex20_shape_functions(l.cast<double>() / static_cast<double>(coarsening) - Eigen::Vector3d::Ones());
    for (int a = 0; a < HEX20_NODES; ++a)
      for (int r = 0; r < 3; ++r)
        T(3 * i + r, 3 * a + r) = N(a);
  }
  const BrickBasis KT = fine.K * T;
  Matrix60d Ke = T.transpose() * KT;
  if (!interior.empty()) {
    const auto m = static_cast<Eigen::Index>(interior.size());
    std::vector<Eigen::Index> position(static_cast<std::size_t>(3 * nodes), -1);
    for (Eigen::Index j = 0; j < m; ++j)
      position[static_cast<std::size_t>(interior[static_cast<std::size_t>(j)])] = j;
    std::vector<Eigen::Triplet<double>> triplets;
    for (Eigen::Index col = 0; col < fine.K.outerSize(); ++col) {
      const Eigen::Index pc = position[static_cast<std::size_t>(col)];
      if (pc < 0)
        continue;
      for (Eigen::SparseMatrix<double>::InnerIterator it(fine.K, col); it; ++it) {
        const Eigen::Index pr = position[static_cast<std::size_t>(it.row())];
        if (pr >= 0)
          triplets.emplace_back(pr, pc, it.value());
      }
    }
    Eigen::SparseMatrix<double> Kii(m, m);
    Kii.setFromTriplets(triplets.begin(), triplets.end());
    BrickBasis Y(m, BRICK_DOFS);
    for (Eigen::Index j = 0; j < m; ++j)
      Y.row(j) = KT.row(interior[static_cast<std::size_t>(j)]);
    Eigen::SimplicialLLT<Eigen::SparseMatrix<double>> llt(Kii);
    if (llt.info() != Eigen::Success)
      throw InputError(fmt::format("composite FEM: the fine material inside brick {} has a part that touches none of "
                                   "the brick's faces (its interior stiffness is singular); is the object in one "
                                   "piece?",
                                   cell));
    const BrickBasis Z = llt.solve(Y);
    Ke.noalias() -= Y.transpose() * Z;
  }
  return 0.5 * (Ke + Ke.transpose());
}

} // namespace

Eigen::SparseMatrix<double> composite_stiffness(const CompositeMesh& mesh, const material::MaterialImage& material,
                                                CompositeStiffness kind, std::vector<ElementMatrix>* bricks_out) {
  FRAMESIM_CHECK(mesh.fine.dims == material.grid.dims && mesh.fine.spacing == material.grid.spacing &&
                     mesh.voxel_element.size() == static_cast<std::size_t>(material.grid.voxel_count()),
                 "the composite mesh was not built from this material image (different grids)");
  const HexMesh& coarse = mesh.coarse;
  const auto bricks = static_cast<std::size_t>(coarse.element_count());
  std::vector<std::vector<std::int64_t>> voxels(bricks);
  std::map<double, Matrix60d> unit;
  for (std::int64_t v = 0; v < mesh.fine.voxel_count(); ++v) {
    const std::int32_t e = mesh.voxel_element[static_cast<std::size_t>(v)];
    if (e < 0)
      continue;
    voxels[static_cast<std::size_t>(e)].push_back(v);
    const double nu = material.poisson_ratio[static_cast<std::size_t>(v)];
    if (unit.find(nu) == unit.end())
      unit.emplace(nu, hex20_unit_stiffness(mesh.fine.spacing, nu));
  }
  std::vector<Matrix60d> brick_stiffness(bricks);
  tbb::parallel_for(std::size_t{0}, bricks, [&](std::size_t e) {
    const Eigen::Vector3i cell = coarse.grid.coords(coarse.element_voxel[e]);
    const Eigen::Vector3i first_voxel = cell * mesh.coarsening - mesh.shift;
    const BrickFineModel fine = brick_fine_model(mesh, material, voxels[e], first_voxel, unit);
    brick_stiffness[e] =
        condense(fine, mesh.coarsening, kind, fmt::format("({}, {}, {})", cell.x(), cell.y(), cell.z()));
  });
  Eigen::SparseMatrix<double> K = assemble_elements(
      coarse, [&](std::int32_t e, ElementMatrix& Ke) { Ke = brick_stiffness[static_cast<std::size_t>(e)]; },
      Triangles::BOTH);
  if (bricks_out != nullptr)
    *bricks_out = std::move(brick_stiffness);
  return K;
}

} // namespace framesim::fem

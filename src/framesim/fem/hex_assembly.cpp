#include "framesim/fem/hex_assembly.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <map>
#include <vector>

#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"

namespace framesim::fem {

Eigen::SparseMatrix<double> assemble_elements(const HexMesh& mesh,
                                              const std::function<void(std::int32_t, ElementMatrix&)>& element,
                                              Triangles triangles) {
  const auto nodes = static_cast<std::size_t>(mesh.node_count());
  // The elements of each node, then each node's neighbours (itself included), sorted.
  std::vector<std::int32_t> first(nodes + 1, 0);
  for (const auto& e : mesh.elements)
    for (const std::int32_t n : e)
      ++first[static_cast<std::size_t>(n) + 1];
  for (std::size_t n = 0; n < nodes; ++n)
    first[n + 1] += first[n];
  std::vector<std::int32_t> incident(static_cast<std::size_t>(first[nodes]));
  {
    std::vector<std::int32_t> fill(first.begin(), first.end() - 1);
    for (std::int32_t e = 0; e < mesh.element_count(); ++e)
      for (const std::int32_t n : mesh.elements[static_cast<std::size_t>(e)])
        incident[static_cast<std::size_t>(fill[static_cast<std::size_t>(n)]++)] = e;
  }
  const bool lower = triangles == Triangles::LOWER;
  std::vector<std::vector<std::int32_t>> neighbours(nodes);
  tbb::parallel_for(std::size_t{0}, nodes, [&](std::size_t n) {
    std::vector<std::int32_t>& list = neighbours[n];
    for (std::int32_t k = first[n]; k < first[n + 1]; ++k)
      for (const std::int32_t m : mesh.elements[static_cast<std::size_t>(incident[static_cast<std::size_t>(k)])])
        if (!lower || static_cast<std::size_t>(m) >= n)
          list.push_back(m);
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    list.shrink_to_fit();
  });
  incident = {};
  first = {};

  // Column 3n + c holds rows 3m + r of every neighbour m (of rows >= 3n + c when LOWER).
  const auto dofs = static_cast<Eigen::Index>(3 * nodes);
  Eigen::SparseMatrix<double> A(dofs, dofs);
  std::vector<Eigen::Index> column_start(static_cast<std::size_t>(dofs) + 1, 0);
  for (std::size_t n = 0; n < nodes; ++n)
    for (int c = 0; c < 3; ++c) {
      const auto column = static_cast<std::size_t>(3 * n + static_cast<std::size_t>(c));
      const auto count = static_cast<Eigen::Index>(3 * neighbours[n].size()) - (lower ? c : 0);
      column_start[column + 1] = column_start[column] + count;
    }
  const Eigen::Index entries = column_start.back();
  using Index = Eigen::SparseMatrix<double>::StorageIndex;
  FRAMESIM_CHECK(entries < std::numeric_limits<Index>::max(), "{} matrix entries exceed the sparse index type",
                 entries);
  A.resizeNonZeros(entries);
  auto* outer = A.outerIndexPtr();
  auto* inner = A.innerIndexPtr();
  double* values = A.valuePtr();
  tbb::parallel_for(std::size_t{0}, nodes, [&](std::size_t n) {
    for (int c = 0; c < 3; ++c) {
      const std::size_t column = 3 * n + static_cast<std::size_t>(c);
      Eigen::Index k = column_start[column];
      outer[column] = static_cast<Index>(k);
      for (const std::int32_t m : neighbours[n])
        for (int r = 0; r < 3; ++r) {
          const Eigen::Index row = 3 * static_cast<Eigen::Index>(m) + r;
          if (lower && row < static_cast<Eigen::Index>(column))
            continue;
          inner[k] = static_cast<Index>(row);
          values[k++] = 0.0;
        }
    }
  });
  outer[dofs] = static_cast<Index>(entries);

  // Scatter: the block (a, b) of element e goes to column 3·node(a) + c at the position of node(b) in node(a)'s
  // neighbour list.
  ElementMatrix Ke;
  for (std::int32_t e = 0; e < mesh.element_count(); ++e) {
    element(e, Ke);
    const auto& en = mesh.elements[static_cast<std::size_t>(e)];
    for (int a = 0; a < HEX20_NODES; ++a) {
      const auto na = static_cast<std::size_t>(en[static_cast<std::size_t>(a)]);
      const std::vector<std::int32_t>& list = neighbours[na];
      for (int b = 0; b < HEX20_NODES; ++b) {
        const std::int32_t nb = en[static_cast<std::size_t>(b)];
        if (lower && static_cast<std::size_t>(nb) < na)
          continue;
        const auto slot = static_cast<Eigen::Index>(std::lower_bound(list.begin(), list.end(), nb) - list.begin());
        // LOWER storage drops the c rows of node na above the diagonal from the start of column 3na + c (node na
        // is the first of its own list).
        for (int c = 0; c < 3; ++c) {
          const Eigen::Index base = column_start[3 * na + static_cast<std::size_t>(c)] + 3 * slot - (lower ? c : 0);
          for (int r = (lower && static_cast<std::size_t>(nb) == na) ? c : 0; r < 3; ++r)
            values[base + r] += Ke(3 * b + r, 3 * a + c);
        }
      }
    }
  }
  return A;
}

Eigen::SparseMatrix<double> corner_prolongation(const HexMesh& mesh) {
  // The ends of each mid-edge node's edge, in the element's local numbering (hex20_node_coordinates()).
  static constexpr std::array<std::array<int, 2>, 12> EDGES{
      {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}}};
  const auto nodes = static_cast<std::size_t>(mesh.node_count());
  std::vector<std::int32_t> corner(nodes, -1);
  for (const auto& e : mesh.elements)
    for (int a = 0; a < 8; ++a)
      corner[static_cast<std::size_t>(e[static_cast<std::size_t>(a)])] = 0;
  std::int32_t corners = 0;
  for (std::int32_t& c : corner)
    if (c == 0)
      c = corners++;
  std::vector<std::array<std::int32_t, 2>> ends(nodes, {-1, -1});
  for (const auto& e : mesh.elements)
    for (int k = 0; k < 12; ++k)
      ends[static_cast<std::size_t>(e[static_cast<std::size_t>(8 + k)])] = {
          corner[static_cast<std::size_t>(e[static_cast<std::size_t>(EDGES[static_cast<std::size_t>(k)][0])])],
          corner[static_cast<std::size_t>(e[static_cast<std::size_t>(EDGES[static_cast<std::size_t>(k)][1])])]};
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(3 * 2 * nodes);
  for (std::size_t n = 0; n < nodes; ++n)
    for (int i = 0; i < 3; ++i) {
      const auto row = static_cast<Eigen::Index>(3 * n) + i;
      if (corner[n] >= 0) {
        triplets.emplace_back(row, 3 * corner[n] + i, 1.0);
      } else {
        FRAMESIM_CHECK(ends[n][0] >= 0 && ends[n][1] >= 0, "node {} is neither a corner nor a mid-edge node", n);
        triplets.emplace_back(row, 3 * ends[n][0] + i, 0.5);
        triplets.emplace_back(row, 3 * ends[n][1] + i, 0.5);
      }
    }
  Eigen::SparseMatrix<double> P(static_cast<Eigen::Index>(3 * nodes), 3 * static_cast<Eigen::Index>(corners));
  P.setFromTriplets(triplets.begin(), triplets.end());
  P.makeCompressed();
  return P;
}

Eigen::SparseMatrix<double> linear_stiffness(const HexMesh& mesh, const material::MaterialImage& material,
                                             int gauss_points, Triangles triangles,
                                             std::span<const std::uint8_t> left_out) {
  FRAMESIM_CHECK(mesh.grid.dims == material.grid.dims && mesh.grid.spacing == material.grid.spacing,
                 "the mesh was not built from this material image (different grids)");
  FRAMESIM_CHECK(left_out.empty() || left_out.size() == mesh.elements.size(), "{} element flags for {} elements",
                 left_out.size(), mesh.elements.size());
  std::map<double, ElementMatrix> unit;
  for (const std::int64_t v : mesh.element_voxel) {
    const double nu = material.poisson_ratio[static_cast<std::size_t>(v)];
    if (unit.find(nu) == unit.end())
      unit.emplace(nu, hex20_unit_stiffness(mesh.element_size, nu, gauss_points));
  }
  return assemble_elements(
      mesh,
      [&](std::int32_t e, ElementMatrix& Ke) {
        if (!left_out.empty() && left_out[static_cast<std::size_t>(e)] != 0) {
          Ke.setZero();
          return;
        }
        const auto v = static_cast<std::size_t>(mesh.element_voxel[static_cast<std::size_t>(e)]);
        Ke = material.youngs_modulus[v] * unit.at(material.poisson_ratio[v]);
      },
      triangles);
}

} // namespace framesim::fem

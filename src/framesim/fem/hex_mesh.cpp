#include "framesim/fem/hex_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

#include "framesim/core/error.hpp"

namespace framesim::fem {

HexMesh build_hex_mesh(const material::MaterialImage& material, int subdivision) {
  if (subdivision < 1 || subdivision > 4)
    throw InputError(fmt::format("model.subdivision = {}: allowed are 1 to 4 elements per voxel edge", subdivision));
  const geometry::VoxelGrid& grid = material.grid;
  const std::int64_t inside = material.inside_count();
  if (inside == 0)
    throw InputError("the material image has no inside voxel: there is nothing to mesh");
  const int s = subdivision;
  HexMesh mesh;
  mesh.grid = grid;
  mesh.subdivision = s;
  mesh.element_size = grid.spacing / static_cast<double>(s);
  const Eigen::Vector3d half = 0.5 * mesh.element_size;
  const std::int64_t element_count = inside * s * s * s;
  FRAMESIM_CHECK(element_count <= std::numeric_limits<std::int32_t>::max(), "{} elements overflow int32",
                 element_count);

  // Lattice of half-element steps: node (l_x, l_y, l_z) sits at origin + l ∘ half.
  const std::int64_t lx = 2 * std::int64_t{grid.dims.x()} * s + 1;
  const std::int64_t ly = 2 * std::int64_t{grid.dims.y()} * s + 1;
  std::unordered_map<std::int64_t, std::int32_t> node_of_lattice;
  node_of_lattice.reserve(static_cast<std::size_t>(element_count) * 4 + 16);
  const auto& reference = hex20_node_coordinates();

  mesh.voxel_first_element.assign(static_cast<std::size_t>(grid.voxel_count()), -1);
  mesh.elements.reserve(static_cast<std::size_t>(element_count));
  mesh.element_origin.reserve(static_cast<std::size_t>(element_count));
  mesh.element_voxel.reserve(static_cast<std::size_t>(element_count));
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    if (!material.inside[static_cast<std::size_t>(v)])
      continue;
    mesh.voxel_first_element[static_cast<std::size_t>(v)] = mesh.element_count();
    const Eigen::Vector3i ijk = grid.coords(v);
    for (int c = 0; c < s; ++c)
      for (int b = 0; b < s; ++b)
        for (int a = 0; a < s; ++a) {
          const Eigen::Vector3i base = 2 * (ijk * s + Eigen::Vector3i(a, b, c));
          std::array<std::int32_t, HEX20_NODES> element{};
          for (int n = 0; n < HEX20_NODES; ++n) {
            const Eigen::Vector3i l =
                base + (reference[static_cast<std::size_t>(n)].array() + 1.0).cast<int>().matrix();
            const std::int64_t key = l.x() + lx * (l.y() + ly * std::int64_t{l.z()});
            const auto [it, inserted] = node_of_lattice.try_emplace(key, mesh.node_count());
            if (inserted)
              mesh.nodes.push_back(grid.origin + l.cast<double>().cwiseProduct(half));
            element[static_cast<std::size_t>(n)] = it->second;
          }
          mesh.elements.push_back(element);
          mesh.element_origin.push_back(grid.origin + base.cast<double>().cwiseProduct(half));
          mesh.element_voxel.push_back(v);
        }
  }
  return mesh;
}

std::vector<std::int32_t> nodes_of_voxels_in(const HexMesh& mesh, const Eigen::AlignedBox3d& box) {
  std::vector<std::int32_t> out;
  const int per_voxel = mesh.elements_per_voxel();
  for (std::int64_t v = 0; v < mesh.grid.voxel_count(); ++v) {
    const std::int32_t first = mesh.voxel_first_element[static_cast<std::size_t>(v)];
    if (first < 0 || !box.contains(mesh.grid.centre(v)))
      continue;
    for (std::int32_t e = first; e < first + per_voxel; ++e)
      for (std::int32_t n : mesh.elements[static_cast<std::size_t>(e)])
        out.push_back(n);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

namespace {

// Natural coordinates of p in element e, clamped to the reference cube.
ElementPoint element_point(const HexMesh& mesh, std::int32_t e, const Eigen::Vector3d& p) {
  const Eigen::Vector3d local = (p - mesh.element_origin[static_cast<std::size_t>(e)]).cwiseQuotient(mesh.element_size);
  return {e, (2.0 * local.array() - 1.0).cwiseMax(-1.0).cwiseMin(1.0).matrix()};
}

} // namespace

std::optional<ElementPoint> locate(const HexMesh& mesh, const Eigen::Vector3d& p) {
  const geometry::VoxelGrid& grid = mesh.grid;
  const int s = mesh.subdivision;
  const Eigen::Vector3d local = (p - grid.origin).cwiseQuotient(grid.spacing);
  // Beyond one voxel outside the grid no inside centre is within reach (also keeps the int conversion defined).
  if (!local.allFinite() || (local.array() < -1.0).any() ||
      (local.array() > grid.dims.cast<double>().array() + 1.0).any())
    return std::nullopt;
  const Eigen::Vector3i ijk = grid.voxel_of(p);
  if (grid.contains(ijk)) {
    const std::int32_t first = mesh.voxel_first_element[static_cast<std::size_t>(grid.index(ijk))];
    if (first >= 0) {
      const Eigen::Vector3d in_voxel = (local - ijk.cast<double>()) * static_cast<double>(s);
      const Eigen::Vector3i sub = in_voxel.array().floor().cast<int>().max(0).min(s - 1).matrix();
      return element_point(mesh, first + sub.x() + s * (sub.y() + s * sub.z()), p);
    }
  }
  // Near the surface: the nearest element of the inside voxels whose centre is within one spacing per axis.
  std::int32_t best = -1;
  double best_distance = std::numeric_limits<double>::infinity();
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const Eigen::Vector3i n = ijk + Eigen::Vector3i(dx, dy, dz);
        if (!grid.contains(n))
          continue;
        const std::int32_t first = mesh.voxel_first_element[static_cast<std::size_t>(grid.index(n))];
        if (first < 0 || ((p - grid.centre(n)).cwiseAbs().array() > grid.spacing.array()).any())
          continue;
        for (std::int32_t e = first; e < first + mesh.elements_per_voxel(); ++e) {
          const Eigen::Vector3d lo = mesh.element_origin[static_cast<std::size_t>(e)];
          const Eigen::Vector3d nearest = p.cwiseMax(lo).cwiseMin(lo + mesh.element_size);
          const double distance = (nearest - p).squaredNorm();
          if (distance < best_distance || (distance == best_distance && e < best)) {
            best_distance = distance;
            best = e;
          }
        }
      }
  if (best < 0)
    return std::nullopt;
  return element_point(mesh, best, p);
}

} // namespace framesim::fem

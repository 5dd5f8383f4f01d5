#include "framesim/fem/composite_mesh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/fem/gauss_rule.hpp"

namespace framesim::fem {

namespace {

/// The largest coarsening: a brick of 64³ voxels already holds 262,144 of them.
constexpr int MAX_COARSENING = 64;

void check_same_grid(const CompositeMesh& mesh, const material::MaterialImage& material) {
  FRAMESIM_CHECK(mesh.fine.dims == material.grid.dims && mesh.fine.spacing == material.grid.spacing &&
                     mesh.fine.origin == material.grid.origin &&
                     mesh.voxel_element.size() == static_cast<std::size_t>(material.grid.voxel_count()),
                 "the composite mesh was not built from this material image (different grids)");
}

/// Lower corner of fine voxel `v`, metres.
Eigen::Vector3d voxel_lower(const geometry::VoxelGrid& grid, std::int64_t v) {
  return grid.origin + grid.coords(v).cast<double>().cwiseProduct(grid.spacing);
}

} // namespace

ElementPoint CompositeMesh::point_in_voxel(std::int64_t voxel, const Eigen::Vector3d& p) const {
  const std::int32_t e = voxel_element[static_cast<std::size_t>(voxel)];
  const Eigen::Vector3d local =
      (p - coarse.element_origin[static_cast<std::size_t>(e)]).cwiseQuotient(coarse.element_size);
  return {e, (2.0 * local.array() - 1.0).matrix()};
}

CompositeMesh build_composite_mesh(const material::MaterialImage& material, int coarsening,
                                   const Eigen::Vector3i& offset) {
  if (coarsening < 1 || coarsening > MAX_COARSENING)
    throw InputError(
        fmt::format("model.coarsening = {}: allowed are 1 to {} voxels per brick edge", coarsening, MAX_COARSENING));
  for (int a = 0; a < 3; ++a)
    if (offset[a] < 0 || offset[a] >= coarsening)
      throw InputError(fmt::format("model.coarse_offset = [{}, {}, {}]: each entry must be in 0..{} (the fine voxel "
                                   "index, modulo model.coarsening = {}, where brick boundaries lie)",
                                   offset.x(), offset.y(), offset.z(), coarsening - 1, coarsening));
  const geometry::VoxelGrid& fine = material.grid;
  const int c = coarsening;
  CompositeMesh mesh;
  mesh.fine = fine;
  mesh.coarsening = c;
  for (int a = 0; a < 3; ++a)
    mesh.shift[a] = (c - offset[a]) % c;

  geometry::VoxelGrid cells;
  cells.spacing = fine.spacing * static_cast<double>(c);
  cells.origin = fine.origin - mesh.shift.cast<double>().cwiseProduct(fine.spacing);
  for (int a = 0; a < 3; ++a)
    cells.dims[a] = (fine.dims[a] + mesh.shift[a] + c - 1) / c;
  material::MaterialImage occupied = material::MaterialImage::empty(cells);
  const auto cell_of = [&](std::int64_t v) {
    return cells.index((fine.coords(v) + mesh.shift) / c); // non-negative operands: integer division is floor
  };
  for (std::int64_t v = 0; v < fine.voxel_count(); ++v) {
    if (!material.inside[static_cast<std::size_t>(v)])
      continue;
    const auto cell = static_cast<std::size_t>(cell_of(v));
    occupied.inside[cell] = 1;
    occupied.youngs_modulus[cell] = 1.0;
    occupied.poisson_ratio[cell] = 0.0;
    occupied.density[cell] = 1.0;
    occupied.label[cell] = 0;
  }
  mesh.coarse = build_hex_mesh(occupied, 1);
  mesh.voxel_element.assign(static_cast<std::size_t>(fine.voxel_count()), -1);
  for (std::int64_t v = 0; v < fine.voxel_count(); ++v)
    if (material.inside[static_cast<std::size_t>(v)])
      mesh.voxel_element[static_cast<std::size_t>(v)] =
          mesh.coarse.voxel_first_element[static_cast<std::size_t>(cell_of(v))];
  return mesh;
}

quadrature::Samples composite_gauss_samples(const CompositeMesh& mesh, const material::MaterialImage& material,
                                            int gauss_points) {
  check_same_grid(mesh, material);
  const HexGaussRule rule = hex_gauss_rule(gauss_points);
  const geometry::VoxelGrid& grid = mesh.fine;
  const auto per_voxel = static_cast<std::int64_t>(rule.points.size());
  const std::int64_t inside = material.inside_count();
  FRAMESIM_CHECK(per_voxel * inside <= std::numeric_limits<std::int32_t>::max(), "{} Gauss points overflow int32",
                 per_voxel * inside);
  const double eighth = grid.voxel_volume() / 8.0;
  quadrature::Samples out;
  out.mode = quadrature::SampleMode::VOXEL;
  out.grid = grid;
  out.samples.reserve(static_cast<std::size_t>(per_voxel * inside));
  out.voxel_sample.assign(static_cast<std::size_t>(grid.voxel_count()), -1);
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v) {
    const auto u = static_cast<std::size_t>(v);
    if (!material.inside[u])
      continue;
    out.voxel_sample[u] = static_cast<std::int32_t>(out.samples.size());
    const Eigen::Vector3d lower = voxel_lower(grid, v);
    for (std::size_t g = 0; g < rule.points.size(); ++g) {
      quadrature::Sample s;
      s.position = lower + (0.5 * (rule.points[g].array() + 1.0) * grid.spacing.array()).matrix();
      s.volume = rule.weights[g] * eighth;
      s.youngs_modulus = material.youngs_modulus[u];
      s.poisson_ratio = material.poisson_ratio[u];
      s.density = material.density[u];
      s.label = material.label[u];
      s.influences = fem_point_influences(mesh.coarse, mesh.point_in_voxel(v, s.position));
      s.voxel = v;
      s.voxel_count = 1;
      out.samples.push_back(std::move(s));
    }
  }
  out.region_count = static_cast<int>(out.samples.size());
  return out;
}

energy::MassPoints composite_mass_points(const quadrature::Samples& samples) {
  energy::MassPoints out;
  out.points.reserve(samples.size());
  out.masses.reserve(samples.size());
  out.volumes.reserve(samples.size());
  out.voxels.reserve(samples.size());
  for (const quadrature::Sample& s : samples.samples) {
    out.points.push_back({s.position, s.influences});
    out.masses.push_back(s.density * s.volume);
    out.volumes.push_back(s.volume);
    out.voxels.push_back(s.voxel);
  }
  return out;
}

FacePoints composite_face_points(const CompositeMesh& mesh, const material::MaterialImage& material, int axis, int sign,
                                 const Eigen::AlignedBox3d& box, int gauss_points) {
  check_same_grid(mesh, material);
  const QuadGaussRule rule = quad_gauss_rule(gauss_points);
  const geometry::VoxelGrid& grid = mesh.fine;
  const int t1 = (axis + 1) % 3;
  const int t2 = (axis + 2) % 3;
  const double face_jacobian = 0.25 * grid.spacing[t1] * grid.spacing[t2];
  FacePoints out;
  for (const std::int64_t v : boundary_face_voxels(material, axis, sign, box)) {
    Eigen::Vector3d face_centre = grid.centre(v);
    face_centre[axis] += 0.5 * sign * grid.spacing[axis];
    for (std::size_t g = 0; g < rule.points.size(); ++g) {
      Eigen::Vector3d p = face_centre;
      p[t1] += 0.5 * rule.points[g].x() * grid.spacing[t1];
      p[t2] += 0.5 * rule.points[g].y() * grid.spacing[t2];
      out.points.push_back({p, fem_point_influences(mesh.coarse, mesh.point_in_voxel(v, p))});
      out.areas.push_back(rule.weights[g] * face_jacobian);
    }
  }
  return out;
}

std::vector<std::int32_t> composite_nodes_in(const CompositeMesh& mesh, const material::MaterialImage& material,
                                             const Eigen::AlignedBox3d& box) {
  check_same_grid(mesh, material);
  const geometry::VoxelGrid& grid = mesh.fine;
  std::vector<std::uint8_t> held(static_cast<std::size_t>(grid.voxel_count()), 0);
  bool any = false;
  for (std::int64_t v = 0; v < grid.voxel_count(); ++v)
    if (material.inside[static_cast<std::size_t>(v)] && box.contains(grid.centre(v))) {
      held[static_cast<std::size_t>(v)] = 1;
      any = true;
    }
  std::vector<std::int32_t> out;
  if (!any)
    return out;
  for (std::int32_t n = 0; n < mesh.coarse.node_count(); ++n) {
    // The fine voxels whose closed box holds the node: one to eight, by the node's fine lattice position (brick
    // nodes sit on fine voxel corners, or on fine voxel edge midpoints for the mid-edge nodes of odd c).
    const Eigen::Vector3d local =
        (mesh.coarse.nodes[static_cast<std::size_t>(n)] - grid.origin).cwiseQuotient(grid.spacing);
    constexpr double TOLERANCE = 1e-9;
    Eigen::Vector3i lo;
    Eigen::Vector3i hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = static_cast<int>(std::ceil(local[a] - 1.0 - TOLERANCE));
      hi[a] = static_cast<int>(std::floor(local[a] + TOLERANCE));
    }
    bool in = false;
    for (int k = lo.z(); k <= hi.z() && !in; ++k)
      for (int j = lo.y(); j <= hi.y() && !in; ++j)
        for (int i = lo.x(); i <= hi.x() && !in; ++i) {
          const Eigen::Vector3i ijk(i, j, k);
          in = grid.contains(ijk) && held[static_cast<std::size_t>(grid.index(ijk))] != 0;
        }
    if (in)
      out.push_back(n);
  }
  return out;
}

std::optional<ElementPoint> composite_locate(const CompositeMesh& mesh, const material::MaterialImage& material,
                                             const Eigen::Vector3d& p) {
  check_same_grid(mesh, material);
  const geometry::VoxelGrid& grid = mesh.fine;
  const Eigen::Vector3d local = (p - grid.origin).cwiseQuotient(grid.spacing);
  if (!local.allFinite() || (local.array() < -1.0).any() ||
      (local.array() > grid.dims.cast<double>().array() + 1.0).any())
    return std::nullopt;
  const Eigen::Vector3i ijk = grid.voxel_of(p);
  std::int64_t voxel = -1;
  if (grid.contains(ijk) && material.inside[static_cast<std::size_t>(grid.index(ijk))]) {
    voxel = grid.index(ijk);
  } else {
    double best = std::numeric_limits<double>::infinity();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const Eigen::Vector3i n = ijk + Eigen::Vector3i(dx, dy, dz);
          if (!grid.contains(n) || !material.inside[static_cast<std::size_t>(grid.index(n))] ||
              ((p - grid.centre(n)).cwiseAbs().array() > grid.spacing.array()).any())
            continue;
          const double d = (p - grid.centre(n)).squaredNorm();
          if (d < best) {
            best = d;
            voxel = grid.index(n);
          }
        }
  }
  if (voxel < 0)
    return std::nullopt;
  ElementPoint at = mesh.point_in_voxel(voxel, p);
  at.xi = at.xi.cwiseMax(-1.0).cwiseMin(1.0);
  return at;
}

} // namespace framesim::fem

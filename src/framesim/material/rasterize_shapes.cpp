#include "framesim/material/rasterize_shapes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"

namespace framesim::material {

namespace {

std::string vec3(const Eigen::Vector3d& v) {
  return fmt::format("({:g}, {:g}, {:g})", v.x(), v.y(), v.z());
}

/// Index range [lo, hi) of the voxels along axis k whose centres may lie in [box_min, box_max].
void centre_range(const geometry::VoxelGrid& grid, const Eigen::AlignedBox3d& box, int k, int& lo, int& hi) {
  // Centre c_i = origin + (i + ½)·h lies in [a, b] for i in [(a − origin)/h − ½, (b − origin)/h − ½].
  const double h = grid.spacing[k];
  const double a = std::floor((box.min()[k] - grid.origin[k]) / h - 0.5);
  const double b = std::ceil((box.max()[k] - grid.origin[k]) / h - 0.5) + 1.0;
  lo = static_cast<int>(std::clamp(a, 0.0, static_cast<double>(grid.dims[k])));
  hi = static_cast<int>(std::clamp(b, 0.0, static_cast<double>(grid.dims[k])));
}

void check_value(double value, bool ok, const MaterialShape& shape, std::string_view key, std::string_view rule,
                 const Eigen::Vector3i& ijk, const Eigen::Vector3d& centre) {
  if (ok && std::isfinite(value))
    return;
  throw InputError(fmt::format("{}/{}: value {:g} at the centre {} m of voxel ({}, {}, {}): {}", shape.where, key,
                               value, vec3(centre), ijk.x(), ijk.y(), ijk.z(), rule));
}

/// Pass 1: owner[v] = index of the last shape containing the centre of v, or -1. Each shape visits only the voxels
/// of its bounding box, so the cost is the sum of the shapes' bounding-box volumes, not voxels × shapes.
std::vector<std::int32_t> shape_owners(const geometry::VoxelGrid& grid, std::span<const MaterialShape> shapes) {
  const auto n = static_cast<std::size_t>(grid.voxel_count());
  std::vector<std::int32_t> owner(n, -1);
  for (std::size_t s = 0; s < shapes.size(); ++s) {
    const Shape& shape = shapes[s].shape;
    const Eigen::AlignedBox3d box = shape.bounding_box();
    Eigen::Vector3i lo;
    Eigen::Vector3i hi;
    for (int k = 0; k < 3; ++k)
      centre_range(grid, box, k, lo[k], hi[k]);
    if (const auto* mesh = std::get_if<MeshSolid>(&shape.variant())) {
      // A mesh is voxelised on the whole grid at once (ray parity or winding number), not point by point.
      geometry::MeshVoxelizeOptions options;
      options.method = mesh->method;
      geometry::MeshVoxelizeReport report;
      const std::vector<std::uint8_t> mask = geometry::voxelize_mesh(*mesh->mesh, grid, options, &report);
      logger().info("{}: {}: {}; {} voxels inside", shapes[s].where, mesh->file, report.summary(),
                    report.inside_voxels);
      for (std::size_t v = 0; v < n; ++v)
        if (mask[v] != 0)
          owner[v] = static_cast<std::int32_t>(s);
      continue;
    }
    for (int z = lo.z(); z < hi.z(); ++z)
      for (int y = lo.y(); y < hi.y(); ++y)
        for (int x = lo.x(); x < hi.x(); ++x) {
          const Eigen::Vector3i ijk(x, y, z);
          if (shape.contains(grid.centre(ijk)))
            owner[static_cast<std::size_t>(grid.index(ijk))] = static_cast<std::int32_t>(s);
        }
  }
  return owner;
}

/// Pass 2: the material values of the owned voxels, written into `image` with label = label_offset + material
/// index. Returns the number of voxels painted.
std::int64_t paint_owned(MaterialImage& image, const std::vector<std::int32_t>& owner,
                         std::span<const Material> materials, std::span<const MaterialShape> shapes,
                         std::int32_t label_offset) {
  const geometry::VoxelGrid& grid = image.grid;
  std::int64_t painted = 0;
  for (std::size_t v = 0; v < owner.size(); ++v) {
    if (owner[v] < 0)
      continue;
    const MaterialShape& shape = shapes[static_cast<std::size_t>(owner[v])];
    const Material& material = materials[static_cast<std::size_t>(shape.material)];
    const Eigen::Vector3i ijk = grid.coords(static_cast<std::int64_t>(v));
    const Eigen::Vector3d c = grid.centre(ijk);
    const double e = shape.youngs_modulus ? shape.youngs_modulus->at(c) : material.youngs_modulus;
    const double nu = shape.poisson_ratio ? shape.poisson_ratio->at(c) : material.poisson_ratio;
    const double rho = shape.density ? shape.density->at(c) : material.density;
    check_value(e, valid_youngs_modulus(e), shape, "E", "Young's modulus must be > 0 and at most 1e20 Pa", ijk, c);
    check_value(nu, nu >= 0.0 && nu < 0.5, shape, "nu", "Poisson's ratio must be in [0, 0.5)", ijk, c);
    check_value(rho, valid_density(rho), shape, "rho", "density must be > 0 and at most 1e10 kg/m^3", ijk, c);
    image.youngs_modulus[v] = e;
    image.poisson_ratio[v] = nu;
    image.density[v] = rho;
    image.inside[v] = 1;
    image.label[v] = label_offset + shape.material;
    ++painted;
  }
  return painted;
}

/// The shapes and the grid, for "no voxel inside" messages.
std::string shapes_and_grid(const geometry::VoxelGrid& grid, std::span<const MaterialShape> shapes) {
  std::string list;
  for (const auto& s : shapes) {
    const Eigen::AlignedBox3d box = s.shape.bounding_box();
    list += fmt::format("\n  {} ({}): bounding box {} .. {}", s.where, s.shape.type_name(), vec3(box.min()),
                        vec3(box.max()));
  }
  if (shapes.empty())
    list = " none";
  return fmt::format("grid {}x{}x{} voxels of {} m from {} to {} m; shapes:{}", grid.dims.x(), grid.dims.y(),
                     grid.dims.z(), vec3(grid.spacing), vec3(grid.origin), vec3(grid.upper()), list);
}

void check_material_indices(std::span<const Material> materials, std::span<const MaterialShape> shapes) {
  for (const auto& s : shapes)
    FRAMESIM_CHECK(s.material >= 0 && static_cast<std::size_t>(s.material) < materials.size(),
                   "{}: material index {} out of range (materials: {})", s.where, s.material, materials.size());
}

} // namespace

MaterialImage rasterize_shapes(const geometry::VoxelGrid& grid, std::span<const Material> materials,
                               std::span<const MaterialShape> shapes) {
  check_material_indices(materials, shapes);
  MaterialImage image = MaterialImage::empty(grid);
  image.label_names.reserve(materials.size());
  for (const auto& m : materials)
    image.label_names.push_back(m.name);
  if (paint_owned(image, shape_owners(grid, shapes), materials, shapes, 0) == 0)
    throw InputError(
        fmt::format("empty image: no voxel centre lies inside any shape; {}", shapes_and_grid(grid, shapes)));
  return image;
}

MaterialImage paint_shapes(MaterialImage image, std::span<const Material> materials,
                           std::span<const MaterialShape> shapes) {
  check_material_indices(materials, shapes);
  if (shapes.empty())
    return image;
  // A label image's labels are already the material indices; otherwise the materials get labels of their own
  // after the image's (an image of E has the single label "volume").
  std::vector<std::string> names;
  for (const auto& m : materials)
    names.push_back(m.name);
  std::int32_t offset = 0;
  if (image.label_names != names) {
    offset = static_cast<std::int32_t>(image.label_names.size());
    image.label_names.insert(image.label_names.end(), names.begin(), names.end());
  }
  const std::int64_t painted = paint_owned(image, shape_owners(image.grid, shapes), materials, shapes, offset);
  if (painted == 0)
    throw InputError(fmt::format("no voxel centre of the material image lies inside any shape; {}",
                                 shapes_and_grid(image.grid, shapes)));
  logger().info("shapes painted over the material image: {} voxels", painted);
  return image;
}

} // namespace framesim::material

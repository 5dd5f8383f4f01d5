#include "framesim/material/volume_material.hpp"

#include <cmath>
#include <map>
#include <string>
#include <unordered_map>

#include <fmt/format.h>

#include "framesim/core/error.hpp"

namespace framesim::material {
namespace {

/// A message listing every label missing from the table lists at most this many (a CT image passed as labels
/// would otherwise produce thousands); the rest are counted.
constexpr std::size_t MAX_LISTED_LABELS = 100;

std::string voxel_name(const geometry::VoxelGrid& grid, std::size_t v) {
  const Eigen::Vector3i ijk = grid.coords(static_cast<std::int64_t>(v));
  return fmt::format("voxel ({}, {}, {})", ijk.x(), ijk.y(), ijk.z());
}

std::string describe(const geometry::VoxelGrid& g) {
  return fmt::format("dims {} {} {}, spacing {} {} {} m, origin {} {} {} m", g.dims.x(), g.dims.y(), g.dims.z(),
                     g.spacing.x(), g.spacing.y(), g.spacing.z(), g.origin.x(), g.origin.y(), g.origin.z());
}

void check_values(const io::ScalarImage& image) {
  FRAMESIM_CHECK(static_cast<std::int64_t>(image.values.size()) == image.grid.voxel_count(),
                 "{} values for a grid of {} voxels", image.values.size(), image.grid.voxel_count());
}

void check_material(const Material& m, std::size_t index, std::string_view where) {
  const auto bad = [&](const std::string& what) {
    throw InputError(fmt::format("{}: material {} (\"{}\"): {}", where, index, m.name, what));
  };
  if (!valid_youngs_modulus(m.youngs_modulus))
    bad(fmt::format("Young's modulus must be > 0 and at most {:g} Pa, got {} Pa", MAX_YOUNGS_MODULUS,
                    m.youngs_modulus));
  if (!(m.poisson_ratio >= 0.0 && m.poisson_ratio < 0.5))
    bad(fmt::format("Poisson ratio must be in [0, 0.5), got {}", m.poisson_ratio));
  if (!valid_density(m.density))
    bad(fmt::format("density must be > 0 and at most {:g} kg/m^3, got {} kg/m^3", MAX_DENSITY, m.density));
}

bool same_grid(const geometry::VoxelGrid& a, const geometry::VoxelGrid& b) {
  if (a.dims != b.dims)
    return false;
  // Two files written by different tools may round the first voxel's centre differently.
  const double tolerance = 1e-9 * (a.origin.cwiseAbs().maxCoeff() + a.spacing.maxCoeff());
  return (a.spacing - b.spacing).cwiseAbs().maxCoeff() <= tolerance &&
         (a.origin - b.origin).cwiseAbs().maxCoeff() <= tolerance;
}

} // namespace

MaterialImage material_from_labels(const io::ScalarImage& labels, std::span<const LabelMaterial> table,
                                   std::span<const Material> materials, std::string_view where) {
  check_values(labels);
  std::unordered_map<std::int64_t, int> material_of;
  std::vector<bool> used(materials.size(), false);
  for (const LabelMaterial& row : table) {
    if (material_of.contains(row.label))
      throw InputError(fmt::format("{}: label {} appears more than once in the label table", where, row.label));
    if (row.material != LabelMaterial::OUTSIDE &&
        (row.material < 0 || static_cast<std::size_t>(row.material) >= materials.size()))
      throw InputError(fmt::format("{}: label {} refers to material {}, but there are {} materials (use {} for "
                                   "outside)",
                                   where, row.label, row.material, materials.size(), LabelMaterial::OUTSIDE));
    material_of.emplace(row.label, row.material);
    if (row.material != LabelMaterial::OUTSIDE)
      used[static_cast<std::size_t>(row.material)] = true;
  }
  for (std::size_t i = 0; i < materials.size(); ++i)
    if (used[i])
      check_material(materials[i], i, where);

  MaterialImage m = MaterialImage::empty(labels.grid);
  for (const Material& material : materials)
    m.label_names.push_back(material.name);
  std::map<std::int64_t, std::int64_t> missing; // label → voxel count
  // Labels are read as doubles: integers up to 2^63 in magnitude convert exactly to int64.
  constexpr double INT64_LIMIT = 9223372036854775808.0;
  for (std::size_t v = 0; v < labels.values.size(); ++v) {
    const double value = labels.values[v];
    if (!(std::isfinite(value) && value == std::floor(value) && value >= -INT64_LIMIT && value < INT64_LIMIT))
      throw InputError(
          fmt::format("{}: {}: label values must be integers, got {}", where, voxel_name(labels.grid, v), value));
    const auto label = static_cast<std::int64_t>(value);
    const auto it = material_of.find(label);
    if (it == material_of.end()) {
      if (label != 0)
        ++missing[label];
      continue;
    }
    if (it->second == LabelMaterial::OUTSIDE)
      continue;
    const Material& material = materials[static_cast<std::size_t>(it->second)];
    m.inside[v] = 1;
    m.label[v] = it->second;
    m.youngs_modulus[v] = material.youngs_modulus;
    m.poisson_ratio[v] = material.poisson_ratio;
    m.density[v] = material.density;
  }
  if (!missing.empty()) {
    std::string list;
    std::size_t listed = 0;
    std::int64_t unlisted_voxels = 0;
    for (const auto& [label, count] : missing) {
      if (listed == MAX_LISTED_LABELS) {
        unlisted_voxels += count;
        continue;
      }
      list += fmt::format("{}{} ({} voxel{})", listed == 0 ? "" : ", ", label, count, count == 1 ? "" : "s");
      ++listed;
    }
    if (listed < missing.size())
      list += fmt::format(" and {} more labels ({} voxels)", missing.size() - listed, unlisted_voxels);
    throw InputError(fmt::format("{}: {} {} {} not in the label table (map each to a material, or to outside)", where,
                                 missing.size() == 1 ? "label" : "labels", list, missing.size() == 1 ? "is" : "are"));
  }
  if (m.inside_count() == 0)
    throw InputError(fmt::format("{}: no voxel is inside: every label of the image is 0 or maps to outside", where));
  return m;
}

MaterialImage material_from_fields(const io::ScalarImage& youngs_modulus, const io::ScalarImage* poisson_ratio,
                                   const io::ScalarImage* density, double default_poisson_ratio, double default_density,
                                   std::string_view where) {
  check_values(youngs_modulus);
  const auto check_grid = [&](const io::ScalarImage* image, const char* name) {
    if (image == nullptr)
      return;
    check_values(*image);
    if (!same_grid(image->grid, youngs_modulus.grid))
      throw InputError(fmt::format("{}: the {} image's grid ({}) differs from the Young's modulus image's grid ({})",
                                   where, name, describe(image->grid), describe(youngs_modulus.grid)));
  };
  check_grid(poisson_ratio, "Poisson ratio");
  check_grid(density, "density");
  if (poisson_ratio == nullptr && !(default_poisson_ratio >= 0.0 && default_poisson_ratio < 0.5))
    throw InputError(fmt::format("{}: the Poisson ratio must be in [0, 0.5), got {}", where, default_poisson_ratio));
  if (density == nullptr && !valid_density(default_density))
    throw InputError(fmt::format("{}: the density must be > 0 and at most {:g} kg/m^3, got {} kg/m^3", where,
                                 MAX_DENSITY, default_density));

  MaterialImage m = MaterialImage::empty(youngs_modulus.grid);
  m.label_names = {"volume"};
  for (std::size_t v = 0; v < youngs_modulus.values.size(); ++v) {
    const double E = youngs_modulus.values[v];
    if (E == 0.0)
      continue;
    if (!valid_youngs_modulus(E))
      throw InputError(fmt::format("{}: {}: Young's modulus must be 0 (outside) or > 0 and at most {:g} Pa, got {} Pa",
                                   where, voxel_name(youngs_modulus.grid, v), MAX_YOUNGS_MODULUS, E));
    const double nu = poisson_ratio != nullptr ? poisson_ratio->values[v] : default_poisson_ratio;
    if (!(nu >= 0.0 && nu < 0.5))
      throw InputError(fmt::format("{}: {}: Poisson ratio must be in [0, 0.5) inside, got {}", where,
                                   voxel_name(youngs_modulus.grid, v), nu));
    const double rho = density != nullptr ? density->values[v] : default_density;
    if (!valid_density(rho))
      throw InputError(fmt::format("{}: {}: density must be > 0 and at most {:g} kg/m^3 inside, got {} kg/m^3", where,
                                   voxel_name(youngs_modulus.grid, v), MAX_DENSITY, rho));
    m.inside[v] = 1;
    m.label[v] = 0;
    m.youngs_modulus[v] = E;
    m.poisson_ratio[v] = nu;
    m.density[v] = rho;
  }
  if (m.inside_count() == 0)
    throw InputError(fmt::format("{}: no voxel is inside: the Young's modulus image is 0 everywhere", where));
  return m;
}

} // namespace framesim::material

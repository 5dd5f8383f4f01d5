#include "framesim/material/material_nrrd.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "framesim/core/error.hpp"
#include "framesim/io/nrrd.hpp"
#include "framesim/material/material.hpp"

namespace framesim::material {
namespace {

constexpr const char* KEY_FORMAT = "framesim_format";
constexpr const char* KEY_LABEL_NAMES = "framesim_label_names";
constexpr const char* MATERIAL_FORMAT = "material-image 1";
constexpr unsigned MATERIAL_COMPONENTS = 5;

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw InputError(fmt::format("NRRD file '{}': {}", path.string(), what));
}

std::vector<std::string> parse_label_names(const std::string& text, const std::filesystem::path& path) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_array())
    fail(path, fmt::format("key {} must be a JSON array of strings, got: {}", KEY_LABEL_NAMES, text));
  std::vector<std::string> names;
  for (const auto& item : j) {
    if (!item.is_string())
      fail(path, fmt::format("key {} must be a JSON array of strings, got: {}", KEY_LABEL_NAMES, text));
    names.push_back(item.get<std::string>());
  }
  return names;
}

} // namespace

void write_material_nrrd(const MaterialImage& image, const std::filesystem::path& path) {
  const auto n = static_cast<std::size_t>(image.grid.voxel_count());
  FRAMESIM_CHECK(image.youngs_modulus.size() == n && image.poisson_ratio.size() == n && image.density.size() == n &&
                     image.inside.size() == n && image.label.size() == n,
                 "material arrays must have {} entries", n);
  io::ComponentImage out;
  out.grid = image.grid;
  out.components = MATERIAL_COMPONENTS;
  out.values.resize(n * MATERIAL_COMPONENTS);
  for (std::size_t v = 0; v < n; ++v) {
    double* d = &out.values[v * MATERIAL_COMPONENTS];
    d[0] = image.youngs_modulus[v];
    d[1] = image.poisson_ratio[v];
    d[2] = image.density[v];
    d[3] = image.inside[v] != 0 ? 1.0 : 0.0;
    d[4] = image.label[v];
  }
  out.keys = {{KEY_FORMAT, MATERIAL_FORMAT}, {KEY_LABEL_NAMES, nlohmann::json(image.label_names).dump(-1, ' ', true)}};
  io::write_component_nrrd(out, "E,nu,rho,inside,label", path);
}

MaterialImage read_material_nrrd(const std::filesystem::path& path) {
  const io::ComponentImage in =
      io::read_component_nrrd(path, MATERIAL_COMPONENTS, "a material image (E, nu, rho, inside, label)");
  if (const auto format = in.key(KEY_FORMAT); format && *format != MATERIAL_FORMAT)
    fail(path, fmt::format("unsupported {} \"{}\" (expected \"{}\")", KEY_FORMAT, *format, MATERIAL_FORMAT));

  MaterialImage m = MaterialImage::empty(in.grid);
  const auto n = static_cast<std::size_t>(in.grid.voxel_count());
  for (std::size_t v = 0; v < n; ++v) {
    const double* d = &in.values[v * MATERIAL_COMPONENTS];
    const auto where = [&] {
      const Eigen::Vector3i ijk = in.grid.coords(static_cast<std::int64_t>(v));
      return fmt::format("voxel ({}, {}, {})", ijk.x(), ijk.y(), ijk.z());
    };
    if (d[3] != 0.0 && d[3] != 1.0)
      fail(path, fmt::format("{}: inside must be 0 or 1, got {}", where(), d[3]));
    if (!(d[4] == std::floor(d[4]) && d[4] >= std::numeric_limits<std::int32_t>::min() &&
          d[4] <= std::numeric_limits<std::int32_t>::max()))
      fail(path, fmt::format("{}: label must be an int32, got {}", where(), d[4]));
    if (d[3] == 1.0) {
      if (!valid_youngs_modulus(d[0]))
        fail(path, fmt::format("{}: Young's modulus must be > 0 and at most {:g} Pa inside, got {} Pa", where(),
                               MAX_YOUNGS_MODULUS, d[0]));
      if (!(d[1] >= 0.0 && d[1] < 0.5))
        fail(path, fmt::format("{}: Poisson ratio must be in [0, 0.5) inside, got {}", where(), d[1]));
      if (!valid_density(d[2]))
        fail(path, fmt::format("{}: density must be > 0 and at most {:g} kg/m^3 inside, got {} kg/m^3", where(),
                               MAX_DENSITY, d[2]));
    }
    m.youngs_modulus[v] = d[0];
    m.poisson_ratio[v] = d[1];
    m.density[v] = d[2];
    m.inside[v] = d[3] == 1.0 ? 1 : 0;
    m.label[v] = static_cast<std::int32_t>(d[4]);
  }
  if (const auto names = in.key(KEY_LABEL_NAMES))
    m.label_names = parse_label_names(*names, path);
  return m;
}

} // namespace framesim::material

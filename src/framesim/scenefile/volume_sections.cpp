// /material_image of a scene file: the object's material from a volume image (NRRD or MetaImage), either a label
// image with a label → material table or images of E (and optionally ν, ρ).
#include <algorithm>
#include <cctype>
#include <optional>
#include <string>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/io/metaimage.hpp"
#include "framesim/io/nrrd.hpp"
#include "framesim/material/volume_material.hpp"
#include "framesim/scenefile/scene_sections.hpp"

namespace framesim::scenefile {

namespace {

/// Reads a scalar volume by extension: .nrrd / .nhdr (teem) or .mhd / .mha (MetaImage); `unit` scales lengths.
io::ScalarImage read_volume(const JsonNode& node, const std::filesystem::path& directory, double unit) {
  const std::string name = node.string();
  node.require(!name.empty(), "image file must not be empty");
  std::filesystem::path path(name);
  if (path.is_relative())
    path = (directory / path).lexically_normal();
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  try {
    if (extension == ".mhd" || extension == ".mha")
      return io::read_metaimage(path, unit);
    if (extension == ".nrrd" || extension == ".nhdr") {
      io::ScalarImage image = io::read_scalar_nrrd(path);
      image.grid.origin *= unit;
      image.grid.spacing *= unit;
      return image;
    }
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", node.where(), e.what()));
  }
  node.fail_value(fmt::format("unknown image format '{}' (expected .nrrd, .nhdr, .mhd or .mha)", extension));
}

} // namespace

std::shared_ptr<const material::MaterialImage> read_material_image(const JsonNode& node,
                                                                   std::span<const material::Material> materials,
                                                                   const std::filesystem::path& directory) {
  node.allow_keys({"labels", "table", "E", "nu", "rho", "unit"});
  double unit = 1.0;
  if (const auto u = node.find("unit")) {
    const std::string name = u->choice({"m", "cm", "mm", "um"});
    unit = name == "cm" ? 1e-2 : name == "mm" ? 1e-3 : name == "um" ? 1e-6 : 1.0;
  }
  const auto labels = node.find("labels");
  const auto youngs = node.find("E");
  if (labels.has_value() == youngs.has_value())
    node.fail("give either \"labels\" (a label image, with a \"table\") or \"E\" (an image of Young's modulus)");
  if (labels) {
    if (node.has("nu") || node.has("rho"))
      node.fail("\"nu\" and \"rho\" images go with \"E\"; a label image takes them from the materials");
    const io::ScalarImage image = read_volume(*labels, directory, unit);
    const JsonNode table = node.at("table");
    if (!table.is_object())
      table.fail_value("expected an object {\"label\": \"material name\" or null for outside, ...}");
    std::vector<material::LabelMaterial> rows;
    for (const auto& [key, value] : table.json().items()) {
      const JsonNode entry = table.at(key);
      std::int64_t label = 0;
      try {
        std::size_t used = 0;
        label = std::stoll(key, &used);
        if (used != key.size())
          throw std::invalid_argument(key);
      } catch (const std::exception&) {
        entry.fail(fmt::format("label \"{}\" is not an integer", key));
      }
      material::LabelMaterial row;
      row.label = label;
      if (!value.is_null()) {
        const std::string material_name = entry.string();
        const auto it = std::find_if(materials.begin(), materials.end(),
                                     [&](const material::Material& m) { return m.name == material_name; });
        if (it == materials.end())
          entry.fail_value("unknown material");
        row.material = static_cast<int>(it - materials.begin());
      }
      rows.push_back(row);
    }
    return std::make_shared<const material::MaterialImage>(
        material::material_from_labels(image, rows, materials, table.where()));
  }
  const io::ScalarImage e = read_volume(*youngs, directory, unit);
  // "nu" and "rho": an image file or one number for the whole object.
  const auto constant_or_image = [&](const char* key, double fallback, std::optional<io::ScalarImage>& image) {
    const auto value = node.find(key);
    if (!value)
      return fallback;
    if (value->json().is_number())
      return value->number();
    image = read_volume(*value, directory, unit);
    return fallback;
  };
  std::optional<io::ScalarImage> nu, rho;
  const double nu_value = constant_or_image("nu", 0.3, nu);
  const double rho_value = constant_or_image("rho", 1000.0, rho);
  return std::make_shared<const material::MaterialImage>(
      material::material_from_fields(e, nu ? &*nu : nullptr, rho ? &*rho : nullptr, nu_value, rho_value, node.where()));
}

} // namespace framesim::scenefile

#include "framesim/scenefile/scene.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/scenefile/json_reader.hpp"
#include "framesim/scenefile/scene_overrides.hpp"
#include "framesim/scenefile/scene_sections.hpp"

namespace framesim::scenefile {

namespace {

std::string read_scene_text(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("cannot open scene file '{}': Is a directory", path.string()));
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    const int error = errno;
    throw InputError(fmt::format("cannot open scene file '{}': {}", path.string(),
                                 error != 0 ? std::strerror(error) : "cannot be read"));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad())
    throw InputError(fmt::format("cannot read scene file '{}'", path.string()));
  return text.str();
}

/// parse_json, with the errors nlohmann reports outside its parse_error too: a number literal too large for a
/// double (1e999) would otherwise become inf or escape as nlohmann::json::out_of_range.
nlohmann::json parse_scene_json(const std::string& text, const std::string& file) {
  try {
    return parse_json(text, file);
  } catch (const nlohmann::json::exception& e) {
    // e.what() reads "[json.exception.out_of_range.406] number overflow parsing '1e999'".
    std::string reason = e.what();
    if (const auto bracket = reason.find("] "); reason.starts_with("[json.exception") && bracket != std::string::npos)
      reason = reason.substr(bracket + 2);
    throw InputError(fmt::format("{}: malformed JSON: {} (numbers must be finite doubles)", file, reason));
  }
}

/// A section's node, or nullptr when the section is absent (the readers then give the defaults).
const JsonNode* optional_section(const std::optional<JsonNode>& node) {
  return node ? &*node : nullptr;
}

/// parse_scene on an already parsed document.
/// `given`: a material image built in memory (parse_scene_with_material) instead of one from the document.
Scene parse_document(nlohmann::json document, const std::filesystem::path& file_for_messages,
                     const std::optional<std::filesystem::path>& directory = std::nullopt,
                     std::shared_ptr<const material::MaterialImage> given = nullptr) {
  const std::string file = file_for_messages.string();
  Scene scene;
  scene.file = file_for_messages;
  scene.directory = directory ? *directory : file_for_messages.parent_path();
  scene.raw = std::move(document);

  const JsonNode root(scene.raw, file);
  root.allow_keys({"name", "description", "grid", "materials", "shapes", "material_image", "frames", "shape_functions",
                   "model", "samples", "elasticity", "loads", "boundary_conditions", "analysis", "solver", "output",
                   "contact"});
  scene.name = root.string_or("name", file_for_messages.stem().string());
  (void)root.string_or("description", "");

  // Materials first (shapes name them), then shapes (a grid without bounds covers them), then the grid.
  // A volume image (/material_image) brings its own grid; shapes, if given, are painted over it.
  const auto image = root.find("material_image");
  if (given || image) {
    // The material image is given in memory or read from /material_image; either brings its own grid.
    if (given)
      for (const char* key : {"grid", "material_image"})
        if (root.has(key))
          root.at(key).fail("the material image is given (arrays), with its grid: remove this section");
    if (root.has("grid"))
      root.fail("\"grid\" goes with \"shapes\"; a \"material_image\" brings its own grid (origin, spacing, size)");
    if (root.has("materials") || root.has("shapes") || (image && image->has("labels")))
      scene.materials = read_materials(root.at("materials"));
    scene.volume = given ? std::move(given) : read_material_image(*image, scene.materials, scene.directory);
    scene.grid = scene.volume->grid;
    if (const auto shapes = root.find("shapes"))
      scene.shapes = read_shapes(*shapes, scene.materials, scene.directory);
  } else {
    scene.materials = read_materials(root.at("materials"));
    scene.shapes = read_shapes(root.at("shapes"), scene.materials, scene.directory);
    scene.grid = read_grid(root.at("grid"), scene.shapes);
  }

  const auto frames = root.find("frames");
  read_frames(optional_section(frames), scene.placement, scene.user_frames, scene.strain_energy_placement,
              scene.insertion, scene.stiff_components);
  scene.placement.where = frames ? frames->where() : file + ": /frames";
  const auto shape_functions = root.find("shape_functions");
  scene.shape_functions = read_shape_functions(optional_section(shape_functions), scene.placement, scene.directory);

  // The mechanics sections. Boundary conditions come after the frames: a region held by a frame reuses a user
  // frame on the same region or adds one.
  SimulationSpec& simulation = scene.simulation;
  simulation.model = read_model(optional_section(root.find("model")));
  check_frame_types(optional_section(frames), scene);
  const auto samples = root.find("samples");
  read_samples(optional_section(samples), samples ? samples->where() : file + ": /samples", simulation.samples,
               simulation.samples_per_frame);
  simulation.elasticity = read_elasticity(optional_section(root.find("elasticity")));
  simulation.loads = read_loads(optional_section(root.find("loads")));
  simulation.boundary_conditions =
      read_boundary_conditions(optional_section(root.find("boundary_conditions")), scene.user_frames, scene.grid);
  if (shape_functions)
    check_image_weight_frames(*shape_functions, scene);
  simulation.analysis = read_analysis(optional_section(root.find("analysis")));
  simulation.solver = read_solver(optional_section(root.find("solver")));
  simulation.output = read_output(optional_section(root.find("output")), scene.shapes, scene.directory);
  simulation.contact = read_contact(optional_section(root.find("contact")), scene.directory, file);
  return scene;
}

} // namespace

std::filesystem::path Scene::resolve(const std::string& path) const {
  const std::filesystem::path p(path);
  if (p.is_absolute())
    return p;
  return (directory / p).lexically_normal();
}

Scene load_scene(const std::filesystem::path& path) {
  return parse_scene(read_scene_text(path), path);
}

Scene load_scene(const std::filesystem::path& path, std::span<const std::string> overrides) {
  if (overrides.empty())
    return load_scene(path);
  const std::string file = path.string();
  nlohmann::json document = parse_scene_json(read_scene_text(path), file);
  std::string applied;
  for (const auto& assignment : overrides) {
    try {
      apply_override(document, assignment);
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", file, e.what()));
    }
    applied += (applied.empty() ? "" : ", ") + assignment;
  }
  try {
    return parse_document(std::move(document), path);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{} (with --set {})", e.what(), applied));
  }
}

Scene parse_scene_document(nlohmann::json document, const std::filesystem::path& file_for_messages,
                           const std::filesystem::path& directory) {
  return parse_document(std::move(document), file_for_messages, directory);
}

std::string read_scene_file(const std::filesystem::path& path) {
  return read_scene_text(path);
}

nlohmann::json parse_scene_text(const std::string& text, const std::string& file) {
  return parse_scene_json(text, file);
}

Scene parse_scene_with_material(nlohmann::json document, std::shared_ptr<const material::MaterialImage> material,
                                const std::filesystem::path& file_for_messages,
                                const std::filesystem::path& directory) {
  FRAMESIM_CHECK(material != nullptr, "parse_scene_with_material without a material image");
  if (!document.is_object())
    throw InputError(
        fmt::format("{}: the scene must be a JSON object, got {}", file_for_messages.string(), document.type_name()));
  return parse_document(std::move(document), file_for_messages, directory, std::move(material));
}

Scene parse_scene(const std::string& text, const std::filesystem::path& file_for_messages) {
  return parse_document(parse_scene_json(text, file_for_messages.string()), file_for_messages);
}

} // namespace framesim::scenefile

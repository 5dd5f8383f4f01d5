#include "framesim/scene/scene.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/scene/json_reader.hpp"
#include "framesim/scene/scene_sections.hpp"

namespace framesim::scene {

std::filesystem::path Scene::resolve(const std::string& path) const {
  const std::filesystem::path p(path);
  if (p.is_absolute())
    return p;
  return (directory / p).lexically_normal();
}

Scene load_scene(const std::filesystem::path& path) {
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
  return parse_scene(text.str(), path);
}

Scene parse_scene(const std::string& text, const std::filesystem::path& file_for_messages) {
  const std::string file = file_for_messages.string();
  Scene scene;
  scene.file = file_for_messages;
  scene.directory = file_for_messages.parent_path();
  scene.raw = parse_json(text, file);

  const JsonNode root(scene.raw, file);
  root.allow_keys({"name", "description", "grid", "materials", "shapes", "frames", "shape_functions"});
  scene.name = root.string_or("name", file_for_messages.stem().string());
  (void)root.string_or("description", "");

  // Materials first (shapes name them), then shapes (a grid without bounds covers them), then the grid.
  scene.materials = read_materials(root.at("materials"));
  scene.shapes = read_shapes(root.at("shapes"), scene.materials);
  scene.grid = read_grid(root.at("grid"), scene.shapes);

  const auto frames = root.find("frames");
  read_frames(frames ? &*frames : nullptr, scene.placement, scene.user_frames);
  scene.placement.where = frames ? frames->where() : file + ": /frames";
  const auto shape_functions = root.find("shape_functions");
  scene.shape_functions = read_shape_functions(shape_functions ? &*shape_functions : nullptr, scene.placement);
  return scene;
}

} // namespace framesim::scene

#pragma once
/// A scene file: grid, materials, shapes, frames and shape-function options (format: docs/scene-format.md).
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framesim/geometry/voxel_grid.hpp"
#include "framesim/material/material.hpp"
#include "framesim/material/material_image.hpp"
#include "framesim/material/material_shape.hpp"
#include "framesim/placement/frame.hpp"
#include "framesim/placement/frame_placement.hpp"
#include "framesim/placement/stiff_components.hpp"
#include "framesim/scenefile/simulation_spec.hpp"
#include "framesim/shape_functions/shape_function_options.hpp"

namespace framesim::scenefile {

/// /frames/placement = "error_insertion": the automatic frames are added in rounds where the residual error
/// indicator of a static solve is largest (frame_insertion.hpp).
struct FrameInsertionSpec {
  bool enabled = false;
  int start = 0;            ///< automatic frames of the first round; 0 = max(1, count / 4)
  double growth = 1.5;      ///< each round adds ceil(n · (growth − 1)) frames (at least one), 1 < growth <= 2
  int lloyd_iterations = 0; ///< Lloyd steps after each insertion, weighted by the indicator (0: frames stay put)
};

/// Everything a scene file says, validated and in library types. It only describes: the stages
/// (material::rasterize_shapes, placement::place_frames, ...) are run by whoever composes them.
struct Scene {
  std::filesystem::path file;      ///< the scene file (as given to load_scene / parse_scene)
  std::filesystem::path directory; ///< its directory; relative paths in the scene are relative to it
  std::string name;                ///< optional top-level "name"; the file stem when absent

  geometry::VoxelGrid grid;                    ///< metres
  std::vector<material::Material> materials;   ///< in file order; shapes refer to them by index
  std::vector<material::MaterialShape> shapes; ///< in file order (later shapes override earlier ones)
  /// /material_image: the material read from a volume image (then `grid` is the image's, and `shapes`, if any,
  /// are painted over it: material::paint_shapes).
  std::shared_ptr<const material::MaterialImage> volume;

  placement::PlacementOptions placement;           ///< automatic frames
  std::vector<placement::FrameSource> user_frames; ///< fixed user frames, in file order
  /// /frames/rigid_components: each stiff connected component of the material becomes one rigid frame.
  placement::StiffComponentOptions stiff_components;
  /// /frames/density = "strain_energy": the frames are placed twice, the second time with Lloyd centroids
  /// weighted by the strain energy of a static solve on the first placement (energy_placement.hpp).
  bool strain_energy_placement = false;
  FrameInsertionSpec insertion;
  shape_functions::ShapeFunctionOptions shape_functions;
  SimulationSpec simulation; ///< the mechanics sections (model, samples, elasticity, loads, ...); all optional

  nlohmann::json raw; ///< the whole document, for sections other stages read themselves

  /// `path` resolved against the scene's directory (absolute paths are returned unchanged).
  [[nodiscard]] std::filesystem::path resolve(const std::string& path) const;
};

/// Largest grid a scene may declare: 512³ voxels.
inline constexpr std::int64_t MAX_SCENE_VOXELS = std::int64_t{512} * 512 * 512;

/// Reads and parses the scene file at `path`.
/// @throws InputError when the file cannot be read ("cannot open scene file '...': No such file or directory")
///         or is invalid (see parse_scene).
Scene load_scene(const std::filesystem::path& path);

/// Reads the scene file at `path`, applies `overrides` ("key.path=value", see apply_override in
/// scene_overrides.hpp) in order, then parses the result. Malformed JSON is reported by line and column of the
/// file itself (it is parsed before the overrides are applied); any later error names the file and the JSON
/// pointer, and ends with "(with --set a=1, ...)" so a value that came from an override is not looked for in
/// the file. @throws InputError as load_scene(path) does, and for a malformed override (naming the file and it).
Scene load_scene(const std::filesystem::path& path, std::span<const std::string> overrides);

/// Parses scene JSON `text`; `file_for_messages` names the file in every error message and sets Scene::file
/// and Scene::directory. @throws InputError naming the file and, where it applies, the line and column
/// (malformed JSON) or the JSON pointer, the bad value and what is allowed (unknown keys with a "did you mean"
/// suggestion, wrong types, out-of-range values, missing keys, unknown or duplicate material names).
/// Region boundary conditions held by a frame add their frame to Scene::user_frames (see
/// read_boundary_conditions in scene_sections.hpp).
Scene parse_scene(const std::string& text, const std::filesystem::path& file_for_messages);

/// parse_scene on a parsed document, with relative paths resolved against `directory` (the bodies of a world
/// file, scene/world_scene.hpp, are parsed with the world file's directory and "<world file>: /bodies/<i>" in
/// messages).
Scene parse_scene_document(nlohmann::json document, const std::filesystem::path& file_for_messages,
                           const std::filesystem::path& directory);
/// parse_scene_document for a scene whose material image is built in memory (the Python module's scene from NumPy
/// arrays) instead of from "grid" + "shapes" or "material_image": `document` holds the other sections (frames,
/// shape functions, model, samples, loads, boundary conditions, analysis, ...); "materials" with "shapes", if
/// present, are painted over the image as over a "material_image". @throws InputError naming `file_for_messages`
/// for a document that is not an object or has "grid" or "material_image", and as parse_scene.
Scene parse_scene_with_material(nlohmann::json document, std::shared_ptr<const material::MaterialImage> material,
                                const std::filesystem::path& file_for_messages, const std::filesystem::path& directory);
/// The text of the scene file at `path`; InputError naming it when it cannot be read.
std::string read_scene_file(const std::filesystem::path& path);
/// `text` as JSON; InputError "<file>:<line>:<column>: malformed JSON: ..." otherwise.
nlohmann::json parse_scene_text(const std::string& text, const std::string& file);

} // namespace framesim::scenefile

#pragma once
/// A world file: several bodies, each a scene of its own, simulated together with contact between them
/// (format: docs/scene-format.md "simulation::World files").
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framesim/scenefile/contact_spec.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/scenefile/simulation_spec.hpp"

namespace framesim::scenefile {

/// Everything a world file says. Each body is a complete Scene (its grid, materials, shapes, frames, model, samples,
/// elasticity, loads, boundary conditions and output) in world coordinates; the world's /analysis, /solver and
/// /contact (the obstacles every body meets, the collision points and the barrier) replace the bodies' own, and
/// its /output/every applies to every body.
struct WorldScene {
  std::filesystem::path file;
  std::string name;
  std::vector<std::string> body_names; ///< unique, "body_<i>" unless given
  std::vector<Scene> bodies;
  ContactSpec contact; ///< the world's /contact (between_bodies: whether bodies collide with each other)
  AnalysisSpec analysis;
};

/// Whether `document` is a world file (it has "bodies").
[[nodiscard]] bool is_world_document(const nlohmann::json& document);

/// Reads and parses the world file at `path`: {"name", "description", "bodies": [{"name", "scene": FILE} or
/// {"name", <scene sections>}], "contact", "analysis", "solver", "output": {"every"}}. Body files are relative to
/// the world file. @throws InputError naming the file and JSON pointer (bodies' errors name "/bodies/<i>").
WorldScene load_world(const std::filesystem::path& path);
/// The same for world JSON `text`, read as `file_for_messages`.
WorldScene parse_world(const std::string& text, const std::filesystem::path& file_for_messages);

} // namespace framesim::scenefile

// simulation::World files: several bodies parsed as scenes with the world's analysis, solver, contact and output
// cadence.
#include "framesim/scenefile/world_scene.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/scenefile/json_reader.hpp"
#include "framesim/scenefile/scene_sections.hpp"

namespace framesim::scenefile {

bool is_world_document(const nlohmann::json& document) {
  return document.is_object() && document.contains("bodies");
}

WorldScene parse_world(const std::string& text, const std::filesystem::path& file_for_messages) {
  const std::string file = file_for_messages.string();
  const nlohmann::json document = parse_scene_text(text, file);
  const JsonNode root(document, file);
  root.allow_keys({"name", "description", "bodies", "contact", "analysis", "solver", "output"});
  WorldScene world;
  world.file = file_for_messages;
  world.name = root.string_or("name", file_for_messages.stem().string());
  (void)root.string_or("description", "");
  const std::filesystem::path directory = file_for_messages.parent_path();
  std::optional<JsonNode> output;
  if ((output = root.find("output"))) {
    output->allow_keys({"every"});
    (void)output->at("every").integer_in(1, 1'000'000'000);
  }
  const auto contact = root.find("contact");
  world.contact = read_contact(contact ? &*contact : nullptr, directory, file, /*world=*/true);
  if (!contact)
    world.contact.between_bodies = true;
  const auto analysis = root.find("analysis");
  world.analysis = read_analysis(analysis ? &*analysis : nullptr);

  const JsonNode list = root.at("bodies");
  const std::vector<JsonNode> items = list.elements();
  if (items.empty())
    list.fail("needs at least one body");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const JsonNode& item = items[i];
    if (!item.is_object())
      item.fail_value("a body is an object: {\"name\", \"scene\": FILE} or {\"name\", <scene sections>}");
    const auto name_node = item.find("name");
    const std::string name = name_node ? name_node->string() : fmt::format("body_{}", i);
    if (name_node)
      name_node->require(!name.empty(), "name must not be empty");
    const auto it = std::find(world.body_names.begin(), world.body_names.end(), name);
    if (it != world.body_names.end())
      (name_node ? *name_node : item)
          .fail_value(fmt::format("duplicate body name \"{}\" (also {}/{})", name, list.pointer(),
                                  it - world.body_names.begin()));
    nlohmann::json body;
    std::string body_file;
    std::filesystem::path body_directory = directory;
    if (const auto scene_file = item.find("scene")) {
      item.allow_keys({"name", "scene"});
      const std::filesystem::path path = (directory / scene_file->string()).lexically_normal();
      body_file = path.string();
      body_directory = path.parent_path();
      body = parse_scene_text(read_scene_file(path), body_file);
    } else {
      body = item.json();
      body.erase("name");
      body_file = fmt::format("{}: {}", file, item.pointer());
      for (const char* key : {"analysis", "solver", "contact"})
        if (body.contains(key))
          item.at(key).fail("is set once for the whole world, at the top of the world file");
    }
    if (!body.is_object())
      item.fail_value("the body's scene must be a JSON object");
    // The world's sections replace the body's own.
    for (const char* key : {"analysis", "solver"}) {
      body.erase(key);
      if (document.contains(key))
        body[key] = document[key];
    }
    body.erase("contact");
    if (!world.contact.obstacles.empty()) {
      nlohmann::json c = document["contact"];
      for (const char* world_only : {"between_bodies", "body_friction", "edge_edge"})
        c.erase(world_only); // keys of the world's body–body contact, not of each body's obstacle contact
      // Mesh obstacles are relative to the world file, whatever directory the body is read from.
      for (nlohmann::json& o : c["obstacles"])
        if (o.contains("file") && o["file"].is_string())
          o["file"] = std::filesystem::absolute(directory / o["file"].get<std::string>()).lexically_normal().string();
      body["contact"] = c;
    }
    if (output) {
      if (!body.contains("output"))
        body["output"] = nlohmann::json::object();
      body["output"]["every"] = output->at("every").json();
    }
    Scene scene = parse_scene_document(std::move(body), body_file, body_directory);
    scene.name = name;
    world.bodies.push_back(std::move(scene));
    world.body_names.push_back(name);
  }
  return world;
}

WorldScene load_world(const std::filesystem::path& path) {
  return parse_world(read_scene_file(path), path);
}

} // namespace framesim::scenefile

#pragma once
/// A scene parsed from a JSON document and its precomputation, the starting point of the model and simulation
/// tests.
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "framesim/model/model.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/pipeline/precompute.hpp"
#include "framesim/scenefile/scene.hpp"

namespace framesim::testing {

/// The scene and its precomputation; held by pointer because the models built on them keep references.
struct Built {
  scenefile::Scene scene;
  model::Precomputation pre;
  std::unique_ptr<model::Model> model; ///< null unless the test makes one (model::make_model on scene and pre)
};

/// Parses `doc` as the scene file `file` (the name error messages give) and precomputes it
/// (pipeline::precompute, with or without the frames).
inline std::unique_ptr<Built> build(const nlohmann::json& doc, const std::string& file, bool frames = true) {
  auto b = std::make_unique<Built>();
  b->scene = scenefile::parse_scene(doc.dump(), file);
  b->pre = pipeline::precompute(b->scene, frames);
  return b;
}

} // namespace framesim::testing

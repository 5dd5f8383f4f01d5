// /frames and /shape_functions of a scene file.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/scenefile/scene_sections.hpp"

namespace framesim::scenefile {

namespace {

distance::Metric read_metric(const JsonNode& node) {
  distance::Metric metric = distance::Metric::COMPLIANCE;
  distance::parse_metric(node.choice({"compliance", "euclidean"}), metric);
  return metric;
}

distance::Method read_method(const JsonNode& node) {
  distance::Method method = distance::Method::DIJKSTRA;
  distance::parse_method(node.choice({"dijkstra", "fast_marching"}), method);
  return method;
}

placement::FrameSource read_user_frame(const JsonNode& node, std::size_t index) {
  node.allow_keys({"name", "point", "region", "type"});
  placement::FrameSource source;
  source.where = node.where();
  source.name = node.string_or("name", fmt::format("user_{}", index));
  // "quadratic" is the model's widest type: MODEL (a quadratic user frame in an affine model is refused with the
  // model section, check_frame_types).
  if (const auto type = node.find("type")) {
    const std::string name = type->choice({"rigid", "affine", "quadratic"});
    source.motion = name == "rigid"    ? placement::FrameMotion::RIGID
                    : name == "affine" ? placement::FrameMotion::AFFINE
                                       : placement::FrameMotion::MODEL;
  }
  const auto point = node.find("point");
  const auto region = node.find("region");
  if (point && region)
    node.fail("a user frame has either a \"point\" or a \"region\", not both");
  if (point) {
    source.kind = placement::FrameSource::Kind::POINT;
    source.point = point->vector3();
  } else if (region) {
    region->allow_keys({"min", "max"});
    const Eigen::Vector3d min = region->at("min").vector3();
    const JsonNode max_node = region->at("max");
    const Eigen::Vector3d max = max_node.vector3();
    max_node.require(
        (max.array() >= min.array()).all(),
        fmt::format("region max must be >= min = [{:g}, {:g}, {:g}] on every axis", min.x(), min.y(), min.z()));
    source.kind = placement::FrameSource::Kind::REGION;
    source.box = Eigen::AlignedBox3d(min, max);
  } else {
    node.fail("a user frame needs a \"point\": [x, y, z] or a \"region\": {\"min\": [...], \"max\": [...]}");
  }
  return source;
}

} // namespace

void read_frames(const JsonNode* node, placement::PlacementOptions& placement,
                 std::vector<placement::FrameSource>& user_frames, bool& strain_energy_placement,
                 FrameInsertionSpec& insertion, placement::StiffComponentOptions& stiff) {
  placement = placement::PlacementOptions{};
  placement.count = 8;
  user_frames.clear();
  strain_energy_placement = false;
  insertion = FrameInsertionSpec{};
  stiff = placement::StiffComponentOptions{};
  if (node == nullptr)
    return;
  node->allow_keys({"count", "user", "placement", "metric", "lloyd_iterations", "distance", "seed", "density",
                    "insertion", "rigid_components"});
  if (const auto section = node->find("rigid_components")) {
    section->allow_keys({"enabled", "stiffness_ratio", "min_voxels"});
    stiff.enabled = section->boolean_or("enabled", true);
    stiff.where = section->where();
    if (const auto ratio = section->find("stiffness_ratio")) {
      stiff.stiffness_ratio = ratio->number();
      ratio->require(std::isfinite(stiff.stiffness_ratio) && stiff.stiffness_ratio > 1.0,
                     "stiffness_ratio must be a finite number > 1 (stiff: E >= ratio x the softest E)");
    }
    if (const auto voxels = section->find("min_voxels"))
      stiff.min_voxels = voxels->integer_in(1, std::int64_t{1} << 40);
  }
  if (const auto density = node->find("density"))
    strain_energy_placement = density->choice({"uniform", "strain_energy"}) == "strain_energy";
  if (const auto count = node->find("count"))
    placement.count = static_cast<int>(count->integer_in(0, 100'000));
  if (const auto user = node->find("user")) {
    const auto items = user->elements();
    for (std::size_t i = 0; i < items.size(); ++i) {
      user_frames.push_back(read_user_frame(items[i], i));
      for (std::size_t j = 0; j < i; ++j)
        if (user_frames[j].name == user_frames[i].name)
          items[i].at("name").fail_value(fmt::format("duplicate frame name (also {}/{}/name)", user->pointer(), j));
    }
  }
  if (const auto method = node->find("placement")) {
    const std::string name = method->choice({"farthest_point_lloyd", "farthest_point", "error_insertion"});
    placement.method = name == "farthest_point" ? placement::PlacementMethod::FARTHEST_POINT
                                                : placement::PlacementMethod::FARTHEST_POINT_LLOYD;
    insertion.enabled = name == "error_insertion";
  }
  if (const auto section = node->find("insertion")) {
    if (!insertion.enabled)
      section->fail("\"insertion\" needs \"placement\": \"error_insertion\"");
    section->allow_keys({"start", "growth", "lloyd_iterations"});
    if (const auto start = section->find("start"))
      insertion.start = static_cast<int>(start->integer_in(1, 100'000));
    if (const auto growth = section->find("growth")) {
      insertion.growth = growth->number();
      growth->require(insertion.growth > 1.0 && insertion.growth <= 2.0, "growth must be in (1, 2]");
    }
    if (const auto iterations = section->find("lloyd_iterations"))
      insertion.lloyd_iterations = static_cast<int>(iterations->integer_in(0, 100'000));
  }
  if (insertion.enabled && strain_energy_placement)
    node->fail("\"placement\": \"error_insertion\" and \"density\": \"strain_energy\" exclude each other");
  if (insertion.enabled && insertion.start > placement.count)
    node->at("insertion")
        .at("start")
        .fail_value(
            fmt::format("start must be <= count = {} (the automatic frames of the last round)", placement.count));
  if (const auto metric = node->find("metric"))
    placement.metric = read_metric(*metric);
  if (const auto iterations = node->find("lloyd_iterations"))
    placement.lloyd_iterations = static_cast<int>(iterations->integer_in(0, 100'000));
  if (const auto method = node->find("distance"))
    placement.distance_method = read_method(*method);
  if (const auto seed = node->find("seed"))
    placement.seed = seed->unsigned_integer();
  if (placement.count == 0 && user_frames.empty() && !stiff.enabled)
    node->fail("no frames: \"count\" is 0 and there are no \"user\" frames; a model needs at least one frame");
}

namespace {

/// /shape_functions/weights of "type": "image": a list of files, one per frame, or one NRRD with a component per
/// frame; relative paths resolve against `directory`.
shape_functions::ImageWeightOptions read_image_weights(const JsonNode& node, const std::filesystem::path& directory) {
  shape_functions::ImageWeightOptions image;
  const JsonNode weights = node.at("weights");
  image.where = weights.where();
  const auto volume = [&](const JsonNode& item) {
    const std::string name = item.string();
    item.require(!name.empty(), "a weights file must not be empty");
    std::filesystem::path path(name);
    if (path.is_relative())
      path = (directory / path).lexically_normal();
    return shape_functions::WeightVolume{path, item.where()};
  };
  if (weights.json().is_string()) {
    image.channels = true;
    image.volumes.push_back(volume(weights));
    std::string extension = image.volumes[0].path.extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    weights.require(extension == ".nrrd" || extension == ".nhdr",
                    "one weights file for all frames must be a NRRD (.nrrd, .nhdr) with one component per frame on "
                    "its first axis; give a list of scalar volumes, one per frame, otherwise");
  } else {
    if (!weights.json().is_array())
      weights.fail_value(
          "expected a list of weights files, one per frame, or one NRRD file with a component per frame");
    for (const JsonNode& item : weights.elements())
      image.volumes.push_back(volume(item));
    weights.require(!image.volumes.empty(), "give one weights file per frame");
  }
  if (const auto tolerance = node.find("partition_tolerance")) {
    image.partition_tolerance = tolerance->number();
    tolerance->require(image.partition_tolerance > 0.0 && image.partition_tolerance < 1.0,
                       "partition_tolerance must be in (0, 1)");
  }
  image.normalize = node.boolean_or("normalize", true);
  return image;
}

} // namespace

shape_functions::ShapeFunctionOptions read_shape_functions(const JsonNode* node,
                                                           const placement::PlacementOptions& placement,
                                                           const std::filesystem::path& directory) {
  shape_functions::ShapeFunctionOptions options;
  options.metric = placement.metric;
  options.distance_method = placement.distance_method;
  if (node == nullptr)
    return options;
  node->allow_keys({"type", "influences", "metric", "distance", "shepard_power", "hat_radius", "hessians",
                    "region_transition", "weights", "partition_tolerance", "normalize"});
  if (const auto type = node->find("type"))
    shape_functions::parse_shape_function_kind(type->choice({"voronoi", "shepard", "hat", "harmonic", "image"}),
                                               options.kind);
  if (options.kind == shape_functions::ShapeFunctionKind::IMAGE) {
    if (!node->has("weights"))
      node->fail("\"type\": \"image\" needs \"weights\": a list of weights files, one per frame");
    options.image = read_image_weights(*node, directory);
  } else {
    for (const char* key : {"weights", "partition_tolerance", "normalize"})
      if (node->has(key))
        node->at(key).fail("goes with \"type\": \"image\" (weights read from volume images)");
  }
  if (const auto influences = node->find("influences"))
    options.influences = static_cast<int>(influences->integer_in(1, 16));
  if (const auto metric = node->find("metric"))
    options.metric = read_metric(*metric);
  if (const auto method = node->find("distance"))
    options.distance_method = read_method(*method);
  if (const auto power = node->find("shepard_power")) {
    options.shepard_power = power->number();
    power->require(options.shepard_power > 0.0, "shepard_power must be > 0");
  }
  if (const auto radius = node->find("hat_radius")) {
    options.hat_radius = radius->number();
    radius->require(options.hat_radius >= 0.0, "hat_radius must be >= 0 m (0 = automatic)");
  }
  if (const auto transition = node->find("region_transition")) {
    options.region_transition = transition->number();
    transition->require(options.region_transition >= 0.0 && options.region_transition <= 1000.0,
                        "region_transition must be in 0 ... 1000 voxels (0 = off)");
  }
  options.hessians = node->boolean_or("hessians", false);
  return options;
}

void check_image_weight_frames(const JsonNode& node, const Scene& scene) {
  if (scene.shape_functions.kind != shape_functions::ShapeFunctionKind::IMAGE)
    return;
  if (scene.stiff_components.enabled)
    node.fail("\"type\": \"image\" needs a fixed set of frames: /frames/rigid_components adds one frame per stiff "
              "component found in the material, which the given weights cannot follow");
  if (scene.insertion.enabled || scene.strain_energy_placement)
    node.fail(
        fmt::format("\"type\": \"image\" needs a fixed set of frames: \"frames\" with {} re-places or adds "
                    "frames after pilot solves, which the given weights cannot follow",
                    scene.insertion.enabled ? "\"placement\": \"error_insertion\"" : "\"density\": \"strain_energy\""));
  const shape_functions::ImageWeightOptions& image = scene.shape_functions.image;
  if (image.channels)
    return; // the component count is checked when the file is read
  const std::size_t frames = scene.user_frames.size() + static_cast<std::size_t>(scene.placement.count);
  if (image.volumes.size() != frames)
    node.at("weights").fail(fmt::format(
        "{} weights files for {} frames ({} user, counting those the boundary conditions add, and {} automatic from "
        "frames/count): give one file per frame, the user frames first in file order, then auto_0, auto_1, ...",
        image.volumes.size(), frames, scene.user_frames.size(), scene.placement.count));
}

} // namespace framesim::scenefile

namespace framesim::scenefile {

void check_frame_types(const JsonNode* frames, const Scene& scene) {
  // The FEMs have no frames: the same scene is their reference (framesim validate), so they ignore the types.
  const ModelSpec& model = scene.simulation.model;
  if (frames == nullptr || model.is_mesh())
    return;
  const auto user = frames->find("user");
  if (!user)
    return;
  for (const JsonNode& item : user->elements()) {
    const auto type = item.find("type");
    if (type && type->string() == "quadratic" && model.frame_type != kinematics::FrameType::QUADRATIC)
      type->fail_value(fmt::format("a quadratic frame needs /model/frame_type \"quadratic\" (it is \"{}\"): a frame "
                                   "may be narrower than the model's type (rigid, affine), not wider",
                                   kinematics::frame_type_name(model.frame_type)));
  }
}

} // namespace framesim::scenefile

// /frames and /shape_functions of a scene file.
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
  node.allow_keys({"name", "point", "region"});
  placement::FrameSource source;
  source.where = node.where();
  source.name = node.string_or("name", fmt::format("user_{}", index));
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
                 FrameInsertionSpec& insertion) {
  placement = placement::PlacementOptions{};
  placement.count = 8;
  user_frames.clear();
  strain_energy_placement = false;
  insertion = FrameInsertionSpec{};
  if (node == nullptr)
    return;
  node->allow_keys(
      {"count", "user", "placement", "metric", "lloyd_iterations", "distance", "seed", "density", "insertion"});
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
  if (placement.count == 0 && user_frames.empty())
    node->fail("no frames: \"count\" is 0 and there are no \"user\" frames; a model needs at least one frame");
}

shape_functions::ShapeFunctionOptions read_shape_functions(const JsonNode* node,
                                                           const placement::PlacementOptions& placement) {
  shape_functions::ShapeFunctionOptions options;
  options.metric = placement.metric;
  options.distance_method = placement.distance_method;
  if (node == nullptr)
    return options;
  node->allow_keys(
      {"type", "influences", "metric", "distance", "shepard_power", "hat_radius", "hessians", "region_transition"});
  if (const auto type = node->find("type"))
    shape_functions::parse_shape_function_kind(type->choice({"voronoi", "shepard", "hat", "harmonic"}), options.kind);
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

} // namespace framesim::scenefile

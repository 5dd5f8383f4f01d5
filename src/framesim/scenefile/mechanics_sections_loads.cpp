// /loads and /boundary_conditions of a scene file.
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/scenefile/edit_distance.hpp"
#include "framesim/scenefile/scene_sections.hpp"

namespace framesim::scenefile {

namespace {

/// Two regions are the same frame source when their corners agree to this (metres): exact up to the round-off
/// of numbers written in decimal, far below any voxel size.
constexpr double SAME_REGION_TOLERANCE = 1e-12;

/// {"min": [..], "max": [..]} with max >= min on every axis (a flat box selects a layer of voxel centres).
Eigen::AlignedBox3d read_region(const JsonNode& node) {
  node.allow_keys({"min", "max"});
  const Eigen::Vector3d min = node.at("min").vector3();
  const JsonNode max_node = node.at("max");
  const Eigen::Vector3d max = max_node.vector3();
  max_node.require(
      (max.array() >= min.array()).all(),
      fmt::format("region max must be >= min = [{:g}, {:g}, {:g}] on every axis", min.x(), min.y(), min.z()));
  return {min, max};
}

double non_negative(const JsonNode& node, std::string_view rule) {
  const double v = node.number();
  node.require(v >= 0.0, rule);
  return v;
}

Ramp read_ramp(const JsonNode& item) {
  Ramp ramp;
  if (const auto r = item.find("ramp"))
    ramp.duration = non_negative(*r, "ramp must be >= 0 s (0 = applied at once)");
  return ramp;
}

/// "name" of entry `index` of a list whose names must be unique ("<prefix>_<index>" when absent).
std::string read_unique_name(const JsonNode& item, std::size_t index, std::string_view prefix,
                             const std::vector<std::string>& earlier, const JsonNode& list) {
  const auto name_node = item.find("name");
  const std::string name = name_node ? name_node->string() : fmt::format("{}_{}", prefix, index);
  if (name_node)
    name_node->require(!name.empty(), "name must not be empty");
  const auto it = std::find(earlier.begin(), earlier.end(), name);
  if (it != earlier.end())
    (name_node ? *name_node : item)
        .fail_value(fmt::format("duplicate name \"{}\" (also {}/{})", name, list.pointer(), it - earlier.begin()));
  return name;
}

LoadSpec read_load(const JsonNode& item) {
  if (!item.is_object())
    item.fail_value("expected an object {\"type\", ...}");
  LoadSpec load;
  load.where = item.where();
  const std::string type = item.at("type").choice({"gravity", "force", "traction", "point_force", "spring"});
  if (type == "gravity") {
    item.allow_keys({"type", "name", "ramp", "acceleration"});
    load.kind = LoadSpec::Kind::GRAVITY;
    load.vector = item.at("acceleration").vector3();
  } else if (type == "force") {
    item.allow_keys({"type", "name", "ramp", "region", "force", "distribute"});
    load.kind = LoadSpec::Kind::REGION_FORCE;
    load.box = read_region(item.at("region"));
    load.vector = item.at("force").vector3();
    if (const auto distribute = item.find("distribute"))
      load.distribution = distribute->choice({"volume", "mass"}) == "mass" ? LoadSpec::Distribution::MASS
                                                                           : LoadSpec::Distribution::VOLUME;
  } else if (type == "traction") {
    item.allow_keys({"type", "name", "ramp", "region", "face", "traction"});
    load.kind = LoadSpec::Kind::TRACTION;
    load.box = read_region(item.at("region"));
    const std::string face = item.at("face").choice({"+x", "-x", "+y", "-y", "+z", "-z"});
    load.face_sign = face[0] == '+' ? 1 : -1;
    load.face_axis = face[1] - 'x';
    load.vector = item.at("traction").vector3();
  } else if (type == "point_force") {
    item.allow_keys({"type", "name", "ramp", "point", "force"});
    load.kind = LoadSpec::Kind::POINT_FORCE;
    load.point = item.at("point").vector3();
    load.vector = item.at("force").vector3();
  } else {
    item.allow_keys({"type", "name", "ramp", "point", "target", "stiffness"});
    load.kind = LoadSpec::Kind::SPRING;
    load.point = item.at("point").vector3();
    load.target = item.at("target").vector3();
    load.stiffness = non_negative(item.at("stiffness"), "spring stiffness must be >= 0 N/m");
  }
  load.ramp = read_ramp(item);
  return load;
}

/// The rotation of a motion: {"axis" (non-zero; normalised), "origin" (default: the region's centre),
/// "angle" (degrees)}.
void read_rotation(const JsonNode& node, BoundaryConditionSpec& bc) {
  node.allow_keys({"axis", "origin", "angle"});
  const JsonNode axis = node.at("axis");
  const Eigen::Vector3d a = axis.vector3();
  const double length = a.norm();
  axis.require(length > 0.0 && std::isfinite(length), "rotation axis must be a non-zero vector");
  bc.axis = a / length;
  bc.origin = node.has("origin") ? node.at("origin").vector3() : bc.box.center();
  bc.angle = node.at("angle").angle_degrees();
}

/// A clamp or motion entry (everything but the frame it is held by).
void read_region_condition(const JsonNode& item, const std::string& type, BoundaryConditionSpec& bc) {
  if (type == "clamp")
    item.allow_keys({"type", "name", "region", "method", "penalty"});
  else
    item.allow_keys({"type", "name", "region", "method", "penalty", "translation", "rotation", "ramp"});
  bc.kind = BoundaryConditionSpec::Kind::REGION;
  bc.box = read_region(item.at("region"));
  if (const auto method = item.find("method"))
    bc.method = method->choice({"frame", "penalty"}) == "penalty" ? ConstraintMethod::PENALTY : ConstraintMethod::FRAME;
  if (const auto penalty = item.find("penalty")) {
    if (bc.method != ConstraintMethod::PENALTY)
      penalty->fail("applies only with \"method\": \"penalty\" (the default method \"frame\" holds a frame)");
    bc.penalty = non_negative(*penalty, "penalty must be >= 0 1/s^2 (stiffness per unit mass; 0 = automatic)");
  }
  if (type == "motion") {
    if (const auto translation = item.find("translation"))
      bc.translation = translation->vector3();
    if (const auto rotation = item.find("rotation"))
      read_rotation(*rotation, bc);
    bc.ramp = read_ramp(item);
  }
}

/// Per axis, the first and last index of the grid's voxel centres inside `box` (inclusive, as a region's voxels
/// are selected); first > last when none.
std::array<std::pair<int, int>, 3> centre_ranges(const geometry::VoxelGrid& grid, const Eigen::AlignedBox3d& box) {
  std::array<std::pair<int, int>, 3> out{};
  for (int axis = 0; axis < 3; ++axis) {
    int first = grid.dims[axis], last = -1;
    for (int i = 0; i < grid.dims[axis]; ++i) {
      const double c = grid.origin[axis] + (i + 0.5) * grid.spacing[axis];
      if (c >= box.min()[axis] && c <= box.max()[axis]) {
        first = std::min(first, i);
        last = i;
      }
    }
    out[static_cast<std::size_t>(axis)] = {first, last};
  }
  return out;
}

/// The user frame sourced on `box`: on the same box, or on one that selects the same voxel centres of the grid (a
/// clamp box drawn past the object's sides holds the same voxels as the frame's box that stops at them), or nothing.
const placement::FrameSource* frame_on_region(const std::vector<placement::FrameSource>& frames,
                                              const Eigen::AlignedBox3d& box, const geometry::VoxelGrid& grid) {
  const auto ranges = centre_ranges(grid, box);
  const bool empty = std::any_of(ranges.begin(), ranges.end(), [](const auto& r) { return r.first > r.second; });
  for (const auto& frame : frames) {
    if (frame.kind != placement::FrameSource::Kind::REGION)
      continue;
    if ((frame.box.min() - box.min()).cwiseAbs().maxCoeff() <= SAME_REGION_TOLERANCE &&
        (frame.box.max() - box.max()).cwiseAbs().maxCoeff() <= SAME_REGION_TOLERANCE)
      return &frame;
    if (!empty && centre_ranges(grid, frame.box) == ranges)
      return &frame;
  }
  return nullptr;
}

/// "auto_<n>" with n a decimal integer without leading zeros: the name of an automatic frame.
bool is_automatic_frame_name(const std::string& name) {
  constexpr std::string_view PREFIX = "auto_";
  if (name.size() <= PREFIX.size() || name.compare(0, PREFIX.size(), PREFIX) != 0)
    return false;
  const std::string digits = name.substr(PREFIX.size());
  if (digits.size() > 1 && digits[0] == '0')
    return false;
  return std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; });
}

} // namespace

std::vector<LoadSpec> read_loads(const JsonNode* node) {
  std::vector<LoadSpec> loads;
  if (node == nullptr)
    return loads;
  std::vector<std::string> names;
  const auto items = node->elements();
  for (std::size_t i = 0; i < items.size(); ++i) {
    LoadSpec load = read_load(items[i]);
    load.name = read_unique_name(items[i], i, "load", names, *node);
    names.push_back(load.name);
    loads.push_back(std::move(load));
  }
  return loads;
}

std::vector<BoundaryConditionSpec> read_boundary_conditions(const JsonNode* node,
                                                            std::vector<placement::FrameSource>& user_frames,
                                                            const geometry::VoxelGrid& grid) {
  std::vector<BoundaryConditionSpec> conditions;
  if (node == nullptr)
    return conditions;
  std::vector<std::string> names;
  // Frames held so far, and by which entry (a frame can follow one prescribed motion only).
  std::vector<std::pair<std::string, std::string>> held;
  const auto hold = [&held](const std::string& frame, const JsonNode& by) {
    for (const auto& [name, pointer] : held)
      if (name == frame)
        by.fail_value(fmt::format("frame \"{}\" is already held by {}; a frame can be held by one boundary "
                                  "condition only",
                                  frame, pointer));
    held.emplace_back(frame, by.pointer());
  };

  const auto items = node->elements();
  std::vector<std::size_t> fixed; // entries of kind FIXED_FRAMES, checked once every region has its frame
  for (std::size_t i = 0; i < items.size(); ++i) {
    const JsonNode& item = items[i];
    if (!item.is_object())
      item.fail_value("expected an object {\"type\", ...}");
    BoundaryConditionSpec bc;
    bc.where = item.where();
    const std::string type = item.at("type").choice({"fixed_frames", "clamp", "motion"});
    if (type == "fixed_frames") {
      item.allow_keys({"type", "name", "frames"});
      bc.kind = BoundaryConditionSpec::Kind::FIXED_FRAMES;
      const JsonNode list = item.at("frames");
      const auto frames = list.elements();
      if (frames.empty())
        list.fail_value("the frames list is empty; name at least one frame");
      for (const auto& frame : frames)
        bc.frames.push_back(frame.string());
      fixed.push_back(i);
    } else {
      read_region_condition(item, type, bc);
    }
    bc.name = read_unique_name(item, i, "bc", names, *node);
    names.push_back(bc.name);

    if (bc.kind == BoundaryConditionSpec::Kind::REGION && bc.method == ConstraintMethod::FRAME) {
      const JsonNode region = item.at("region");
      if (const auto* existing = frame_on_region(user_frames, bc.box, grid)) {
        bc.frame = existing->name;
      } else {
        bc.frame = bc.name + "_frame";
        for (const auto& frame : user_frames)
          if (frame.name == bc.frame)
            region.fail(fmt::format("this condition needs a frame on its region and would name it \"{}\", but a "
                                    "user frame of that name has another region ({}); rename one of them",
                                    bc.frame, frame.where));
        placement::FrameSource source;
        source.kind = placement::FrameSource::Kind::REGION;
        source.box = bc.box;
        source.name = bc.frame;
        source.where = bc.where;
        user_frames.push_back(std::move(source));
      }
      hold(bc.frame, region);
    }
    conditions.push_back(std::move(bc));
  }

  std::vector<std::string> user_names;
  std::string list;
  for (const auto& frame : user_frames) {
    user_names.push_back(frame.name);
    list += (list.empty() ? "'" : ", '") + frame.name + "'";
  }
  for (const std::size_t i : fixed) {
    const auto frames = items[i].at("frames").elements();
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const std::string& name = conditions[i].frames[k];
      const bool known = std::find(user_names.begin(), user_names.end(), name) != user_names.end();
      if (!known && !is_automatic_frame_name(name))
        frames[k].fail_value(fmt::format("unknown frame (user frames: {}; automatic frames are named auto_0, "
                                         "auto_1, ...){}",
                                         list.empty() ? "none" : list, did_you_mean(name, user_names)));
      hold(name, frames[k]);
    }
  }
  return conditions;
}

} // namespace framesim::scenefile

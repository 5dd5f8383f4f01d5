#pragma once
/// The section readers of parse_scene (internal to the scene layer; each validates one part of the document).
#include <span>
#include <vector>

#include "framesim/image/voxel_grid.hpp"
#include "framesim/material/material.hpp"
#include "framesim/material/material_shape.hpp"
#include "framesim/sampling/frame.hpp"
#include "framesim/sampling/frame_placement.hpp"
#include "framesim/scene/json_reader.hpp"
#include "framesim/shape/shape_function_options.hpp"

namespace framesim::scene {

/// /materials: a non-empty array of {"name", "E", "nu", "rho"} with unique names.
std::vector<material::Material> read_materials(const JsonNode& node);

/// /shapes: a non-empty array of shapes whose "material" names one of `materials`.
std::vector<material::MaterialShape> read_shapes(const JsonNode& node, std::span<const material::Material> materials);

/// /grid: voxel_size with bounds, with dims (+ origin), or alone (bounds = union of the shapes' bounding boxes).
image::VoxelGrid read_grid(const JsonNode& node, std::span<const material::MaterialShape> shapes);

/// /frames (may be absent: `node` is then nullptr): automatic-frame options and user frame sources.
void read_frames(const JsonNode* node, sampling::PlacementOptions& placement,
                 std::vector<sampling::FrameSource>& user_frames);

/// /shape_functions (may be absent): defaults for metric and distance come from `placement`.
shape::ShapeFunctionOptions read_shape_functions(const JsonNode* node, const sampling::PlacementOptions& placement);

} // namespace framesim::scene

#pragma once
/// The section readers of parse_scene (internal to the scene layer; each validates one part of the document).
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "framesim/geometry/voxel_grid.hpp"
#include "framesim/material/material.hpp"
#include "framesim/material/material_image.hpp"
#include "framesim/material/material_shape.hpp"
#include "framesim/placement/frame.hpp"
#include "framesim/placement/frame_placement.hpp"
#include "framesim/scenefile/json_reader.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/scenefile/simulation_spec.hpp"
#include "framesim/shape_functions/shape_function_options.hpp"

namespace framesim::scenefile {

/// /materials: a non-empty array of {"name", "E", "nu", "rho"} with unique names.
std::vector<material::Material> read_materials(const JsonNode& node);

/// /shapes: a non-empty array of shapes whose "material" names one of `materials`.
std::vector<material::MaterialShape> read_shapes(const JsonNode& node, std::span<const material::Material> materials,
                                                 const std::filesystem::path& directory);

/// /grid: voxel_size with bounds, with dims (+ origin), or alone (bounds = union of the shapes' bounding boxes).
geometry::VoxelGrid read_grid(const JsonNode& node, std::span<const material::MaterialShape> shapes);

/// /frames (may be absent: `node` is then nullptr): automatic-frame options and user frame sources.
void read_frames(const JsonNode* node, placement::PlacementOptions& placement,
                 std::vector<placement::FrameSource>& user_frames, bool& strain_energy_placement,
                 FrameInsertionSpec& insertion, placement::StiffComponentOptions& stiff);
/// The user frames' "type" against /model: "quadratic" needs a quadratic frame model (the FEMs, which have no
/// frames, ignore the types and /frames/rigid_components). `frames` is the /frames section (null when absent).
void check_frame_types(const JsonNode* frames, const Scene& scene);

/// /shape_functions (may be absent): defaults for metric and distance come from `placement`. "type": "image" takes
/// "weights" (files relative to `directory`), "partition_tolerance" and "normalize".
shape_functions::ShapeFunctionOptions read_shape_functions(const JsonNode* node,
                                                           const placement::PlacementOptions& placement,
                                                           const std::filesystem::path& directory);

/// For "type": "image" (`node` is /shape_functions): the frames must be fixed (no error-driven insertion, no
/// strain-energy placement) and, for a list of weights files, as many as the files (user frames, with those the
/// boundary conditions add, plus frames/count). No-op for the other types.
void check_image_weight_frames(const JsonNode& node, const Scene& scene);

// The mechanics sections (mechanics_sections*.cpp). Each may be absent (`node` is then nullptr) and gets the
// defaults of simulation_spec.hpp.

/// /model: {"frame_type"}.
ModelSpec read_model(const JsonNode* node);

/// /samples: {"mode", "target" | "target_per_frame", "fit_order", "lloyd_iterations"}. Sets `samples.where` to
/// `where` (the section's location, also when it is absent) and validates it; `samples_per_frame` is the
/// "target_per_frame" value or 0.
void read_samples(const JsonNode* node, const std::string& where, quadrature::SampleOptions& samples,
                  double& samples_per_frame);

/// /elasticity: {"law", "project_psd", "moment_integration"}.
ElasticitySpec read_elasticity(const JsonNode* node);

/// /loads: an array of typed loads (gravity, force, traction, point_force, spring) with unique names.
std::vector<LoadSpec> read_loads(const JsonNode* node);

/// /boundary_conditions: an array of typed conditions (fixed_frames, clamp, motion) with unique names. A region
/// condition held by the FRAME method reuses the user frame whose region equals its own (to 1e-12 m) or selects the
/// same voxel centres of `grid`, or appends one named "<name>_frame" to `user_frames`. Names in fixed_frames must be
/// user frames or "auto_<n>" (n is checked against the number of automatic frames once they are placed). A frame
/// held by two conditions is an error.
std::vector<BoundaryConditionSpec> read_boundary_conditions(const JsonNode* node,
                                                            std::vector<placement::FrameSource>& user_frames,
                                                            const geometry::VoxelGrid& grid);

/// /analysis: {"type", "steps", "time_step", "mass", "damping"}.
AnalysisSpec read_analysis(const JsonNode* node);

/// /solver: Newton options.
solve::NewtonOptions read_solver(const JsonNode* node);

/// /output: {"every", "probes", "surface", "frames", "samples"}.
/// /output. Embedded meshes: /output/meshes entries are {"shape": NAME} (a mesh shape's surface) or a placed mesh
/// ({"file", "scale", "rotation", "translation"}), each with optional "name" and "obj"; without the key, every
/// mesh shape is one.
OutputSpec read_output(const JsonNode* node, std::span<const material::MaterialShape> shapes,
                       const std::filesystem::path& directory);

/// /contact (contact_sections.cpp; may be absent): {"obstacles", "points", "dhat", "stiffness", "friction",
/// "friction_smoothing"}. Mesh obstacles are read relative to `directory`; `file` names the scene in messages.
/// `world`: the /contact of a world file (scene/world_scene.hpp), which may have no obstacles and takes
/// "between_bodies" (default true).
ContactSpec read_contact(const JsonNode* node, const std::filesystem::path& directory, const std::string& file,
                         bool world = false);

/// The placement of a mesh (mesh_sections.cpp): x ↦ T R S x with "scale" (number or [sx, sy, sz], > 0; default 1),
/// "rotation" ([rx, ry, rz] degrees about the fixed x, then y, then z axes; default none) and "translation"
/// ([x, y, z] m; default 0).
Eigen::Affine3d read_mesh_placement(const JsonNode& node);

/// Reads node's "file" (relative to `directory`) with io::read_mesh and applies read_mesh_placement(node); errors
/// name the key.
std::shared_ptr<const geometry::TriangleMesh> read_placed_mesh(const JsonNode& node,
                                                               const std::filesystem::path& directory);

/// /material_image (volume_sections.cpp): {"labels": FILE, "table": {"1": "meat", "0": null, ...}} or
/// {"E": FILE, "nu": FILE or number, "rho": FILE or number}, with "unit" ("m", "cm", "mm", "um") for the files'
/// lengths. FILE is .nrrd/.nhdr or .mhd/.mha, relative to `directory`; the image's own grid is the scene's.
std::shared_ptr<const material::MaterialImage> read_material_image(const JsonNode& node,
                                                                   std::span<const material::Material> materials,
                                                                   const std::filesystem::path& directory);

} // namespace framesim::scenefile

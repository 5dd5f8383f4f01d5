#pragma once
/// Error-driven frame insertion: frames added in rounds where a residual error indicator of a static solve is
/// largest.
#include <cstdint>
#include <span>
#include <vector>

#include "framesim/material/material_image.hpp"
#include "framesim/model/precomputation.hpp"
#include "framesim/placement/frame.hpp"
#include "framesim/scenefile/scene.hpp"

namespace framesim::pipeline {

/// Voxels for `count` new frames, one in each of the `count` cells with the largest indicator sums
/// S_c = Σ_{v in cell c} indicator[v] (cells: `labels`, frame indices; ties to the lower index). A chosen cell
/// is bisected: the indicator-weighted second moment of its voxels about its frame gives the principal
/// direction e, the half (x − c)·e > 0 or < 0 with the larger indicator sum is kept, and the new frame takes the
/// free voxel of that half nearest its indicator-weighted centroid. Voxels of any frame are never chosen.
/// Returns fewer than `count` voxels when fewer cells have a positive sum (or a free voxel). `indicator`:
/// #voxels, >= 0.
std::vector<std::int64_t> insertion_voxels(const material::MaterialImage& material,
                                           std::span<const std::int32_t> labels,
                                           std::span<const placement::Frame> frames, std::span<const double> indicator,
                                           int count);

/// The automatic frame count of each round of `scene.insertion`, ending at scene.placement.count: the first
/// round has insertion.start frames (0: max(1, count / 4)), each later one ceil(n · (growth − 1)) more (at
/// least one).
std::vector<int> insertion_schedule(const scenefile::Scene& scene);

/// model::precompute_stages(scene) with the frames of "placement": "error_insertion": the first round places
/// insertion_schedule()[0] automatic frames as usual; every later round solves the (static) analysis on the
/// current frames, evaluates residual_indicator() (error_indicator.hpp) and adds frames with insertion_voxels()
/// keeping the existing ones where they are (then insertion.lloyd_iterations Lloyd steps weighted by the
/// indicator's √ density, as the strain-energy placement weighs by energy). Throws InputError for a dynamic
/// analysis and when a pilot solve fails (naming the round and step).
model::Precomputation precompute_with_insertion(const scenefile::Scene& scene);

} // namespace framesim::pipeline

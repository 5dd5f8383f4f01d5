#pragma once
/// Summary numbers of a set of shape functions, for stats.json.
#include <nlohmann/json.hpp>

#include "framesim/material/material_image.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::cli {

struct WeightStatistics {
  int max_influences = 0;           ///< largest number of frames at one voxel
  double mean_influences = 0.0;     ///< average over inside voxels
  double max_partition_error = 0.0; ///< max |Σw − 1| over inside voxels
  double max_gradient_sum = 0.0;    ///< max |Σ∇w| over inside voxels, 1/m
  double max_gradient = 0.0;        ///< max |∇w|, 1/m
  bool all_finite = true;           ///< no NaN or inf in weights and gradients
};

WeightStatistics weight_statistics(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf);
nlohmann::json to_json(const WeightStatistics& stats);

} // namespace framesim::cli

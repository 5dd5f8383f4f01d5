#include "weights_statistics.hpp"

#include <algorithm>
#include <cmath>

namespace framesim::cli {

WeightStatistics weight_statistics(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf) {
  WeightStatistics s;
  std::int64_t inside = 0, total_influences = 0;
  for (std::int64_t v = 0; v < material.grid.voxel_count(); ++v) {
    if (!material.inside[static_cast<std::size_t>(v)])
      continue;
    ++inside;
    const int count = sf.count(v);
    s.max_influences = std::max(s.max_influences, count);
    total_influences += count;
    double sum = 0.0;
    Eigen::Vector3d gsum = Eigen::Vector3d::Zero();
    for (int k = 0; k < count; ++k) {
      const double w = sf.weights[sf.slot(v, k)];
      const Eigen::Vector3d& g = sf.gradients[sf.slot(v, k)];
      if (!std::isfinite(w) || !g.allFinite())
        s.all_finite = false;
      sum += w;
      gsum += g;
      s.max_gradient = std::max(s.max_gradient, g.norm());
    }
    s.max_partition_error = std::max(s.max_partition_error, std::abs(sum - 1.0));
    s.max_gradient_sum = std::max(s.max_gradient_sum, gsum.norm());
  }
  s.mean_influences = inside > 0 ? static_cast<double>(total_influences) / static_cast<double>(inside) : 0.0;
  return s;
}

nlohmann::json to_json(const WeightStatistics& stats) {
  return {{"max_influences_per_voxel", stats.max_influences},
          {"mean_influences_per_voxel", stats.mean_influences},
          {"max_partition_of_unity_error", stats.max_partition_error},
          {"max_gradient_sum_per_m", stats.max_gradient_sum},
          {"max_gradient_per_m", stats.max_gradient}};
}

} // namespace framesim::cli

#include "framesim/quadrature/cubature_selection.hpp"

namespace framesim::quadrature {

std::vector<std::uint8_t> cubature_samples(std::span<const Sample> samples, const shape_functions::ShapeFunctions& sf,
                                           std::int64_t min_cell_voxels) {
  std::vector<std::int64_t> cell(static_cast<std::size_t>(sf.frame_count()), 0);
  for (std::int64_t v = 0; v < sf.grid.voxel_count(); ++v) {
    const std::int32_t owner = sf.frames[sf.slot(v, 0)];
    if (owner >= 0)
      ++cell[static_cast<std::size_t>(owner)];
  }
  std::vector<std::uint8_t> out(samples.size(), 1);
  for (std::size_t s = 0; s < samples.size(); ++s) {
    const Sample& sample = samples[s];
    if (sample.voxel_count != 1 || sample.influences.empty())
      continue;
    const std::int32_t owner = sample.influences.front().frame;
    if (owner >= 0 && owner < sf.frame_count() && cell[static_cast<std::size_t>(owner)] >= min_cell_voxels)
      out[s] = 0;
  }
  return out;
}

} // namespace framesim::quadrature

#pragma once
/// The output of the integration-point stage: all samples and which voxel belongs to which.
#include <cstdint>
#include <vector>

#include "framesim/geometry/voxel_grid.hpp"
#include "framesim/quadrature/sample.hpp"
#include "framesim/quadrature/sample_mode.hpp"

namespace framesim::quadrature {

/// Integration samples partitioning the inside voxels of `grid`: every inside voxel belongs to exactly one
/// sample, outside voxels to none.
struct Samples {
  SampleMode mode = SampleMode::VOXEL;
  geometry::VoxelGrid grid;
  std::vector<Sample> samples;
  std::vector<std::int32_t> voxel_sample; ///< #voxels: index of the sample holding each voxel, -1 outside
  int region_count = 0;                   ///< samples of the REGION partition before any ELASTON bisection (VOXEL: all)
  int splits = 0;                         ///< ELASTON bisections performed

  [[nodiscard]] std::size_t size() const { return samples.size(); }
  /// Σ V_s, m³.
  [[nodiscard]] double total_volume() const {
    double v = 0.0;
    for (const Sample& s : samples)
      v += s.volume;
    return v;
  }
  /// Largest Sample::fit_error, m³ (0 without samples).
  [[nodiscard]] double max_fit_error() const {
    double e = 0.0;
    for (const Sample& s : samples)
      e = e > s.fit_error ? e : s.fit_error;
    return e;
  }
  /// The voxels of sample `s` in increasing index order (a scan of voxel_sample, O(#voxels)).
  [[nodiscard]] std::vector<std::int64_t> voxels_of(std::int32_t s) const {
    std::vector<std::int64_t> out;
    for (std::size_t v = 0; v < voxel_sample.size(); ++v)
      if (voxel_sample[v] == s)
        out.push_back(static_cast<std::int64_t>(v));
    return out;
  }
};

} // namespace framesim::quadrature

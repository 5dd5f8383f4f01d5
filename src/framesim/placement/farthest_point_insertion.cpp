#include "framesim/placement/farthest_point_insertion.hpp"

#include <algorithm>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"

namespace framesim::placement {

std::int64_t farthest_voxel(const distance::Propagator& propagator, std::span<const std::int64_t> inside_voxels) {
  FRAMESIM_CHECK(!inside_voxels.empty(), "farthest_voxel needs at least one inside voxel");
  const std::vector<double>& d = propagator.distances();
  std::int64_t best = inside_voxels.front();
  double best_distance = d[static_cast<std::size_t>(best)];
  for (const std::int64_t v : inside_voxels) {
    const double dv = d[static_cast<std::size_t>(v)];
    if (dv > best_distance) { // strict: ties keep the lowest index
      best_distance = dv;
      best = v;
    }
  }
  return best;
}

void insert_farthest_points(distance::Propagator& propagator, std::span<const std::int64_t> inside_voxels, int count,
                            std::vector<Frame>& frames) {
  const auto automatic = std::count_if(frames.begin(), frames.end(), [](const Frame& f) { return !f.user; });
  Progress progress("frame placement: farthest-point insertion", static_cast<std::size_t>(std::max(count, 0)));
  for (int n = 0; n < count; ++n) {
    const std::int64_t v = farthest_voxel(propagator, inside_voxels);
    FRAMESIM_CHECK(propagator.distance(v) > 0.0, "no free inside voxel left for automatic frame {}", n);
    Frame frame;
    frame.rest_position = propagator.grid().centre(v);
    frame.seed_voxels = {v};
    frame.name = fmt::format("auto_{}", automatic + n);
    const distance::Seed seed{v, 0.0, static_cast<std::int32_t>(frames.size())};
    frames.push_back(std::move(frame));
    propagator.extend(std::span(&seed, 1));
    progress.advance();
  }
  progress.finish();
}

} // namespace framesim::placement

#include "framesim/placement/frame_seeds.hpp"

namespace framesim::placement {

std::vector<distance::Seed> frame_seeds(std::span<const Frame> frames) {
  std::vector<distance::Seed> seeds;
  for (std::size_t i = 0; i < frames.size(); ++i)
    for (const std::int64_t v : frames[i].seed_voxels)
      seeds.push_back({v, 0.0, static_cast<std::int32_t>(i)});
  return seeds;
}

} // namespace framesim::placement

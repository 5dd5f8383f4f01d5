#include "framesim/distance/propagator.hpp"

namespace framesim::distance {

DistanceField propagate(const geometry::VoxelGrid& grid, std::span<const double> slowness, std::span<const Seed> seeds,
                        Method method, double max_distance) {
  Propagator propagator(grid, slowness, method);
  propagator.run(seeds, max_distance);
  return {propagator.distances(), propagator.labels()};
}

} // namespace framesim::distance

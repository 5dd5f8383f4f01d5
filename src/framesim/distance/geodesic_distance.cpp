#include "framesim/distance/metric.hpp"
#include "framesim/distance/propagator.hpp"

namespace framesim::distance {

DistanceField geodesic_distance(const material::MaterialImage& material, std::span<const Seed> seeds, Method method) {
  const Slowness s = slowness(material, Metric::EUCLIDEAN);
  return propagate(material.grid, s.values, seeds, method);
}

} // namespace framesim::distance

#pragma once
/// One-shot distance fields over a material image: propagate() with the slowness of one metric.
#include <span>

#include "framesim/distance/metric.hpp"
#include "framesim/distance/propagator.hpp"
#include "framesim/material/material_image.hpp"

namespace framesim::testing {

/// Compliance distance d_c(x) = min over seeds of ∫ E_ref / E |dx| (Faure et al. 2011, §4), with Voronoi labels.
inline distance::DistanceField compliance_distance(const material::MaterialImage& material,
                                                   std::span<const distance::Seed> seeds,
                                                   distance::Method method = distance::Method::DIJKSTRA) {
  const distance::Slowness s = distance::slowness(material, distance::Metric::COMPLIANCE);
  return distance::propagate(material.grid, s.values, seeds, method);
}

/// Euclidean-geodesic distance inside the object (paths never leave the inside voxels), with Voronoi labels.
inline distance::DistanceField geodesic_distance(const material::MaterialImage& material,
                                                 std::span<const distance::Seed> seeds,
                                                 distance::Method method = distance::Method::DIJKSTRA) {
  const distance::Slowness s = distance::slowness(material, distance::Metric::EUCLIDEAN);
  return distance::propagate(material.grid, s.values, seeds, method);
}

} // namespace framesim::testing

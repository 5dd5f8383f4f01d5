#include "framesim/distance/propagator.hpp"

#include <algorithm>
#include <cmath>

#include "framesim/core/error.hpp"
#include "framesim/distance/propagator_state.hpp"

namespace framesim::distance {

Propagator::Propagator(const geometry::VoxelGrid& grid, std::span<const double> slowness, Method method)
    : m_grid(grid), m_slowness(slowness), m_method(method) {
  const auto n = static_cast<std::size_t>(grid.voxel_count());
  FRAMESIM_CHECK(slowness.size() == n, "slowness has {} values for a grid of {} voxels", slowness.size(), n);
  m_distance.assign(n, INFINITE_DISTANCE);
  m_label.assign(n, -1);
  m_state.assign(n, 0);
  // The bucket width: the smallest edge cost, a face step through the fastest voxel, less a margin for the
  // rounding of the sums and of the bucket numbers (distances stay below 1e6 widths in practice, where the
  // rounding is below 1e-9 of a width).
  double slowest = INFINITE_DISTANCE;
  for (const double s : slowness)
    if (s > 0.0)
      slowest = std::min(slowest, s);
  const double width = std::isfinite(slowest) ? grid.spacing.minCoeff() * slowest * (1.0 - 1e-6) : 1.0;
  m_buckets.set_resolution(width);
}

void Propagator::run(std::span<const Seed> seeds, double max_distance) {
  // Reset only what the previous run touched: many small local runs on a big grid stay cheap.
  for (const std::int64_t v : m_reached) {
    const auto i = static_cast<std::size_t>(v);
    m_distance[i] = INFINITE_DISTANCE;
    m_label[i] = -1;
    m_state[i] = 0;
  }
  m_reached.clear();
  m_frozen.clear();
  extend(seeds, max_distance);
}

void Propagator::extend(std::span<const Seed> seeds, double max_distance) {
  FRAMESIM_CHECK(max_distance >= 0.0, "max_distance = {} must be >= 0", max_distance);
  // Frozen flags belong to one pass; an extension may lower voxels frozen by an earlier pass.
  for (const std::int64_t v : m_frozen)
    m_state[static_cast<std::size_t>(v)] &= static_cast<std::uint8_t>(~detail::FROZEN);
  m_frozen.clear();
  m_lowered.clear();
  m_queue.clear();
  m_buckets.clear();
  const std::int64_t n = m_grid.voxel_count();
  for (const Seed& seed : seeds) {
    FRAMESIM_CHECK(seed.voxel >= 0 && seed.voxel < n, "seed voxel {} is not in the grid of {} voxels", seed.voxel, n);
    FRAMESIM_CHECK(seed.distance >= 0.0 && std::isfinite(seed.distance), "seed voxel {} has distance {}", seed.voxel,
                   seed.distance);
    if (!(m_slowness[static_cast<std::size_t>(seed.voxel)] > 0.0))
      continue; // outside the object
    if (seed.distance > max_distance || !(seed.distance < m_distance[static_cast<std::size_t>(seed.voxel)]))
      continue;
    lower(seed.voxel, seed.distance, seed.label);
  }
  if (m_method == Method::DIJKSTRA)
    march_dijkstra(max_distance);
  else
    march_fast_marching(max_distance);
}

void Propagator::lower(std::int64_t v, double d, std::int32_t l) {
  const auto i = static_cast<std::size_t>(v);
  if ((m_state[i] & detail::REACHED) == 0) {
    m_state[i] |= detail::REACHED;
    m_reached.push_back(v);
  }
  m_distance[i] = d;
  m_label[i] = l;
  if (m_method == Method::DIJKSTRA) {
    m_state[i] &= static_cast<std::uint8_t>(~detail::SETTLED);
    m_buckets.push(d, v);
  } else {
    m_queue.push(d, v);
  }
  if (m_track_lowered)
    m_lowered.push_back(v);
}

void Propagator::requeue(std::int64_t v) {
  const auto i = static_cast<std::size_t>(v);
  m_state[i] &= static_cast<std::uint8_t>(~detail::SETTLED);
  m_buckets.push(m_distance[i], v);
}

DistanceField propagate(const geometry::VoxelGrid& grid, std::span<const double> slowness, std::span<const Seed> seeds,
                        Method method, double max_distance) {
  Propagator propagator(grid, slowness, method);
  propagator.run(seeds, max_distance);
  return {propagator.distances(), propagator.labels()};
}

} // namespace framesim::distance

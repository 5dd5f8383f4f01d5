/// Propagator::replace_seeds: the incremental update behind fast Lloyd iterations.
#include <algorithm>

#include "framesim/core/error.hpp"
#include "framesim/distance/propagator.hpp"
#include "framesim/distance/propagator_state.hpp"

namespace framesim::distance {

// Why this is exact for Dijkstra: a voxel that keeps its label keeps a distance that is the length of a path
// from a surviving seed, so it is an upper bound of the new distance; the new seeds and the forgotten cells'
// surviving neighbours are queued, and Dijkstra lowers every voxel a shorter path reaches. A forgotten voxel's
// shortest path from a surviving seed enters its cell through such a neighbour, whose value is exact for
// that seed. Fast marching has no such property (an update mixes neighbours of different cells), hence the
// restriction.
void Propagator::replace_seeds(std::span<const std::int32_t> dropped_labels, std::span<const Seed> seeds) {
  FRAMESIM_CHECK(m_method == Method::DIJKSTRA, "replace_seeds needs the Dijkstra method");
  std::int32_t max_label = -1;
  for (const std::int32_t l : dropped_labels) {
    FRAMESIM_CHECK(l >= 0, "dropped label {} must be >= 0", l);
    max_label = std::max(max_label, l);
  }
  std::vector<std::uint8_t> dropped(static_cast<std::size_t>(max_label + 1), 0);
  for (const std::int32_t l : dropped_labels)
    dropped[static_cast<std::size_t>(l)] = 1;

  m_lowered.clear();
  std::vector<std::int64_t> forgotten;
  for (const std::int64_t v : m_reached) {
    const auto i = static_cast<std::size_t>(v);
    const std::int32_t l = m_label[i];
    if (l >= 0 && l <= max_label && dropped[static_cast<std::size_t>(l)] != 0) {
      m_distance[i] = INFINITE_DISTANCE;
      m_label[i] = -1;
      forgotten.push_back(v);
      if (m_track_lowered)
        m_lowered.push_back(v);
    }
  }

  m_buckets.clear();
  const int nx = m_grid.dims.x();
  const int ny = m_grid.dims.y();
  const int nz = m_grid.dims.z();
  for (const std::int64_t v : forgotten) {
    const Eigen::Vector3i c = m_grid.coords(v);
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int a = c.x() + di, b = c.y() + dj, e = c.z() + dk;
          if (a < 0 || a >= nx || b < 0 || b >= ny || e < 0 || e >= nz)
            continue;
          const std::int64_t w = m_grid.index({a, b, e});
          const auto i = static_cast<std::size_t>(w);
          if (m_slowness[i] > 0.0 && m_distance[i] < INFINITE_DISTANCE)
            requeue(w); // a surviving border voxel: propagate from its current value
        }
  }
  for (const Seed& seed : seeds) {
    FRAMESIM_CHECK(seed.voxel >= 0 && seed.voxel < m_grid.voxel_count(), "seed voxel {} is not in the grid",
                   seed.voxel);
    FRAMESIM_CHECK(seed.distance >= 0.0 && seed.distance < INFINITE_DISTANCE, "seed voxel {} has distance {}",
                   seed.voxel, seed.distance);
    if (m_slowness[static_cast<std::size_t>(seed.voxel)] > 0.0 &&
        seed.distance < m_distance[static_cast<std::size_t>(seed.voxel)])
      lower(seed.voxel, seed.distance, seed.label);
  }
  march_dijkstra(INFINITE_DISTANCE);
}

} // namespace framesim::distance

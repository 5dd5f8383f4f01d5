#pragma once
/// Multi-source distance propagation over the inside voxels (Dijkstra or fast marching), with Voronoi labels.
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "framesim/distance/bucket_queue.hpp"
#include "framesim/distance/metric.hpp"
#include "framesim/distance/radix_heap.hpp"
#include "framesim/geometry/voxel_grid.hpp"

namespace framesim::distance {

inline constexpr double INFINITE_DISTANCE = std::numeric_limits<double>::infinity();

/// A source of a propagation: voxel `voxel` starts at `distance` (metres of the metric, >= 0) with `label`.
struct Seed {
  std::int64_t voxel = 0;
  double distance = 0.0;
  std::int32_t label = 0;
};

/// A reusable propagation workspace over one grid and slowness image.
///
/// run() computes, for every inside voxel reachable from the seeds within `max_distance`, the shortest
/// distance to the seed set and the label of the seed it came from (Voronoi cells). Only the voxels touched
/// by the previous run are reset, so many small local propagations on a large grid cost in proportion to
/// their own size. Not thread-safe: use one Propagator per thread.
class Propagator {
public:
  /// @param grid      the voxel grid
  /// @param slowness  #voxels slowness values (Slowness::values); 0 marks an outside voxel; must outlive this
  /// @param method    Dijkstra (26-neighbour) or fast marching (6-neighbour)
  Propagator(const geometry::VoxelGrid& grid, std::span<const double> slowness, Method method);

  /// Clears the previous result (touched voxels only), then propagates from `seeds`.
  /// Voxels farther than `max_distance` are left unreached (distance = INFINITE_DISTANCE, label = -1).
  /// Seeds on outside voxels are ignored. Where several seeds share a voxel the smallest distance wins.
  void run(std::span<const Seed> seeds, double max_distance = INFINITE_DISTANCE);

  /// Keeps the current result and propagates further from `seeds`: a voxel changes only if the new seeds
  /// reach it with a shorter distance (incremental farthest-point insertion, in O(changed voxels)).
  void extend(std::span<const Seed> seeds, double max_distance = INFINITE_DISTANCE);

  /// Replaces some seeds of the current result (Dijkstra only): forgets every voxel whose label is in
  /// `dropped_labels`, then propagates into them from their still-valid neighbours and from `seeds`. After a
  /// run() from a seed set S this equals a fresh run() from (S minus the seeds with a dropped label) plus
  /// `seeds`, up to ties, at the cost of the forgotten cells only (Lloyd iterations where few frames move).
  /// Labels are >= 0; the max_distance of the earlier run() still applies to voxels it left unreached.
  void replace_seeds(std::span<const std::int32_t> dropped_labels, std::span<const Seed> seeds);

  /// Distance of voxel `v` (INFINITE_DISTANCE if unreached or outside).
  [[nodiscard]] double distance(std::int64_t v) const { return m_distance[static_cast<std::size_t>(v)]; }
  /// Label of the seed that reached voxel `v` first (-1 if unreached).
  [[nodiscard]] std::int32_t label(std::int64_t v) const { return m_label[static_cast<std::size_t>(v)]; }
  /// Voxels reached since the last run(), in no particular order, each listed once.
  [[nodiscard]] const std::vector<std::int64_t>& reached() const { return m_reached; }

  /// Makes every later run(), extend() and replace_seeds() list the voxels whose distance it changed (off by
  /// default: the list costs a push per lowering). Farthest-point insertion uses it to rescan only what an
  /// insertion changed.
  void track_lowered(bool on) {
    m_track_lowered = on;
    m_lowered.clear();
  }
  /// With track_lowered(true): the voxels whose distance or label the last extend() or replace_seeds() changed,
  /// in no particular order, possibly more than once. After run() it lists the voxels it reached; those it
  /// reset and did not reach again are not listed.
  [[nodiscard]] const std::vector<std::int64_t>& lowered() const { return m_lowered; }
  /// Full per-voxel arrays (#voxels).
  [[nodiscard]] const std::vector<double>& distances() const { return m_distance; }
  [[nodiscard]] const std::vector<std::int32_t>& labels() const { return m_label; }

  [[nodiscard]] const geometry::VoxelGrid& grid() const { return m_grid; }
  [[nodiscard]] Method method() const { return m_method; }

private:
  /// Lowers voxel `v` to distance `d` with label `l`, records it in m_reached and queues it.
  void lower(std::int64_t v, double d, std::int32_t l);
  /// Queues voxel `v` again at its current distance (replace_seeds: a surviving neighbour of a forgotten cell).
  void requeue(std::int64_t v);
  void march_dijkstra(double max_distance);      // dijkstra.cpp
  void march_fast_marching(double max_distance); // fast_marching.cpp

  geometry::VoxelGrid m_grid;
  std::span<const double> m_slowness;
  Method m_method;
  std::vector<double> m_distance;
  std::vector<std::int32_t> m_label;
  std::vector<std::uint8_t> m_state; // per-voxel flags: REACHED (listed in m_reached), FROZEN (fast marching)
  std::vector<std::int64_t> m_reached;
  std::vector<std::int64_t> m_frozen;  // fast marching: voxels frozen by the current pass
  std::vector<std::int64_t> m_lowered; // with m_track_lowered: voxels changed by the current pass
  bool m_track_lowered = false;
  RadixHeap m_queue;     // fast marching; lazy deletion: an entry is stale when its key > the voxel's distance
  BucketQueue m_buckets; // Dijkstra; an entry is stale when its voxel is SETTLED
};

/// Distance and Voronoi label of every voxel from a seed set (a full, one-shot propagation).
struct DistanceField {
  std::vector<double> distance;    ///< #voxels, metres of the metric; INFINITE_DISTANCE outside or unreached
  std::vector<std::int32_t> label; ///< #voxels, label of the nearest seed; -1 outside or unreached
};

/// One-shot multi-source propagation (see Propagator::run).
DistanceField propagate(const geometry::VoxelGrid& grid, std::span<const double> slowness, std::span<const Seed> seeds,
                        Method method, double max_distance = INFINITE_DISTANCE);

} // namespace framesim::distance

#pragma once
/// A monotone radix heap on quantised distances: the priority queue of the Dijkstra propagations.
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "framesim/core/error.hpp"

namespace framesim::distance {

/// Monotone priority queue whose keys are distances rounded down to a multiple of a resolution δ (Dial's bucket
/// queue, stored as a radix heap over the bucket numbers so that distances of any range cost O(log range)).
///
/// Why it is exact for Dijkstra when δ does not exceed the smallest edge cost c_min: a voxel u popped from bucket
/// k = ⌊d_u/δ⌋ has its shortest path's predecessor p at d_p <= d_u − c_min < (k + 1)δ − δ = kδ, so p was popped
/// from an earlier bucket, was final then and has relaxed u. Every voxel of the smallest non-empty bucket is
/// therefore final, and they may pop in any order. The distances are those of an exact Dijkstra; the label of a
/// voxel that two labels reach at exactly the same distance depends on the (deterministic) pop order.
///
/// Against a radix heap on the doubles' bit patterns, entries whose distances differ only in low mantissa bits
/// share a bucket here instead of being redistributed once per differing bit.
class BucketQueue {
public:
  struct Item {
    std::uint64_t bucket;
    std::int64_t voxel;
  };

  /// @param resolution  δ > 0, at most the smallest edge cost of the propagation
  void set_resolution(double resolution) {
    FRAMESIM_CHECK(resolution > 0.0 && std::isfinite(resolution), "bucket queue resolution {} must be > 0", resolution);
    m_inverse = 1.0 / resolution;
  }

  /// Empties the queue and resets the monotone bound to 0; keeps the allocated memory.
  void clear() {
    for (auto& bucket : m_buckets)
      bucket.clear();
    m_last = 0;
    m_size = 0;
  }
  [[nodiscard]] bool empty() const { return m_size == 0; }
  [[nodiscard]] std::size_t size() const { return m_size; }

  /// The bucket number of a distance, ⌊d/δ⌋ (saturated for distances beyond 2^63 δ).
  [[nodiscard]] std::uint64_t bucket_of_distance(double distance) const {
    const double q = std::floor(distance * m_inverse);
    return q < 9.2e18 ? static_cast<std::uint64_t>(q) : std::uint64_t{1} << 63;
  }

  /// Queues `voxel` at `distance`; precondition: its bucket is >= the last popped one.
  void push(double distance, std::int64_t voxel) {
    const std::uint64_t key = bucket_of_distance(distance);
    FRAMESIM_DCHECK(key >= m_last, "bucket queue key {} below the last popped key {}", key, m_last);
    m_buckets[slot_of(key)].push_back({key, voxel});
    ++m_size;
  }

  /// Removes and returns an item of the smallest bucket; precondition: !empty().
  Item pop() {
    if (m_buckets[0].empty()) {
      std::size_t b = 1;
      while (m_buckets[b].empty())
        ++b;
      std::vector<Item>& bucket = m_buckets[b];
      std::uint64_t smallest = bucket.front().bucket;
      for (const Item& e : bucket)
        smallest = e.bucket < smallest ? e.bucket : smallest;
      m_last = smallest;
      for (const Item& e : bucket)
        m_buckets[slot_of(e.bucket)].push_back(e);
      bucket.clear();
    }
    const Item e = m_buckets[0].back();
    m_buckets[0].pop_back();
    --m_size;
    return e;
  }

private:
  [[nodiscard]] std::size_t slot_of(std::uint64_t key) const {
    return key == m_last ? 0 : static_cast<std::size_t>(64 - std::countl_zero(key ^ m_last));
  }

  std::array<std::vector<Item>, 65> m_buckets;
  std::uint64_t m_last = 0;
  std::size_t m_size = 0;
  double m_inverse = 1.0;
};

} // namespace framesim::distance

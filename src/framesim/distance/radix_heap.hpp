#pragma once
/// A monotone radix heap on non-negative double keys: the priority queue of the distance propagations.
#include <array>
#include <bit>
#include <cstdint>
#include <vector>

#include "framesim/core/error.hpp"

namespace framesim::distance {

/// Monotone priority queue (Ahuja, Mehlhorn, Orlin & Tarjan 1990) for Dijkstra-like propagations, where every
/// key pushed is >= the last key popped. Keys are non-negative doubles, whose IEEE bit patterns order like
/// unsigned integers; bucket b holds keys whose highest bit differing from the last popped key is bit b-1.
/// Push is O(1); an entry moves to lower buckets at most 64 times over its life. Much faster than a binary
/// heap on big grids, whose fronts do not fit in cache. Equal keys pop in an unspecified but deterministic order.
class RadixHeap {
public:
  struct Item {
    double distance;
    std::int64_t voxel;
  };

  /// Empties the heap and resets the monotone bound to 0; keeps the allocated memory.
  void clear() {
    for (auto& bucket : m_buckets)
      bucket.clear();
    m_last = 0;
    m_size = 0;
  }
  [[nodiscard]] bool empty() const { return m_size == 0; }
  [[nodiscard]] std::size_t size() const { return m_size; }

  /// Queues `voxel` with key `distance`; precondition: distance >= the last popped key (and >= 0).
  void push(double distance, std::int64_t voxel) {
    const std::uint64_t key = std::bit_cast<std::uint64_t>(distance + 0.0); // + 0.0 maps -0 to +0
    FRAMESIM_DCHECK(key >= m_last, "radix heap key {} below the last popped key {}", distance,
                    std::bit_cast<double>(m_last));
    m_buckets[bucket_of(key)].push_back({key, voxel});
    ++m_size;
  }

  /// Removes and returns an item with the smallest key; precondition: !empty().
  Item pop() {
    if (m_buckets[0].empty()) {
      std::size_t b = 1;
      while (m_buckets[b].empty())
        ++b;
      std::vector<Entry>& bucket = m_buckets[b];
      std::uint64_t smallest = bucket.front().key;
      for (const Entry& e : bucket)
        smallest = e.key < smallest ? e.key : smallest;
      m_last = smallest;
      for (const Entry& e : bucket)
        m_buckets[bucket_of(e.key)].push_back(e);
      bucket.clear();
    }
    const Entry e = m_buckets[0].back();
    m_buckets[0].pop_back();
    --m_size;
    return {std::bit_cast<double>(e.key), e.voxel};
  }

private:
  struct Entry {
    std::uint64_t key;
    std::int64_t voxel;
  };
  [[nodiscard]] std::size_t bucket_of(std::uint64_t key) const {
    return key == m_last ? 0 : static_cast<std::size_t>(64 - std::countl_zero(key ^ m_last));
  }

  std::array<std::vector<Entry>, 65> m_buckets;
  std::uint64_t m_last = 0;
  std::size_t m_size = 0;
};

} // namespace framesim::distance

#pragma once
/// Insertion into a fixed-size list of (frame, weight) kept sorted by decreasing weight.
#include <cstdint>
#include <span>

namespace framesim::shape_functions {

/// Inserts (frame, weight) into the k-slot list (`frames`, `weights`), sorted by decreasing weight, where unused
/// slots hold frame -1. The smallest entry falls off when the list is full and `weight` is larger; ties keep
/// the lower frame index first so the result does not depend on insertion order.
/// Precondition: `frame` is not already in the list; frames.size() == weights.size().
inline void insert_top_k(std::span<std::int32_t> frames, std::span<double> weights, std::int32_t frame, double weight) {
  const std::size_t k = frames.size();
  auto before = [&](std::size_t s) {
    // true when the new entry ranks before slot s
    if (frames[s] < 0)
      return true;
    return weight > weights[s] || (weight == weights[s] && frame < frames[s]);
  };
  std::size_t pos = 0;
  while (pos < k && !before(pos))
    ++pos;
  if (pos == k)
    return;
  for (std::size_t s = k - 1; s > pos; --s) {
    frames[s] = frames[s - 1];
    weights[s] = weights[s - 1];
  }
  frames[pos] = frame;
  weights[pos] = weight;
}

} // namespace framesim::shape_functions

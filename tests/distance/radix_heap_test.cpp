#include <algorithm>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "framesim/distance/radix_heap.hpp"

namespace framesim::distance {
namespace {

TEST(DistanceRadixHeap, PopsInNonDecreasingOrderUnderMonotonePushes) {
  // Seed printed for reproduction (docs/conventions.md: randomised tests print their seed).
  const std::uint64_t seed = 12345;
  std::cout << "seed " << seed << "\n";
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> step(0.0, 2.0);
  RadixHeap heap;
  std::vector<double> pushed;
  for (int i = 0; i < 50; ++i) {
    const double d = step(rng) * 10;
    heap.push(d, i);
    pushed.push_back(d);
  }
  heap.push(0.0, -1);
  pushed.push_back(0.0);
  std::vector<double> popped;
  double last = 0.0;
  std::int64_t next = 1000;
  while (!heap.empty()) {
    const RadixHeap::Item item = heap.pop();
    EXPECT_GE(item.distance, last);
    last = item.distance;
    popped.push_back(item.distance);
    if (next < 1500) { // Dijkstra-like: push keys above the last popped one, some equal to it
      for (int k = 0; k < 2; ++k) {
        const double d = k == 0 ? last : last + step(rng);
        heap.push(d, next++);
        pushed.push_back(d);
      }
    }
  }
  std::sort(pushed.begin(), pushed.end());
  EXPECT_EQ(popped, pushed);
}

TEST(DistanceRadixHeap, ClearResetsTheMonotoneBound) {
  RadixHeap heap;
  heap.push(5.0, 1);
  EXPECT_EQ(heap.pop().voxel, 1);
  heap.clear();
  heap.push(1.0, 2);
  heap.push(-0.0, 3); // -0 is 0
  EXPECT_EQ(heap.size(), 2u);
  EXPECT_EQ(heap.pop().voxel, 3);
  EXPECT_EQ(heap.pop().voxel, 2);
  EXPECT_TRUE(heap.empty());
}

} // namespace
} // namespace framesim::distance

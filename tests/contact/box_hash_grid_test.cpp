// BoxHashGrid: queries agree with a brute-force scan for small, large and huge boxes (the cell-size doubling and
// the scan fallback).
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>

#include "framesim/contact/box_hash_grid.hpp"
#include "framesim/core/error.hpp"

namespace framesim::contact {
namespace {

Eigen::AlignedBox3d random_box(std::mt19937& rng, double size) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3d lo(u(rng), u(rng), u(rng));
  const Eigen::Vector3d extent(size * u(rng), size * u(rng), size * u(rng));
  return {lo, lo + extent};
}

std::vector<std::int32_t> brute_force(const std::vector<Eigen::AlignedBox3d>& boxes, const Eigen::AlignedBox3d& box) {
  std::vector<std::int32_t> out;
  for (std::size_t b = 0; b < boxes.size(); ++b)
    if (boxes[b].intersects(box))
      out.push_back(static_cast<std::int32_t>(b));
  return out;
}

TEST(BoxHashGrid, QueriesMatchBruteForce) {
  const std::uint32_t seed = 77;
  SCOPED_TRACE(seed);
  std::mt19937 rng(seed);
  std::vector<Eigen::AlignedBox3d> boxes;
  for (int i = 0; i < 500; ++i)
    boxes.push_back(random_box(rng, 0.05));
  for (int i = 0; i < 3; ++i)
    boxes.push_back(random_box(rng, 50.0)); // a few huge boxes: the cell size doubles
  boxes.push_back({Eigen::Vector3d(0.5, 0.5, 0.5), Eigen::Vector3d(0.5, 0.5, 0.5)}); // a point
  const BoxHashGrid grid(boxes, 1e-3);
  EXPECT_EQ(grid.size(), boxes.size());
  std::vector<std::int32_t> found;
  for (const double size : {0.0, 0.01, 0.3, 5.0}) // 5: more cells than the grid holds (the scan)
    for (int q = 0; q < 200; ++q) {
      const Eigen::AlignedBox3d box = random_box(rng, size);
      found.assign(1, -7); // query appends
      grid.query(box, found);
      const std::vector<std::int32_t> expected = brute_force(boxes, box);
      ASSERT_EQ(found.size(), expected.size() + 1) << size;
      EXPECT_TRUE(std::equal(expected.begin(), expected.end(), found.begin() + 1)) << size;
    }
}

TEST(BoxHashGrid, EmptyGridsAnswerNothingAndBadBoxesAreRejected) {
  const BoxHashGrid empty({}, 0.1);
  std::vector<std::int32_t> found;
  empty.query({Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones()}, found);
  EXPECT_TRUE(found.empty());
  const Eigen::Vector3d nan = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  EXPECT_THROW(BoxHashGrid({{nan, nan}}, 0.1), InternalError);
  EXPECT_THROW(BoxHashGrid({}, 0.0), InternalError);
}

} // namespace
} // namespace framesim::contact

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "framesim/scenefile/edit_distance.hpp"

using framesim::scenefile::closest_match;
using framesim::scenefile::edit_distance;

TEST(SceneEditDistance, Levenshtein) {
  EXPECT_EQ(edit_distance("", ""), 0u);
  EXPECT_EQ(edit_distance("abc", ""), 3u);
  EXPECT_EQ(edit_distance("cout", "count"), 1u);
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);
  EXPECT_EQ(edit_distance("center", "centre"), 2u);
}

TEST(SceneEditDistance, ClosestMatchOnlyForPlausibleTypos) {
  const std::vector<std::string> keys = {"count", "user", "placement", "metric"};
  EXPECT_EQ(closest_match("cout", keys), std::optional<std::string>("count"));
  EXPECT_EQ(closest_match("metirc", keys), std::optional<std::string>("metric"));
  EXPECT_EQ(closest_match("zzzzzzzz", keys), std::nullopt);
}

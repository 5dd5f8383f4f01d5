#include <gtest/gtest.h>

#include "framesim/core/tensor_layout.hpp"

TEST(TensorLayout, FlattenIsRowMajorAndInvertible) {
  Eigen::Matrix3d M;
  M << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  const framesim::Vector9d v = framesim::flatten(M);
  for (int i = 0; i < 9; ++i)
    EXPECT_EQ(v[i], i + 1);
  EXPECT_EQ(framesim::unflatten(v), M);
}

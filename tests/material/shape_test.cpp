#include <gtest/gtest.h>

#include "framesim/material/shape.hpp"

using framesim::material::Box;
using framesim::material::Cylinder;
using framesim::material::Shape;
using framesim::material::Sphere;

TEST(MaterialShapeGeometry, BoxIsClosed) {
  const Shape s = Box{{0, 0, 0}, {1, 2, 3}};
  EXPECT_TRUE(s.contains({0.5, 1, 1.5}));
  EXPECT_TRUE(s.contains({1, 2, 3}));
  EXPECT_FALSE(s.contains({1.01, 1, 1}));
  EXPECT_EQ(s.type_name(), "box");
  EXPECT_TRUE(s.bounding_box().isApprox(Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 2, 3))));
}

TEST(MaterialShapeGeometry, Sphere) {
  const Shape s = Sphere{{1, 1, 1}, 0.5};
  EXPECT_TRUE(s.contains({1.4, 1, 1}));
  EXPECT_FALSE(s.contains({1.4, 1.4, 1}));
  EXPECT_EQ(s.bounding_box().min(), Eigen::Vector3d(0.5, 0.5, 0.5));
  EXPECT_EQ(s.bounding_box().max(), Eigen::Vector3d(1.5, 1.5, 1.5));
}

TEST(MaterialShapeGeometry, ObliqueCylinder) {
  const Eigen::Vector3d a(0, 0, 0);
  const Eigen::Vector3d b(1, 1, 0);
  const Shape s = Cylinder{a, b, 0.1};
  const Eigen::Vector3d across = Eigen::Vector3d(1, -1, 0).normalized();
  EXPECT_TRUE(s.contains({0.5, 0.5, 0}));
  EXPECT_TRUE(s.contains(Eigen::Vector3d(0.5, 0.5, 0) + 0.09 * across));
  EXPECT_FALSE(s.contains(Eigen::Vector3d(0.5, 0.5, 0) + 0.11 * across));
  EXPECT_TRUE(s.contains({0, 0, 0.09}));       // on the end cap
  EXPECT_FALSE(s.contains({-0.05, -0.05, 0})); // behind the end cap at a
  EXPECT_FALSE(s.contains({1.05, 1.05, 0}));   // beyond the end cap at b
  // Tight box: the end disks have normal (1,1,0)/√2, so they extend 0.1/√2 along x and y and 0.1 along z.
  const auto box = s.bounding_box();
  const double e = 0.1 / std::sqrt(2.0);
  EXPECT_TRUE(box.min().isApprox(Eigen::Vector3d(-e, -e, -0.1)));
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3d(1 + e, 1 + e, 0.1)));
}

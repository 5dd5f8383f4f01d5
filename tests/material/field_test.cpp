#include <cmath>

#include <gtest/gtest.h>

#include "framesim/core/error.hpp"
#include "framesim/material/field.hpp"

using framesim::material::Interpolation;
using framesim::material::ScalarField;

TEST(MaterialField, ConstantIsTheSameEverywhere) {
  const auto f = ScalarField::constant(3.5);
  EXPECT_TRUE(f.is_constant());
  EXPECT_EQ(f.at({0, 0, 0}), 3.5);
  EXPECT_EQ(f.at({-7, 100, 2}), 3.5);
}

TEST(MaterialField, LinearRampInterpolatesAndClamps) {
  const auto f = ScalarField::ramp(1, 0.0, 2.0, 10.0, 30.0, Interpolation::LINEAR);
  EXPECT_DOUBLE_EQ(f.at({5, 0.5, 5}), 15.0);
  EXPECT_DOUBLE_EQ(f.at({0, 1.0, 0}), 20.0);
  EXPECT_EQ(f.at({0, -1.0, 0}), 10.0); // clamped below start
  EXPECT_EQ(f.at({0, 9.0, 0}), 30.0);  // clamped beyond end
}

TEST(MaterialField, LogRampIsGeometric) {
  const auto f = ScalarField::ramp(0, 0.0, 1.0, 1e4, 1e6, Interpolation::LOG);
  EXPECT_NEAR(f.at({0.5, 0, 0}), 1e5, 1e5 * 1e-12); // geometric mean
  EXPECT_NEAR(f.at({0.25, 0, 0}), 1e4 * std::sqrt(10.0), 1e-8);
  EXPECT_EQ(f.at({-1, 0, 0}), 1e4);
  EXPECT_EQ(f.at({2, 0, 0}), 1e6);
}

TEST(MaterialField, DecreasingRampAndReversedPositions) {
  // start > end is allowed: the ramp runs towards -axis.
  const auto f = ScalarField::ramp(2, 1.0, 0.0, 0.4, 0.2, Interpolation::LINEAR);
  EXPECT_DOUBLE_EQ(f.at({0, 0, 0.75}), 0.35);
  EXPECT_EQ(f.at({0, 0, 2.0}), 0.4);
  EXPECT_EQ(f.at({0, 0, -2.0}), 0.2);
}

TEST(MaterialField, LogRampRejectsNonPositiveValues) {
  EXPECT_THROW((void)ScalarField::ramp(0, 0.0, 1.0, 0.0, 1.0, Interpolation::LOG), framesim::InternalError);
}

TEST(MaterialField, InterpolationNamesRoundTrip) {
  for (auto i : {Interpolation::LINEAR, Interpolation::LOG}) {
    Interpolation parsed = Interpolation::LINEAR;
    ASSERT_TRUE(framesim::material::parse_interpolation(framesim::material::to_string(i), parsed));
    EXPECT_EQ(parsed, i);
  }
  Interpolation out = Interpolation::LINEAR;
  EXPECT_FALSE(framesim::material::parse_interpolation("cubic", out));
}

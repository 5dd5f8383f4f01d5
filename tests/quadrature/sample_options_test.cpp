// Scene names of the sample modes and the InputErrors of bad options.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "framesim/core/error.hpp"
#include "framesim/core/parse_name.hpp"
#include "framesim/quadrature/build_samples.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"
#include "shape_functions/shape_test_scenes.hpp"

namespace framesim {
namespace {

using quadrature::SampleMode;

TEST(SampleOptions, ModeNamesRoundTrip) {
  // The scene reader looks the names up with parse_name over the modes.
  constexpr SampleMode ALL[] = {SampleMode::VOXEL, SampleMode::REGION, SampleMode::ELASTON};
  for (SampleMode m : ALL) {
    SampleMode parsed = SampleMode::VOXEL;
    ASSERT_TRUE(parse_name<SampleMode>(quadrature::to_string(m), ALL, parsed));
    EXPECT_EQ(parsed, m);
  }
  EXPECT_EQ(quadrature::to_string(SampleMode::ELASTON), "elaston");
  SampleMode out = SampleMode::REGION;
  EXPECT_FALSE(parse_name<SampleMode>("elastons", ALL, out));
  EXPECT_FALSE(parse_name<SampleMode>("", ALL, out));
  EXPECT_EQ(out, SampleMode::REGION);
}

void expect_input_error(const quadrature::SampleOptions& options, const std::string& needle) {
  try {
    quadrature::validate(options);
    FAIL() << "no InputError for " << needle;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(options.where), std::string::npos) << e.what();
  }
}

TEST(SampleOptions, BadValuesThrowInputErrorNamingTheKey) {
  quadrature::SampleOptions o;
  o.where = "scene.json: /samples";
  quadrature::validate(o);
  auto bad = o;
  bad.target_count = -1;
  expect_input_error(bad, "target_count = -1");
  bad = o;
  bad.lloyd_iterations = -3;
  expect_input_error(bad, "lloyd_iterations = -3");
  bad = o;
  bad.fit_order = 3;
  expect_input_error(bad, "fit_order = 3");
  bad.fit_order = 0;
  expect_input_error(bad, "fit_order = 0");
  bad = o;
  bad.linear_tolerance = std::numeric_limits<double>::quiet_NaN();
  expect_input_error(bad, "linear_tolerance");
  bad.linear_tolerance = -1e-3;
  expect_input_error(bad, "linear_tolerance");
}

TEST(SampleOptions, BuildSamplesRejectsNegativeTarget) {
  const auto m = testing::bar(
      6, 1, 1, 0.01, [](int) { return 1e5; }, [](int) { return 0; });
  const std::vector<placement::Frame> frames = {testing::column_frame(m, 0), testing::column_frame(m, 5)};
  const auto sf = shape_functions::build_shape_functions(m, frames, {});
  quadrature::SampleOptions o;
  o.mode = SampleMode::ELASTON;
  o.target_count = -5;
  EXPECT_THROW(quadrature::build_samples(m, sf, o), InputError);
  o.target_count = 5;
  EXPECT_NO_THROW(quadrature::build_samples(m, sf, o));
}

} // namespace
} // namespace framesim

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "framesim/core/error.hpp"
#include "framesim/io/line_plot.hpp"
#include "framesim/io/png_reader.hpp"
#include "support/paths.hpp"

namespace framesim::io {
namespace {

constexpr Rgb RED = {255, 0, 0};
constexpr Rgb WHITE = {255, 255, 255};

PlotSeries series(std::string label, std::vector<double> x, std::vector<double> y) {
  PlotSeries s;
  s.label = std::move(label);
  s.x = std::move(x);
  s.y = std::move(y);
  return s;
}

/// The message of the InputError `f` throws ("" and a test failure when it throws none).
std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return "";
}

TEST(LinePlot, ImageHasTheRequestedSize) {
  const std::vector<PlotSeries> s = {series("a", {0, 1, 2}, {1, 3, 2})};
  PlotAxes axes;
  axes.width = 640;
  axes.height = 360;
  const RasterImage image = render_line_plot(s, axes);
  EXPECT_EQ(image.width, 640);
  EXPECT_EQ(image.height, 360);
  EXPECT_EQ(image.channels, 3);
  EXPECT_EQ(image.pixels.size(), std::size_t{640} * 360 * 3);
}

TEST(LinePlot, BackgroundIsWhiteAwayFromData) {
  const std::vector<PlotSeries> s = {series("a", {0, 1, 2}, {1, 3, 2})};
  PlotAxes axes;
  axes.title = "title";
  axes.x_label = "x [m]";
  axes.y_label = "u [m]";
  const RasterImage image = render_line_plot(s, axes);
  EXPECT_EQ(image.at(1, 1), WHITE);
  EXPECT_EQ(image.at(image.width - 2, 1), WHITE);
  EXPECT_EQ(image.at(image.width - 2, image.height - 2), WHITE);
  // Inside the plot area, far from the data, between grid lines: still white.
  const PlotLayout layout = line_plot_layout(s, axes);
  const int x = static_cast<int>(layout.pixel_x(1.5));
  const int y = static_cast<int>(layout.pixel_y(1.1));
  EXPECT_EQ(image.at(x + 2, y), WHITE);
}

TEST(LinePlot, HorizontalSeriesIsDrawnOnItsRow) {
  PlotSeries s = series("flat", {0.0, 0.25, 0.5, 0.75, 1.0}, {0.5, 0.5, 0.5, 0.5, 0.5});
  s.colour = RED;
  s.markers = false;
  const std::vector<PlotSeries> all = {s};
  const PlotAxes axes;
  const PlotLayout layout = line_plot_layout(all, axes);
  EXPECT_LT(layout.y_lo, 0.5); // all values equal: still a proper range around them
  EXPECT_GT(layout.y_hi, 0.5);
  const RasterImage image = render_line_plot(all, axes);
  const int row = static_cast<int>(std::floor(layout.pixel_y(0.5)));
  const int first = static_cast<int>(layout.pixel_x(0.0));
  const int last = static_cast<int>(layout.pixel_x(1.0));
  int red = 0;
  for (int x = first; x <= last; ++x)
    red += image.at(x, row) == RED ? 1 : 0;
  EXPECT_GT(red, 0.95 * (last - first + 1)); // (tick marks may cover a few pixels)
  const int x = static_cast<int>(layout.pixel_x(0.6));
  EXPECT_EQ(image.at(x, row), RED);
  EXPECT_NE(image.at(x, row - 6), RED); // 2 px wide: nothing red a few rows away
  EXPECT_NE(image.at(x, row + 6), RED);
}

TEST(LinePlot, LogAxisSpacesDecadesEqually) {
  PlotSeries s = series("error", {1, 2, 3, 4}, {1e-3, 1e-2, 1e-1, 1.0});
  s.colour = RED;
  s.line = false;
  const std::vector<PlotSeries> all = {s};
  PlotAxes axes;
  axes.log_y = true;
  const PlotLayout layout = line_plot_layout(all, axes);
  const double d1 = layout.pixel_y(1e-3) - layout.pixel_y(1e-2);
  const double d2 = layout.pixel_y(1e-2) - layout.pixel_y(1e-1);
  const double d3 = layout.pixel_y(1e-1) - layout.pixel_y(1.0);
  EXPECT_GT(d1, 50.0);
  EXPECT_NEAR(d1, d2, 1e-9 * d1);
  EXPECT_NEAR(d2, d3, 1e-9 * d1);

  // The markers are drawn on those rows, so their rows are equally spaced to the pixel.
  const RasterImage image = render_line_plot(all, axes);
  std::vector<int> rows;
  for (std::size_t j = 0; j < s.x.size(); ++j) {
    const int x = static_cast<int>(std::floor(layout.pixel_x(s.x[j])));
    const int y = static_cast<int>(std::floor(layout.pixel_y(s.y[j])));
    EXPECT_EQ(image.at(x, y), RED) << "point " << j;
    rows.push_back(y);
  }
  for (std::size_t j = 2; j < rows.size(); ++j)
    EXPECT_NEAR(rows[j - 2] - rows[j - 1], rows[j - 1] - rows[j], 1);

  std::vector<std::string> labels;
  for (const PlotTick& t : layout.y_ticks)
    if (!t.label.empty())
      labels.push_back(t.label);
  EXPECT_EQ(labels, (std::vector<std::string>{"0.001", "0.01", "0.1", "1"}));
  int minors = 0;
  for (const PlotTick& t : layout.y_ticks)
    minors += t.major ? 0 : 1;
  EXPECT_GE(minors, 3 * 8); // 2..9 in each of the three full decades
}

TEST(LinePlotTicks, LinearTicksUseOneTwoFiveSteps) {
  const std::vector<PlotSeries> s = {series("a", {-3.7, 12.2}, {0.0013, 0.0041})};
  const PlotLayout layout = line_plot_layout(s, PlotAxes{});
  for (const auto* ticks : {&layout.x_ticks, &layout.y_ticks}) {
    ASSERT_GE(ticks->size(), 3u);
    ASSERT_LE(ticks->size(), 12u);
    const double step = (*ticks)[1].value - (*ticks)[0].value;
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    EXPECT_TRUE(std::abs(mantissa - 1) < 1e-6 || std::abs(mantissa - 2) < 1e-6 || std::abs(mantissa - 5) < 1e-6)
        << step;
    for (const PlotTick& t : *ticks) {
      EXPECT_NEAR(std::remainder(t.value, step), 0.0, 1e-9 * step);
      EXPECT_FALSE(t.label.empty());
    }
  }
  EXPECT_LE(layout.x_lo, -3.7);
  EXPECT_GE(layout.x_hi, 12.2);
  for (const PlotTick& t : layout.y_ticks) // 0.001-ish values: fixed notation without float noise
    EXPECT_LE(t.label.size(), 6u) << t.label;
}

TEST(LinePlotTicks, WideLogRangeUsesScientificLabels) {
  const std::vector<PlotSeries> s = {series("a", {10, 100, 1000, 10000}, {1e-9, 1e-7, 1e-5, 1e-3})};
  PlotAxes axes;
  axes.log_x = true;
  axes.log_y = true;
  const PlotLayout layout = line_plot_layout(s, axes);
  std::vector<std::string> y;
  for (const PlotTick& t : layout.y_ticks)
    if (!t.label.empty())
      y.push_back(t.label);
  ASSERT_FALSE(y.empty());
  EXPECT_EQ(y.front(), "1e-9");
  EXPECT_EQ(y.back(), "1e-3");
  std::vector<std::string> x;
  for (const PlotTick& t : layout.x_ticks)
    if (!t.label.empty())
      x.push_back(t.label);
  EXPECT_EQ(x, (std::vector<std::string>{"10", "100", "1000", "10000"}));
}

TEST(LinePlotTicks, NarrowLogRangeStillGetsLabels) {
  const std::vector<PlotSeries> s = {series("a", {2e-3, 3e-3, 7e-3}, {5.0, 5.0, 5.0})};
  PlotAxes axes;
  axes.log_x = true;
  axes.log_y = true;
  const PlotLayout layout = line_plot_layout(s, axes);
  int labelled = 0;
  for (const PlotTick& t : layout.x_ticks)
    labelled += t.label.empty() ? 0 : 1;
  EXPECT_GE(labelled, 2);
  EXPECT_LT(layout.y_lo, 5.0); // constant on a log axis: a decade either side
  EXPECT_NEAR(layout.y_hi / layout.y_lo, 100.0, 1e-9);
}

TEST(LinePlot, UserRangeOverridesAndClips) {
  const std::vector<PlotSeries> s = {series("a", {0, 10}, {-5, 5})};
  PlotAxes axes;
  axes.x_min = 2.0;
  axes.x_max = 4.0;
  axes.y_min = 0.0;
  const PlotLayout layout = line_plot_layout(s, axes);
  EXPECT_DOUBLE_EQ(layout.x_lo, 2.0);
  EXPECT_DOUBLE_EQ(layout.x_hi, 4.0);
  EXPECT_DOUBLE_EQ(layout.y_lo, 0.0);
  EXPECT_GT(layout.y_hi, 5.0);
  const RasterImage image = render_line_plot(s, axes); // the line runs far outside: clipped, no crash
  EXPECT_EQ(image.width, axes.width);
}

TEST(LinePlot, LegendAvoidsDataInTheTopRightCorner) {
  PlotSeries rising = series("rising", {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10}, {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10});
  rising.colour = RED;
  PlotSeries cluster = series("cluster", {8.5, 9, 9.5, 10}, {10, 9.5, 9, 8.5});
  cluster.line = false;
  const std::vector<PlotSeries> up = {rising, cluster};
  const PlotLayout layout = line_plot_layout(up, PlotAxes{});
  EXPECT_EQ(layout.legend_corner, LegendCorner::TOP_LEFT);
  for (const PlotSeries& s : up)
    for (std::size_t j = 0; j < s.x.size(); ++j)
      EXPECT_FALSE(
          layout.legend.contains(static_cast<int>(layout.pixel_x(s.x[j])), static_cast<int>(layout.pixel_y(s.y[j]))))
          << s.label << " point " << j;
  const RasterImage image = render_line_plot(up, PlotAxes{});
  EXPECT_EQ(image.at(static_cast<int>(layout.pixel_x(10)), static_cast<int>(layout.pixel_y(10))), RED);

  // Falling data leaves the top right free, the preferred corner.
  const std::vector<PlotSeries> down = {series("falling", {0, 5, 10}, {10, 5, 0})};
  EXPECT_EQ(line_plot_layout(down, PlotAxes{}).legend_corner, LegendCorner::TOP_RIGHT);
  // No labels, no legend.
  const std::vector<PlotSeries> unlabelled = {series("", {0, 1}, {0, 1})};
  EXPECT_EQ(line_plot_layout(unlabelled, PlotAxes{}).legend_corner, LegendCorner::NONE);
}

TEST(LinePlot, DashedLinesHaveGaps) {
  PlotSeries s = series("dashed", {0, 1}, {0.5, 0.5});
  s.colour = RED;
  s.markers = false;
  s.dashed = true;
  std::vector<PlotSeries> all = {s};
  const PlotLayout layout = line_plot_layout(all, PlotAxes{});
  const RasterImage image = render_line_plot(all, PlotAxes{});
  const int row = static_cast<int>(std::floor(layout.pixel_y(0.5)));
  const int first = static_cast<int>(layout.pixel_x(0.0)) + 20;
  const int last = static_cast<int>(layout.pixel_x(1.0)) - 20;
  int red = 0;
  for (int x = first; x <= last; ++x)
    red += image.at(x, row) == RED ? 1 : 0;
  const double fraction = red / (last - first + 1.0);
  EXPECT_GT(fraction, 0.3);
  EXPECT_LT(fraction, 0.8);
}

TEST(LinePlot, ManySeriesGetDistinctColours) {
  for (std::size_t i = 0; i < 10; ++i)
    for (std::size_t j = i + 1; j < 10; ++j)
      EXPECT_NE(plot_colour(i), plot_colour(j));
  EXPECT_EQ(plot_colour(3), plot_colour(13));
  std::vector<PlotSeries> all;
  for (int i = 0; i < 12; ++i)
    all.push_back(series(fmt::format("s{}", i), {1, 2, 3}, {1.0 * i, i + 1.0, i + 0.5}));
  const RasterImage image = render_line_plot(all, PlotAxes{});
  EXPECT_EQ(image.width, 900);
}

TEST(LinePlotErrors, BadInputThrowsNamingTheSeries) {
  const PlotAxes axes;
  EXPECT_NE(input_error([&] { (void)render_line_plot({}, axes); }).find("no series"), std::string::npos);

  const std::vector<PlotSeries> mismatch = {series("ok", {1}, {1}), series("mismatched", {1, 2, 3}, {1, 2})};
  EXPECT_NE(input_error([&] { (void)render_line_plot(mismatch, axes); }).find("mismatched"), std::string::npos);

  const std::vector<PlotSeries> empty = {series("hollow", {}, {})};
  EXPECT_NE(input_error([&] { (void)render_line_plot(empty, axes); }).find("hollow"), std::string::npos);

  for (double bad : {std::nan(""), std::numeric_limits<double>::infinity()}) {
    const std::vector<PlotSeries> nonfinite = {series("broken", {1, 2, 3}, {1, bad, 3})};
    const std::string message = input_error([&] { (void)render_line_plot(nonfinite, axes); });
    EXPECT_NE(message.find("broken"), std::string::npos) << message;
    EXPECT_NE(message.find("y[1]"), std::string::npos) << message;
  }

  const std::vector<PlotSeries> negative = {series("signed", {1, 2, 3}, {1, -2, 3})};
  PlotAxes log_y;
  log_y.log_y = true;
  const std::string message = input_error([&] { (void)render_line_plot(negative, log_y); });
  EXPECT_NE(message.find("signed"), std::string::npos) << message;
  EXPECT_NE(message.find("logarithmic"), std::string::npos) << message;
  const std::vector<PlotSeries> zero_x = {series("origin", {0, 1}, {1, 2})};
  PlotAxes log_x;
  log_x.log_x = true;
  EXPECT_NE(input_error([&] { (void)render_line_plot(zero_x, log_x); }).find("origin"), std::string::npos);
}

TEST(LinePlotErrors, BadAxesThrow) {
  const std::vector<PlotSeries> s = {series("a", {1, 2}, {1, 2})};
  for (int size : {199, 4001, 0}) {
    PlotAxes axes;
    axes.width = size;
    EXPECT_NE(input_error([&] { (void)render_line_plot(s, axes); }).find("width"), std::string::npos);
    axes.width = 900;
    axes.height = size;
    EXPECT_NE(input_error([&] { (void)render_line_plot(s, axes); }).find("height"), std::string::npos);
  }
  PlotAxes small;
  small.width = 200;
  small.height = 200;
  small.title = "a long title that does not fit";
  small.x_label = "x";
  small.y_label = "y";
  EXPECT_EQ(render_line_plot(s, small).width, 200);

  PlotAxes reversed;
  reversed.x_min = 3.0;
  reversed.x_max = 1.0;
  EXPECT_THROW((void)render_line_plot(s, reversed), InputError);
  PlotAxes log_bound;
  log_bound.log_y = true;
  log_bound.y_min = 0.0;
  EXPECT_THROW((void)render_line_plot(s, log_bound), InputError);
  PlotAxes nan_bound;
  nan_bound.y_max = std::nan("");
  EXPECT_THROW((void)render_line_plot(s, nan_bound), InputError);
}

TEST(LinePlot, WritesAReadablePng) {
  const std::vector<PlotSeries> s = {series("model A", {0, 0.5, 1}, {0, -0.002, -0.004}),
                                     series("model B", {0, 0.5, 1}, {0, -0.0021, -0.0039})};
  PlotAxes axes;
  axes.title = "centre-line displacement";
  axes.x_label = "x [m]";
  axes.y_label = "u_z [m]";
  axes.width = 480;
  axes.height = 320;
  const auto path = framesim::testing::fresh_temp_dir() / "plot.png";
  write_line_plot(path, s, axes);
  const RasterImage back = read_png(path);
  EXPECT_EQ(back.width, 480);
  EXPECT_EQ(back.height, 320);
  const RasterImage image = render_line_plot(s, axes);
  EXPECT_EQ(back.channels, image.channels);
  EXPECT_EQ(back.pixels, image.pixels);
}

} // namespace
} // namespace framesim::io

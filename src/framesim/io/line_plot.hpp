#pragma once
/// Line plots (x–y series on linear or log axes) rendered to pictures, for validation reports: displacement
/// along a centre line against position, error against the number of frames or samples.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "framesim/io/raster_image.hpp"
#include "framesim/io/rgb.hpp"

namespace framesim::io {

/// One data series: points (x[i], y[i]) joined in the order given (never sorted).
struct PlotSeries {
  std::string label;         ///< legend text; also names the series in error messages
  std::vector<double> x;     ///< abscissae, any unit; finite, > 0 on a log x axis
  std::vector<double> y;     ///< ordinates, same count as x; finite, > 0 on a log y axis
  std::optional<Rgb> colour; ///< default: plot_colour(index of the series)
  bool line = true;          ///< join consecutive points with a 2 px anti-aliased line
  bool markers = true;       ///< draw a marker at every point (circle, square, diamond, triangle by series index)
  bool dashed = false;       ///< dash the line
};

/// Axes, labels and picture size of a line plot.
struct PlotAxes {
  std::string title;   ///< drawn centred above the plot; may be empty
  std::string x_label; ///< below the x tick labels, e.g. "x [m]"; may be empty
  std::string y_label; ///< left of the y tick labels, drawn bottom to top; may be empty
  bool log_x = false;  ///< logarithmic x axis (decades equally spaced)
  bool log_y = false;  ///< logarithmic y axis
  int width = 900;     ///< picture size in pixels, 200..4000 each
  int height = 600;
  std::optional<double> x_min; ///< shown range; each bound defaults to the data's extent plus a 5 % margin
  std::optional<double> x_max; ///< (in log10 on a log axis); data outside the range is clipped
  std::optional<double> y_min;
  std::optional<double> y_max;
};

/// A tick mark on one axis.
struct PlotTick {
  double value = 0.0; ///< data units
  std::string label;  ///< text under (x) or left of (y) the tick; empty for unlabelled minor ticks
  bool major = true;  ///< major ticks are longer and get a light grid line
};

/// A rectangle of pixels: columns [x, x + width), rows [y, y + height) (y down from the top).
struct PixelRect {
  int x = 0;
  int y = 0;
  int width = 0;
  int height = 0;
  [[nodiscard]] bool contains(int px, int py) const { return px >= x && py >= y && px < x + width && py < y + height; }
};

/// Where the legend box sits inside the plot area.
enum class LegendCorner { TOP_RIGHT, TOP_LEFT, BOTTOM_LEFT, BOTTOM_RIGHT, NONE };

/// How a line plot maps data to pixels, and where its parts go (computed by line_plot_layout()).
struct PlotLayout {
  int width = 0; ///< picture size in pixels
  int height = 0;
  PixelRect plot;    ///< the plot area, inside the frame; data is clipped to it
  double x_lo = 0.0; ///< shown x range, data units (both > 0 on a log axis)
  double x_hi = 1.0;
  double y_lo = 0.0; ///< shown y range, data units
  double y_hi = 1.0;
  bool log_x = false;
  bool log_y = false;
  std::vector<PlotTick> x_ticks; ///< inside [x_lo, x_hi], increasing
  std::vector<PlotTick> y_ticks; ///< inside [y_lo, y_hi], increasing
  int text_scale = 1;            ///< font pixels per glyph pixel (the 5×7 font is drawn at this scale)
  LegendCorner legend_corner = LegendCorner::NONE; ///< NONE when no series has a label
  PixelRect legend;                                ///< the legend box (empty for NONE)

  /// Continuous horizontal pixel coordinate of abscissa `x` (pixel column floor(result)); x_lo maps to the
  /// centre of the plot area's first column, x_hi to the centre of its last. Precondition: x > 0 on a log axis.
  [[nodiscard]] double pixel_x(double x) const;
  /// Continuous vertical pixel coordinate (down from the top) of ordinate `y` (pixel row floor(result)); y_lo
  /// maps to the centre of the plot area's bottom row, y_hi to the centre of its top row.
  [[nodiscard]] double pixel_y(double y) const;
};

/// Validates the input and lays the plot out: ranges, "nice" ticks (1-2-5 steps on linear axes, decades with
/// minor ticks at 2..9 on log axes, falling back to 1-2-5 steps when the range spans less than two decades),
/// margins for the labels, and the legend corner that hides the fewest data points (then the fewest line
/// pixels; ties prefer top right, top left, bottom left, bottom right).
///
/// A series whose values are all equal gets a range of ±10 % of the value (±1 for 0) on a linear axis and ±1
/// decade on a log axis.
/// @throws InputError naming the series (label and index) for: no series, x and y of different sizes, an empty
///         series, a non-finite value, a value <= 0 on a log axis; and for a width or height outside
///         200..4000, a non-finite range bound, min >= max, or a bound <= 0 on a log axis.
[[nodiscard]] PlotLayout line_plot_layout(std::span<const PlotSeries> series, const PlotAxes& axes);

/// Renders a line plot to an RGB picture of axes.width × axes.height pixels: white background, light grid at
/// the major ticks, the series in order (lines, then markers), a frame with ticks and tick labels, axis labels,
/// the title and a legend box (a line sample with the marker, and the label, per series).
/// @throws InputError as line_plot_layout().
[[nodiscard]] RasterImage render_line_plot(std::span<const PlotSeries> series, const PlotAxes& axes);

/// Renders a line plot (render_line_plot()) and writes it as a PNG file.
/// @throws InputError as line_plot_layout(), or naming `png` when it cannot be written.
void write_line_plot(const std::filesystem::path& png, std::span<const PlotSeries> series, const PlotAxes& axes);

/// Colour `i % 10` of a default palette of distinguishable colours that read well on white (matplotlib's
/// "tab10": blue, orange, green, red, purple, brown, pink, grey, olive, cyan).
[[nodiscard]] Rgb plot_colour(std::size_t i);

} // namespace framesim::io

#include "framesim/io/line_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <string_view>
#include <utility>

#include <Eigen/Core>
#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/io/bitmap_font.hpp"
#include "framesim/io/png_writer.hpp"
#include "framesim/io/tick_labels.hpp"

namespace framesim::io {
namespace {

constexpr Rgb WHITE = {255, 255, 255};
constexpr Rgb TEXT = {20, 20, 20};
constexpr Rgb FRAME = {60, 60, 60};
constexpr Rgb GRID = {232, 232, 232};
constexpr Rgb LEGEND_BORDER = {160, 160, 160};
constexpr int MIN_SIZE = 200;
constexpr int MAX_SIZE = 4000;
constexpr double LINE_HALF_WIDTH = 1.0; // 2 px lines
constexpr double DASH = 9.0;            // dash and gap lengths in pixels along the line
constexpr double DASH_GAP = 6.0;
constexpr double MARGIN = 0.05; // automatic ranges extend the data by 5 % of its span on each side

// matplotlib's "tab10" (Tableau's classic 10): darker than the Tableau-2016 label palette, so lines read on white.
constexpr std::array<Rgb, 10> TAB10 = {{{31, 119, 180},
                                        {255, 127, 14},
                                        {44, 160, 44},
                                        {214, 39, 40},
                                        {148, 103, 189},
                                        {140, 86, 75},
                                        {227, 119, 194},
                                        {127, 127, 127},
                                        {188, 189, 34},
                                        {23, 190, 207}}};

enum class Marker { CIRCLE, SQUARE, DIAMOND, TRIANGLE };

/// Sizes that follow the text scale (1 for small pictures, 2 otherwise).
struct Metrics {
  int scale = 1;
  int text_height = 7; ///< of one line of the 5×7 font
  int char_width = 6;  ///< advance per character
  int pad = 6;
  int major_tick = 5;
  int minor_tick = 2;
  double marker_radius = 3.5;
  int legend_sample = 22; ///< length of the line sample in the legend
  int legend_row = 11;

  explicit Metrics(int s)
      : scale(s), text_height(7 * s), char_width(6 * s), pad(6 * s), major_tick(3 * s + 2), minor_tick(2 * s),
        marker_radius(2.5 + s), legend_sample(10 * s + 12), legend_row(7 * s + 4 * s) {}
};

std::string series_name(const PlotSeries& s, std::size_t i) {
  return s.label.empty() ? fmt::format("#{}", i) : fmt::format("\"{}\" (#{})", s.label, i);
}

void check_values(const std::vector<double>& values, const PlotSeries& s, std::size_t i, char axis, bool log) {
  for (std::size_t j = 0; j < values.size(); ++j) {
    if (!std::isfinite(values[j]))
      throw InputError(fmt::format("line plot series {}: {}[{}] is {}; values must be finite", series_name(s, i), axis,
                                   j, values[j]));
    if (log && values[j] <= 0.0)
      throw InputError(fmt::format("line plot series {}: {}[{}] = {} but the {} axis is logarithmic and needs "
                                   "values > 0",
                                   series_name(s, i), axis, j, values[j], axis));
  }
}

void validate(std::span<const PlotSeries> series, const PlotAxes& axes) {
  for (const auto& [name, size] : {std::pair{"width", axes.width}, std::pair{"height", axes.height}})
    if (size < MIN_SIZE || size > MAX_SIZE)
      throw InputError(
          fmt::format("line plot {} {} px is outside the allowed {}..{} px", name, size, MIN_SIZE, MAX_SIZE));
  if (series.empty())
    throw InputError("line plot: no series to draw (need at least one)");
  for (std::size_t i = 0; i < series.size(); ++i) {
    const PlotSeries& s = series[i];
    if (s.x.size() != s.y.size())
      throw InputError(fmt::format("line plot series {}: {} x values but {} y values; x and y need the same count",
                                   series_name(s, i), s.x.size(), s.y.size()));
    if (s.x.empty())
      throw InputError(fmt::format("line plot series {} has no points", series_name(s, i)));
    check_values(s.x, s, i, 'x', axes.log_x);
    check_values(s.y, s, i, 'y', axes.log_y);
  }
}

/// The shown range of one axis in plotted units (log10 of the value on a log axis).
struct Range {
  double lo = 0.0;
  double hi = 1.0;
};

Range axis_range(std::span<const PlotSeries> series, char axis, bool log, std::optional<double> user_lo,
                 std::optional<double> user_hi) {
  for (const auto& bound : {user_lo, user_hi}) {
    if (bound && !std::isfinite(*bound))
      throw InputError(fmt::format("line plot {} range: bound {} is not finite", axis, *bound));
    if (bound && log && *bound <= 0.0)
      throw InputError(fmt::format("line plot {} range: bound {} must be > 0 on a logarithmic axis", axis, *bound));
  }
  if (user_lo && user_hi && *user_lo >= *user_hi)
    throw InputError(fmt::format("line plot {} range: min {} must be less than max {}", axis, *user_lo, *user_hi));
  const auto plotted = [log](double v) { return log ? std::log10(v) : v; };
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const PlotSeries& s : series)
    for (double v : axis == 'x' ? s.x : s.y) {
      lo = std::min(lo, plotted(v));
      hi = std::max(hi, plotted(v));
    }
  if (hi - lo > 1e-12 * std::max(std::abs(lo), std::abs(hi))) {
    const double margin = MARGIN * (hi - lo);
    lo -= margin;
    hi += margin;
  } else { // all values (nearly) equal: any sensible window around them
    const double pad = log || lo == 0.0 ? 1.0 : 0.1 * std::abs(lo);
    lo -= pad;
    hi += pad;
  }
  const double auto_span = hi - lo;
  if (user_lo)
    lo = plotted(*user_lo);
  if (user_hi)
    hi = plotted(*user_hi);
  if (lo >= hi) { // one bound given, on the far side of the data
    if (user_lo)
      hi = lo + auto_span;
    else
      lo = hi - auto_span;
  }
  if (!std::isfinite(hi - lo) || hi - lo <= 0.0)
    throw InputError(fmt::format("line plot {} range [{}, {}] cannot be drawn", axis, lo, hi));
  return {lo, hi};
}

// ---- Ticks -------------------------------------------------------------------------------------------------------

/// Labels the major ticks; one format for the whole axis: scientific when any label would need an exponent
/// below -3 or above 4.
void label_ticks(std::vector<PlotTick>& ticks, const std::vector<int>& step_exponents) {
  bool scientific = false;
  for (const PlotTick& t : ticks)
    if (t.major && t.value != 0.0 && (exponent10(t.value) > 4 || exponent10(t.value) < -3))
      scientific = true;
  for (std::size_t i = 0; i < ticks.size(); ++i)
    ticks[i].label = ticks[i].major ? tick_text(ticks[i].value, step_exponents[i], scientific) : std::string();
}

/// One axis being laid out: pixel length and how labels take room along it.
struct TickSpace {
  Range range;
  bool log = false;
  double pixels = 1.0;     ///< from the centre of the first pixel to the centre of the last
  bool horizontal = false; ///< x axis: labels take their width along it; y: their height
  Metrics metrics{1};

  [[nodiscard]] double pixel(double value) const {
    return ((log ? std::log10(value) : value) - range.lo) / (range.hi - range.lo) * pixels;
  }
  [[nodiscard]] double extent(const std::string& label) const {
    return horizontal ? text_width(label, metrics.scale) : metrics.text_height;
  }
  [[nodiscard]] double gap() const { return horizontal ? 2.0 * metrics.char_width : metrics.text_height; }
  /// Smallest aimed distance between ticks on a linear axis (at most about 11 ticks across a 900 px wide plot,
  /// 9 up a 600 px high one); labels that do not fit push the step further up.
  [[nodiscard]] double aimed_spacing() const {
    return horizontal ? 6.0 * metrics.char_width : 4.0 * metrics.text_height;
  }
};

/// True when no two neighbouring labels overlap (with a gap).
bool labels_fit(const std::vector<PlotTick>& ticks, const TickSpace& space) {
  const PlotTick* previous = nullptr;
  for (const PlotTick& t : ticks) {
    if (t.label.empty())
      continue;
    if (previous != nullptr && std::abs(space.pixel(t.value) - space.pixel(previous->value)) <
                                   0.5 * (space.extent(t.label) + space.extent(previous->label)) + space.gap())
      return false;
    previous = &t;
  }
  return true;
}

/// Multiples of 1-2-5 steps inside [lo, hi] (data units), the smallest step whose labels fit.
std::vector<PlotTick> step_ticks(double lo, double hi, const TickSpace& space) {
  Step step = step_at_least((hi - lo) * space.aimed_spacing() / std::max(space.pixels, 1.0));
  for (int attempt = 0; attempt < 64; ++attempt, step = step.next()) {
    const double s = step.value();
    const double first = std::ceil(lo / s - 1e-9);
    const double last = std::floor(hi / s + 1e-9);
    if (last - first > 1000) // a step too small for the range's magnitude: try a larger one
      continue;
    std::vector<PlotTick> ticks;
    for (double i = first; i <= last; ++i) {
      const double v = step.tick(i);
      if (v >= lo - 1e-9 * s && v <= hi + 1e-9 * s && (!space.log || v > 0.0))
        ticks.push_back({v, "", true});
    }
    label_ticks(ticks, std::vector<int>(ticks.size(), step.exponent));
    if (ticks.size() <= 1 || labels_fit(ticks, space))
      return ticks;
  }
  return {};
}

/// Decades on a log axis (every d-th labelled, d in 1, 2, 5, 10, ...; minor ticks at 2..9 when d = 1 and there
/// is room), or 1-2-5 steps with unlabelled minor ticks when fewer than two decades are in range.
std::vector<PlotTick> log_ticks(const TickSpace& space) {
  const int k0 = static_cast<int>(std::ceil(space.range.lo - 1e-9));
  const int k1 = static_cast<int>(std::floor(space.range.hi + 1e-9));
  const double lo = std::pow(10.0, space.range.lo);
  const double hi = std::pow(10.0, space.range.hi);
  std::vector<PlotTick> ticks;
  bool minors = false;
  if (k1 - k0 >= 1) {
    for (Step every{1, 0};; every = every.next()) {
      const auto d = static_cast<int>(every.value());
      ticks.clear();
      std::vector<int> exponents;
      for (int k = k0; k <= k1; ++k) {
        ticks.push_back({std::pow(10.0, k), "", k % d == 0});
        exponents.push_back(k);
      }
      if (std::none_of(ticks.begin(), ticks.end(), [](const PlotTick& t) { return t.major; }))
        ticks.front().major = true; // no multiple of d in range: label the first decade
      label_ticks(ticks, exponents);
      if (labels_fit(ticks, space) || d > k1 - k0) {
        minors = d == 1 && space.pixels / (space.range.hi - space.range.lo) >= 6.0 * space.metrics.minor_tick + 12;
        break;
      }
    }
  } else {
    ticks = step_ticks(lo, hi, space);
    minors = true;
  }
  if (minors)
    for (int k = k0 - 1; k <= k1; ++k)
      for (int m = 2; m <= 9; ++m) {
        const double v = m * std::pow(10.0, k);
        const bool taken = std::any_of(ticks.begin(), ticks.end(),
                                       [&](const PlotTick& t) { return std::abs(t.value - v) <= 1e-9 * v; });
        if (v >= lo && v <= hi && !taken)
          ticks.push_back({v, "", false});
      }
  std::sort(ticks.begin(), ticks.end(), [](const PlotTick& a, const PlotTick& b) { return a.value < b.value; });
  return ticks;
}

std::vector<PlotTick> axis_ticks(const TickSpace& space) {
  return space.log ? log_ticks(space) : step_ticks(space.range.lo, space.range.hi, space);
}

// ---- Rasterising -------------------------------------------------------------------------------------------------

Rgb mix(Rgb under, Rgb over, double alpha) {
  const auto channel = [alpha](std::uint8_t u, std::uint8_t o) {
    return static_cast<std::uint8_t>(std::lround(u + (o - u) * std::clamp(alpha, 0.0, 1.0)));
  };
  return {channel(under.r, over.r), channel(under.g, over.g), channel(under.b, over.b)};
}

/// Parameters [t0, t1] of the part of segment a + t (b − a) inside the box [x0, x1] × [y0, y1] (Liang–Barsky).
std::optional<std::pair<double, double>> clip_segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double x0,
                                                      double y0, double x1, double y1) {
  const Eigen::Vector2d d = b - a;
  double t0 = 0.0;
  double t1 = 1.0;
  const auto edge = [&](double p, double q) { // keeps the t with p·t <= q
    if (p == 0.0)
      return q >= 0.0;
    const double r = q / p;
    if (p < 0.0)
      t0 = std::max(t0, r);
    else
      t1 = std::min(t1, r);
    return t0 <= t1;
  };
  if (edge(-d.x(), a.x() - x0) && edge(d.x(), x1 - a.x()) && edge(-d.y(), a.y() - y0) && edge(d.y(), y1 - a.y()))
    return std::pair{t0, t1};
  return std::nullopt;
}

/// Anti-aliased coverage of one shape (a polyline) inside a clip rectangle, blended once so that overlapping
/// segments and round joins do not darken.
class Coverage {
public:
  explicit Coverage(PixelRect clip)
      : m_clip(clip), m_alpha(static_cast<std::size_t>(std::max(0, clip.width) * std::max(0, clip.height)), 0.0f) {}

  /// Adds a `2·half_width` wide segment a → b (pixel coordinates); when `dash_at` is set, dashed with the
  /// pattern's phase `*dash_at` (arc length in pixels) at a.
  void segment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double half_width, std::optional<double> dash_at) {
    const double pad = half_width + 2.0;
    const auto clipped = clip_segment(a, b, m_clip.x - pad, m_clip.y - pad, m_clip.x + m_clip.width + pad,
                                      m_clip.y + m_clip.height + pad);
    if (!clipped)
      return;
    const Eigen::Vector2d p = a + clipped->first * (b - a);
    const Eigen::Vector2d e = (clipped->second - clipped->first) * (b - a);
    const double length = e.norm();
    const double arc_at_p = clipped->first * (b - a).norm() + dash_at.value_or(0.0);
    const int x0 = std::max(m_clip.x, static_cast<int>(std::floor(std::min(p.x(), p.x() + e.x()) - pad)));
    const int x1 =
        std::min(m_clip.x + m_clip.width - 1, static_cast<int>(std::ceil(std::max(p.x(), p.x() + e.x()) + pad)));
    const int y0 = std::max(m_clip.y, static_cast<int>(std::floor(std::min(p.y(), p.y() + e.y()) - pad)));
    const int y1 =
        std::min(m_clip.y + m_clip.height - 1, static_cast<int>(std::ceil(std::max(p.y(), p.y() + e.y()) + pad)));
    constexpr double PERIOD = DASH + DASH_GAP;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const Eigen::Vector2d c(x + 0.5, y + 0.5);
        const double t = length > 0.0 ? std::clamp((c - p).dot(e) / (length * length), 0.0, 1.0) : 0.0;
        double alpha = std::clamp(half_width + 0.5 - (c - p - t * e).norm(), 0.0, 1.0);
        if (dash_at && alpha > 0.0) {
          const double phase = std::fmod(arc_at_p + t * length, PERIOD);
          alpha *= std::max(std::clamp(std::min(phase, DASH - phase) + 0.5, 0.0, 1.0),
                            std::clamp(phase - PERIOD + 0.5, 0.0, 1.0));
        }
        add(x, y, alpha);
      }
  }

  /// Blends `colour` into `image` by the coverage.
  void blend(RasterImage& image, Rgb colour) const {
    for (int y = 0; y < m_clip.height; ++y)
      for (int x = 0; x < m_clip.width; ++x)
        if (const float a = m_alpha[index(x + m_clip.x, y + m_clip.y)]; a > 0.0f) {
          const int px = x + m_clip.x;
          const int py = y + m_clip.y;
          if (image.contains(px, py))
            image.set(px, py, mix(image.at(px, py), colour, a));
        }
  }

private:
  [[nodiscard]] std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y - m_clip.y) * static_cast<std::size_t>(m_clip.width) +
           static_cast<std::size_t>(x - m_clip.x);
  }
  void add(int x, int y, double alpha) {
    if (alpha > 0.0 && m_clip.contains(x, y)) {
      float& a = m_alpha[index(x, y)];
      a = std::max(a, static_cast<float>(alpha));
    }
  }

  PixelRect m_clip;
  std::vector<float> m_alpha;
};

/// Draws the polyline through `points` (pixel coordinates) into `coverage`, dashes continuing across joints.
void polyline(Coverage& coverage, const std::vector<Eigen::Vector2d>& points, bool dashed) {
  double arc = 0.0;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    coverage.segment(points[i], points[i + 1], LINE_HALF_WIDTH, dashed ? std::optional<double>(arc) : std::nullopt);
    arc = std::fmod(arc + (points[i + 1] - points[i]).norm(), DASH + DASH_GAP);
  }
}

bool inside_marker(Marker shape, double dx, double dy, double r) {
  switch (shape) {
  case Marker::CIRCLE:
    return dx * dx + dy * dy <= r * r;
  case Marker::SQUARE:
    return std::abs(dx) <= 0.85 * r && std::abs(dy) <= 0.85 * r;
  case Marker::DIAMOND:
    return std::abs(dx) + std::abs(dy) <= 1.2 * r;
  case Marker::TRIANGLE: // pointing up, apex at -1.1 r, base at +0.75 r
    return dy <= 0.75 * r && dy >= -1.1 * r && std::abs(dx) <= (dy + 1.1 * r) * (1.05 * r) / (1.85 * r);
  }
  return false;
}

/// Draws a marker centred at `c` (pixel coordinates), anti-aliased by 4×4 supersampling, clipped to `clip`.
void draw_marker(RasterImage& image, const PixelRect& clip, const Eigen::Vector2d& c, Marker shape, double r,
                 Rgb colour) {
  const double reach = 1.3 * r + 1.0;
  if (!(c.x() > clip.x - reach && c.x() < clip.x + clip.width + reach && c.y() > clip.y - reach &&
        c.y() < clip.y + clip.height + reach))
    return;
  for (int y = static_cast<int>(std::floor(c.y() - reach)); y <= static_cast<int>(std::ceil(c.y() + reach)); ++y)
    for (int x = static_cast<int>(std::floor(c.x() - reach)); x <= static_cast<int>(std::ceil(c.x() + reach)); ++x) {
      if (!clip.contains(x, y))
        continue;
      int hits = 0;
      for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx)
          hits += inside_marker(shape, x + (sx + 0.5) / 4.0 - c.x(), y + (sy + 0.5) / 4.0 - c.y(), r) ? 1 : 0;
      if (hits > 0)
        image.set(x, y, mix(image.at(x, y), colour, hits / 16.0));
    }
}

/// Draws `text` turned a quarter turn anticlockwise (reading bottom to top), its bottom-left corner at (x, y_bottom).
void draw_text_up(RasterImage& image, int x, int y_bottom, std::string_view text, Rgb colour, int scale) {
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto rows = glyph(text[i]);
    const int along = static_cast<int>(i) * 6 * scale;
    for (int r = 0; r < 7; ++r)
      for (int c = 0; c < 5; ++c)
        if ((rows[static_cast<std::size_t>(r)] >> (4 - c)) & 1)
          image.fill_rect(x + r * scale, y_bottom - along - (c + 1) * scale, scale, scale, colour);
  }
}

Marker marker_of(std::size_t series_index) {
  return static_cast<Marker>(series_index % 4);
}

std::vector<Eigen::Vector2d> pixel_points(const PlotLayout& layout, const PlotSeries& s) {
  std::vector<Eigen::Vector2d> points(s.x.size());
  for (std::size_t j = 0; j < s.x.size(); ++j)
    points[j] = {layout.pixel_x(s.x[j]), layout.pixel_y(s.y[j])};
  return points;
}

std::string legend_text(const PlotSeries& s, std::size_t i) {
  return s.label.empty() ? fmt::format("series {}", i) : s.label;
}

/// Puts the legend box in the corner of the plot area that covers the fewest data points, then the fewest
/// pixels of the lines (traced at half-pixel steps); ties keep the earlier corner of TOP_RIGHT, TOP_LEFT,
/// BOTTOM_LEFT, BOTTOM_RIGHT.
void place_legend(PlotLayout& layout, std::span<const PlotSeries> series, const Metrics& m) {
  if (std::all_of(series.begin(), series.end(), [](const PlotSeries& s) { return s.label.empty(); }))
    return;
  int text = 0;
  for (std::size_t i = 0; i < series.size(); ++i)
    text = std::max(text, text_width(legend_text(series[i], i), m.scale));
  const int w = m.pad + m.legend_sample + m.char_width + text + m.pad;
  const int h = m.pad + static_cast<int>(series.size()) * m.legend_row;
  const PixelRect& p = layout.plot;
  const int inset = m.pad;
  const int left = p.x + inset;
  const int right = p.x + p.width - inset - w;
  const int top = p.y + inset;
  const int bottom = p.y + p.height - inset - h;
  const std::array<std::pair<LegendCorner, PixelRect>, 4> corners = {
      {{LegendCorner::TOP_RIGHT, {right, top, w, h}},
       {LegendCorner::TOP_LEFT, {left, top, w, h}},
       {LegendCorner::BOTTOM_LEFT, {left, bottom, w, h}},
       {LegendCorner::BOTTOM_RIGHT, {right, bottom, w, h}}}};
  std::array<std::pair<std::int64_t, std::int64_t>, 4> score{}; // (data points, line pixels) under each corner
  std::vector<std::uint8_t> ink(static_cast<std::size_t>(p.width) * static_cast<std::size_t>(p.height), 0);
  const auto mark = [&](double x, double y) {
    const auto ix = static_cast<int>(std::floor(x));
    const auto iy = static_cast<int>(std::floor(y));
    if (p.contains(ix, iy))
      ink[static_cast<std::size_t>(iy - p.y) * static_cast<std::size_t>(p.width) + static_cast<std::size_t>(ix - p.x)] =
          1;
  };
  const int reach = static_cast<int>(std::ceil(m.marker_radius));
  for (const PlotSeries& s : series) {
    const auto points = pixel_points(layout, s);
    for (const auto& q : points)
      for (std::size_t c = 0; c < corners.size(); ++c) {
        const PixelRect& r = corners[c].second;
        if (q.x() >= r.x - reach && q.x() < r.x + r.width + reach && q.y() >= r.y - reach &&
            q.y() < r.y + r.height + reach)
          ++score[c].first;
      }
    if (!s.line)
      continue;
    for (std::size_t j = 0; j + 1 < points.size(); ++j) {
      const Eigen::Vector2d d = points[j + 1] - points[j];
      const auto clipped = clip_segment(points[j], points[j + 1], p.x, p.y, p.x + p.width, p.y + p.height);
      if (!clipped)
        continue;
      const double length = (clipped->second - clipped->first) * d.norm();
      const int steps = static_cast<int>(std::ceil(2.0 * length)) + 1;
      for (int k = 0; k <= steps; ++k) {
        const Eigen::Vector2d q = points[j] + (clipped->first + (clipped->second - clipped->first) * k / steps) * d;
        mark(q.x(), q.y());
      }
    }
  }
  for (std::size_t c = 0; c < corners.size(); ++c) {
    const PixelRect& r = corners[c].second;
    for (int y = std::max(r.y, p.y); y < std::min(r.y + r.height, p.y + p.height); ++y)
      for (int x = std::max(r.x, p.x); x < std::min(r.x + r.width, p.x + p.width); ++x)
        score[c].second += ink[static_cast<std::size_t>(y - p.y) * static_cast<std::size_t>(p.width) +
                               static_cast<std::size_t>(x - p.x)];
  }
  const auto best = static_cast<std::size_t>(std::min_element(score.begin(), score.end()) - score.begin());
  layout.legend_corner = corners[best].first;
  layout.legend = corners[best].second;
}

} // namespace

double PlotLayout::pixel_x(double x) const {
  const double lo = log_x ? std::log10(x_lo) : x_lo;
  const double hi = log_x ? std::log10(x_hi) : x_hi;
  return plot.x + 0.5 + ((log_x ? std::log10(x) : x) - lo) / (hi - lo) * (plot.width - 1);
}

double PlotLayout::pixel_y(double y) const {
  const double lo = log_y ? std::log10(y_lo) : y_lo;
  const double hi = log_y ? std::log10(y_hi) : y_hi;
  return plot.y + plot.height - 0.5 - ((log_y ? std::log10(y) : y) - lo) / (hi - lo) * (plot.height - 1);
}

PlotLayout line_plot_layout(std::span<const PlotSeries> series, const PlotAxes& axes) {
  validate(series, axes);
  PlotLayout layout;
  layout.width = axes.width;
  layout.height = axes.height;
  layout.log_x = axes.log_x;
  layout.log_y = axes.log_y;
  const Range rx = axis_range(series, 'x', axes.log_x, axes.x_min, axes.x_max);
  const Range ry = axis_range(series, 'y', axes.log_y, axes.y_min, axes.y_max);
  const auto value = [](double t, bool log) { return log ? std::pow(10.0, t) : t; };
  layout.x_lo = value(rx.lo, axes.log_x);
  layout.x_hi = value(rx.hi, axes.log_x);
  layout.y_lo = value(ry.lo, axes.log_y);
  layout.y_hi = value(ry.hi, axes.log_y);

  const Metrics m(axes.width >= 600 && axes.height >= 400 ? 2 : 1);
  layout.text_scale = m.scale;
  const int th = m.text_height;
  // Vertical: title, plot, x tick labels, x label. The top y tick label reaches half a line above the frame.
  const int top = m.pad + (axes.title.empty() ? th / 2 : th + m.pad + th / 2) + 1;
  const int bottom = 1 + m.pad / 2 + th + (axes.x_label.empty() ? 0 : m.pad + th) + m.pad;
  const int plot_height = axes.height - top - bottom;
  TickSpace y_space{ry, axes.log_y, plot_height - 1.0, false, m};
  layout.y_ticks = axis_ticks(y_space);
  int y_label_width = 0;
  for (const PlotTick& t : layout.y_ticks)
    y_label_width = std::max(y_label_width, text_width(t.label, m.scale));
  // Horizontal: y label, y tick labels, plot; the last x tick label may reach half its width past the frame.
  const int left =
      std::min(axes.width / 2, m.pad + (axes.y_label.empty() ? 0 : th + m.pad) + y_label_width + m.pad / 2 + 1);
  int right = 2 * m.pad;
  TickSpace x_space{rx, axes.log_x, 1.0, true, m};
  for (int pass = 0;; ++pass) {
    x_space.pixels = axes.width - left - right - 1.0;
    layout.x_ticks = axis_ticks(x_space);
    const PlotTick* last = nullptr;
    for (const PlotTick& t : layout.x_ticks)
      if (!t.label.empty())
        last = &t;
    if (last == nullptr)
      break;
    const double overhang = x_space.pixel(last->value) + 0.5 * text_width(last->label, m.scale) - x_space.pixels;
    const int needed = std::max(2 * m.pad, static_cast<int>(std::ceil(overhang)) + m.pad / 2 + 1);
    if (needed <= right || pass == 2) // (labels that still overhang are kept inside the picture when drawn)
      break;
    right = needed;
  }
  layout.plot = {left, top, axes.width - left - right, plot_height};
  place_legend(layout, series, m);
  return layout;
}

RasterImage render_line_plot(std::span<const PlotSeries> series, const PlotAxes& axes) {
  const PlotLayout layout = line_plot_layout(series, axes);
  const Metrics m(layout.text_scale);
  const int th = m.text_height;
  const PixelRect& p = layout.plot;
  RasterImage image = RasterImage::filled(layout.width, layout.height, WHITE);
  const auto column = [&](double x) { return static_cast<int>(std::floor(layout.pixel_x(x))); };
  const auto row = [&](double y) { return static_cast<int>(std::floor(layout.pixel_y(y))); };

  for (const PlotTick& t : layout.x_ticks)
    if (t.major)
      image.fill_rect(column(t.value), p.y, 1, p.height, GRID);
  for (const PlotTick& t : layout.y_ticks)
    if (t.major)
      image.fill_rect(p.x, row(t.value), p.width, 1, GRID);

  for (std::size_t i = 0; i < series.size(); ++i) {
    const PlotSeries& s = series[i];
    const Rgb colour = s.colour.value_or(plot_colour(i));
    const auto points = pixel_points(layout, s);
    if (s.line && points.size() >= 2) {
      Coverage coverage(p);
      polyline(coverage, points, s.dashed);
      coverage.blend(image, colour);
    }
    if (s.markers)
      for (const auto& q : points)
        draw_marker(image, p, q, marker_of(i), m.marker_radius, colour);
  }

  // Frame, ticks (inside, mirrored on the top and right) and tick labels.
  image.fill_rect(p.x - 1, p.y - 1, p.width + 2, 1, FRAME);
  image.fill_rect(p.x - 1, p.y + p.height, p.width + 2, 1, FRAME);
  image.fill_rect(p.x - 1, p.y - 1, 1, p.height + 2, FRAME);
  image.fill_rect(p.x + p.width, p.y - 1, 1, p.height + 2, FRAME);
  const int x_labels_at = p.y + p.height + 1 + m.pad / 2;
  for (const PlotTick& t : layout.x_ticks) {
    const int length = t.major ? m.major_tick : m.minor_tick;
    const int x = column(t.value);
    image.fill_rect(x, p.y + p.height - length, 1, length, FRAME);
    image.fill_rect(x, p.y, 1, length, FRAME);
    const int w = text_width(t.label, m.scale);
    draw_text(image, std::clamp(x - w / 2, 0, layout.width - w), x_labels_at, t.label, TEXT, m.scale);
  }
  for (const PlotTick& t : layout.y_ticks) {
    const int length = t.major ? m.major_tick : m.minor_tick;
    const int y = row(t.value);
    image.fill_rect(p.x, y, length, 1, FRAME);
    image.fill_rect(p.x + p.width - length, y, length, 1, FRAME);
    const int w = text_width(t.label, m.scale);
    draw_text(image, std::max(0, p.x - 1 - m.pad / 2 - w), std::clamp(y - th / 2, 0, layout.height - th), t.label, TEXT,
              m.scale);
  }

  // Axis labels and title.
  if (!axes.x_label.empty()) {
    const int w = text_width(axes.x_label, m.scale);
    draw_text(image, std::max(0, p.x + (p.width - w) / 2), x_labels_at + th + m.pad, axes.x_label, TEXT, m.scale);
  }
  if (!axes.y_label.empty()) {
    const int w = text_width(axes.y_label, m.scale);
    draw_text_up(image, m.pad, std::min(layout.height - 1, p.y + (p.height + w) / 2), axes.y_label, TEXT, m.scale);
  }
  if (!axes.title.empty()) {
    const int w = text_width(axes.title, m.scale);
    const int x = std::max(m.pad, p.x + (p.width - w) / 2);
    draw_text(image, x, m.pad, axes.title, TEXT, m.scale); // twice, one pixel apart: bold
    draw_text(image, x + 1, m.pad, axes.title, TEXT, m.scale);
  }

  // Legend: a line sample with the marker, and the label, per series.
  if (layout.legend_corner != LegendCorner::NONE) {
    const PixelRect& box = layout.legend;
    image.fill_rect(box.x, box.y, box.width, box.height, WHITE);
    image.fill_rect(box.x, box.y, box.width, 1, LEGEND_BORDER);
    image.fill_rect(box.x, box.y + box.height - 1, box.width, 1, LEGEND_BORDER);
    image.fill_rect(box.x, box.y, 1, box.height, LEGEND_BORDER);
    image.fill_rect(box.x + box.width - 1, box.y, 1, box.height, LEGEND_BORDER);
    for (std::size_t i = 0; i < series.size(); ++i) {
      const PlotSeries& s = series[i];
      const Rgb colour = s.colour.value_or(plot_colour(i));
      const int row_top = box.y + m.pad / 2 + static_cast<int>(i) * m.legend_row;
      const double centre = row_top + m.legend_row / 2 + 0.5;
      const double x0 = box.x + m.pad;
      const double x1 = x0 + m.legend_sample;
      if (s.line) {
        Coverage coverage(box);
        coverage.segment({x0, centre}, {x1, centre}, LINE_HALF_WIDTH,
                         s.dashed ? std::optional<double>(0.0) : std::nullopt);
        coverage.blend(image, colour);
      }
      if (s.markers)
        draw_marker(image, box, {0.5 * (x0 + x1), centre}, marker_of(i), m.marker_radius, colour);
      if (!s.line && !s.markers)
        image.fill_rect(static_cast<int>(x0), row_top + 2, m.legend_sample, m.legend_row - 4, colour);
      draw_text(image, static_cast<int>(x1) + m.char_width, static_cast<int>(centre) - th / 2, legend_text(s, i), TEXT,
                m.scale);
    }
  }
  return image;
}

void write_line_plot(const std::filesystem::path& png, std::span<const PlotSeries> series, const PlotAxes& axes) {
  write_png(render_line_plot(series, axes), png);
}

Rgb plot_colour(std::size_t i) {
  return TAB10[i % TAB10.size()];
}

} // namespace framesim::io

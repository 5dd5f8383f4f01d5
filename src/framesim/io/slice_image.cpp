#include "framesim/io/slice_image.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <tuple>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/io/bitmap_font.hpp"
#include "framesim/io/colormap.hpp"

namespace framesim::io {
namespace {

constexpr Rgb PANEL = {24, 24, 24};
constexpr Rgb TEXT = {235, 235, 235};
constexpr Rgb WHITE = {255, 255, 255};
constexpr Rgb BLACK = {0, 0, 0};
constexpr Rgb NAN_COLOUR = {255, 0, 255};
constexpr int TEXT_SCALE = 2;
constexpr int TEXT_HEIGHT = 7 * TEXT_SCALE;
constexpr int PAD = 8;
constexpr int BAR_HEIGHT = 18;
constexpr int MIN_WIDTH = 320;
constexpr int SWATCH = 14;
constexpr std::size_t MAX_LEGEND = 64;

bool is_inside(std::span<const std::uint8_t> inside, std::size_t v) {
  return inside.empty() || inside[v] != 0;
}

/// The colour range: the user's, else the finite (positive, for LOG) values of the inside voxels.
std::pair<double, double> colour_range(std::span<const double> values, std::span<const std::uint8_t> inside,
                                       const SliceOptions& options) {
  const bool log = options.colouring == SliceColouring::LOG;
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  if (!options.min || !options.max)
    for (std::size_t v = 0; v < values.size(); ++v)
      if (is_inside(inside, v) && std::isfinite(values[v]) && (!log || values[v] > 0.0)) {
        lo = std::min(lo, values[v]);
        hi = std::max(hi, values[v]);
      }
  if (options.min)
    lo = *options.min;
  if (options.max)
    hi = *options.max;
  if (!std::isfinite(lo) || !std::isfinite(hi)) { // nothing to scale by: any range will do
    lo = log ? 1.0 : 0.0;
    hi = log ? 10.0 : 1.0;
  }
  if (lo > hi)
    throw InputError(fmt::format("slice colour range: min {} is larger than max {}", lo, hi));
  if (log && lo <= 0.0)
    throw InputError(fmt::format("slice colour range: a log colour scale needs min > 0, got {}", lo));
  return {lo, hi};
}

std::string label_text(std::int64_t label, const std::vector<std::string>& names) {
  if (label >= 0 && static_cast<std::size_t>(label) < names.size() && !names[static_cast<std::size_t>(label)].empty())
    return names[static_cast<std::size_t>(label)];
  return std::to_string(label);
}

/// Lays out legend entries in rows of at most `width` pixels; returns the top-left of each entry and the rows used.
std::vector<Eigen::Vector2i> legend_layout(const std::vector<std::string>& texts, int width, int& rows) {
  std::vector<Eigen::Vector2i> at;
  int x = PAD;
  int row = 0;
  for (const auto& t : texts) {
    const int w = SWATCH + 4 + text_width(t, TEXT_SCALE);
    if (x + w > width - PAD && x > PAD) {
      x = PAD;
      ++row;
    }
    at.emplace_back(x, row * (TEXT_HEIGHT + PAD));
    x += w + 3 * PAD;
  }
  rows = texts.empty() ? 0 : row + 1;
  return at;
}

void draw_marker(RasterImage& image, const Eigen::Vector2i& c, MarkerShape shape) {
  constexpr int R = 7;
  if (shape == MarkerShape::CROSS) {
    image.fill_rect(c.x() - R - 1, c.y() - 1, 2 * R + 3, 3, BLACK);
    image.fill_rect(c.x() - 1, c.y() - R - 1, 3, 2 * R + 3, BLACK);
    image.fill_rect(c.x() - R, c.y(), 2 * R + 1, 1, WHITE);
    image.fill_rect(c.x(), c.y() - R, 1, 2 * R + 1, WHITE);
    return;
  }
  for (int pass = 0; pass < 2; ++pass)
    for (int dy = -R - 2; dy <= R + 2; ++dy)
      for (int dx = -R - 2; dx <= R + 2; ++dx) {
        const double off = std::abs(std::hypot(dx, dy) - R);
        if (pass == 0 && off <= 1.6)
          image.set(c.x() + dx, c.y() + dy, BLACK);
        else if (pass == 1 && off <= 0.6)
          image.set(c.x() + dx, c.y() + dy, WHITE);
      }
}

} // namespace

Eigen::Vector2i SliceImage::pixel_of(const Eigen::Vector3d& p) const {
  const double pu = (p[u_axis] - grid.origin[u_axis]) / grid.spacing[u_axis] * block_u;
  const double pv = (p[v_axis] - grid.origin[v_axis]) / grid.spacing[v_axis] * block_v;
  const auto to_int = [](double x) { // far-away or NaN points land off the image, never in UB
    return std::isfinite(x) ? static_cast<int>(std::floor(std::clamp(x, -1e7, 1e7))) : -1;
  };
  return {to_int(pu), to_int(slice_height - pv)};
}

SliceImage render_slice(const geometry::VoxelGrid& grid, std::span<const double> values,
                        std::span<const std::uint8_t> inside, const SliceOptions& options) {
  FRAMESIM_CHECK(static_cast<std::int64_t>(values.size()) == grid.voxel_count(), "{} values for {} voxels",
                 values.size(), grid.voxel_count());
  FRAMESIM_CHECK(inside.empty() || inside.size() == values.size(), "{} inside flags for {} voxels", inside.size(),
                 values.size());
  FRAMESIM_CHECK((grid.dims.array() > 0).all(), "empty grid");
  if (options.axis < 0 || options.axis > 2)
    throw InputError(fmt::format("slice axis must be 0 (x), 1 (y) or 2 (z), got {}", options.axis));
  SliceImage out;
  out.grid = grid;
  out.axis = options.axis;
  out.index = options.index < 0 ? grid.dims[options.axis] / 2 : options.index;
  if (out.index >= grid.dims[options.axis])
    throw InputError(fmt::format("slice index {} along axis {} is outside [0, {})", options.index, options.axis,
                                 grid.dims[options.axis]));
  out.u_axis = options.axis == 0 ? 1 : 0;
  out.v_axis = options.axis == 2 ? 1 : 2;
  const int nu = grid.dims[out.u_axis];
  const int nv = grid.dims[out.v_axis];
  const double su = grid.spacing[out.u_axis];
  const double sv = grid.spacing[out.v_axis];
  const double pixels_per_metre = std::max(options.target_size, 1) / std::max(nu * su, nv * sv);
  out.block_u = std::max(1, static_cast<int>(std::lround(su * pixels_per_metre)));
  out.block_v = std::max(1, static_cast<int>(std::lround(sv * pixels_per_metre)));
  out.slice_width = nu * out.block_u;
  out.slice_height = nv * out.block_v;

  const bool is_categorical = options.colouring == SliceColouring::CATEGORICAL;
  const bool log = options.colouring == SliceColouring::LOG;
  if (!is_categorical)
    std::tie(out.min, out.max) = colour_range(values, inside, options);

  // Panel contents, sized before the image is allocated.
  const int width = std::max(out.slice_width, options.colour_bar ? MIN_WIDTH : 1);
  const std::string title = options.title + (log ? " (log)" : "");
  std::vector<std::int64_t> labels;
  std::vector<std::string> legend;
  int legend_rows = 0;
  std::vector<Eigen::Vector2i> legend_at;
  if (is_categorical && options.colour_bar) {
    std::set<std::int64_t> present;
    for (std::size_t v = 0; v < values.size() && present.size() <= MAX_LEGEND; ++v)
      if (is_inside(inside, v) && std::isfinite(values[v]))
        present.insert(std::llround(values[v]));
    labels.assign(present.begin(), present.end());
    for (std::size_t i = 0; i < labels.size(); ++i)
      legend.push_back(i < MAX_LEGEND ? label_text(labels[i], options.label_names) : "...");
    legend_at = legend_layout(legend, width, legend_rows);
  }
  const int title_height = title.empty() ? 0 : TEXT_HEIGHT + PAD;
  int panel = 0;
  if (options.colour_bar)
    panel = is_categorical ? PAD + title_height + legend_rows * (TEXT_HEIGHT + PAD)
                           : PAD + title_height + BAR_HEIGHT + PAD / 2 + TEXT_HEIGHT + PAD;
  out.image = RasterImage::filled(width, out.slice_height + panel, PANEL);
  RasterImage& image = out.image;

  // The slice: voxel (iu, iv) is the block whose bottom-left is (iu·block_u, slice_height − iv·block_v).
  Eigen::Vector3i ijk;
  ijk[options.axis] = out.index;
  for (int iv = 0; iv < nv; ++iv)
    for (int iu = 0; iu < nu; ++iu) {
      ijk[out.u_axis] = iu;
      ijk[out.v_axis] = iv;
      const auto v = static_cast<std::size_t>(grid.index(ijk));
      Rgb colour = options.outside;
      if (is_inside(inside, v)) {
        if (std::isnan(values[v]) || (is_categorical && !std::isfinite(values[v])))
          colour = NAN_COLOUR;
        else if (is_categorical)
          colour = categorical(std::llround(values[v]));
        else
          colour = viridis(normalise(values[v], out.min, out.max, log));
      }
      image.fill_rect(iu * out.block_u, out.slice_height - (iv + 1) * out.block_v, out.block_u, out.block_v, colour);
    }

  // The panel.
  if (options.colour_bar) {
    int y = out.slice_height + PAD;
    if (!title.empty()) {
      draw_text(image, (width - text_width(title, TEXT_SCALE)) / 2, y, title, TEXT, TEXT_SCALE);
      y += title_height;
    }
    if (is_categorical) {
      for (std::size_t i = 0; i < legend.size(); ++i) {
        const Eigen::Vector2i at = legend_at[i] + Eigen::Vector2i(0, y);
        if (i < MAX_LEGEND) {
          image.fill_rect(at.x(), at.y(), SWATCH, SWATCH, categorical(labels[i]));
          draw_text(image, at.x() + SWATCH + 4, at.y(), legend[i], TEXT, TEXT_SCALE);
        } else {
          draw_text(image, at.x(), at.y(), legend[i], TEXT, TEXT_SCALE);
        }
      }
    } else {
      const int x0 = PAD;
      const int x1 = width - PAD;
      for (int x = x0; x < x1; ++x)
        image.fill_rect(x, y, 1, BAR_HEIGHT, viridis(static_cast<double>(x - x0) / std::max(1, x1 - x0 - 1)));
      y += BAR_HEIGHT + PAD / 2;
      const std::string lo = fmt::format("{:.3g}", out.min);
      const std::string hi = fmt::format("{:.3g}", out.max);
      draw_text(image, x0, y, lo, TEXT, TEXT_SCALE);
      draw_text(image, x1 - text_width(hi, TEXT_SCALE), y, hi, TEXT, TEXT_SCALE);
    }
  }

  for (const auto& p : options.markers) {
    const Eigen::Vector2i at = out.pixel_of(p);
    if (at.x() >= 0 && at.y() >= 0 && at.x() < out.slice_width && at.y() < out.slice_height)
      draw_marker(image, at, options.marker_shape);
  }
  return out;
}

} // namespace framesim::io

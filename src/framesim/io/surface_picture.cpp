#include "framesim/io/surface_picture.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/io/bitmap_font.hpp"
#include "framesim/io/colormap.hpp"

namespace framesim::io {

namespace {

constexpr int MARGIN = 20;
constexpr int TITLE_HEIGHT = 24;
constexpr int BAR_HEIGHT = 44;
const Rgb BACKGROUND{255, 255, 255};
const Rgb SILHOUETTE{215, 215, 215};
const Rgb TEXT{20, 20, 20};

/// Fills the triangle (a, b, c) in pixel coordinates with `colour`.
void fill_triangle(RasterImage& image, const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                   Rgb colour) {
  const double area = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  if (std::abs(area) < 1e-12)
    return;
  const int x0 = std::max(0, static_cast<int>(std::floor(std::min({a.x(), b.x(), c.x()}))));
  const int x1 = std::min(image.width - 1, static_cast<int>(std::ceil(std::max({a.x(), b.x(), c.x()}))));
  const int y0 = std::max(0, static_cast<int>(std::floor(std::min({a.y(), b.y(), c.y()}))));
  const int y1 = std::min(image.height - 1, static_cast<int>(std::ceil(std::max({a.y(), b.y(), c.y()}))));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d p(x + 0.5, y + 0.5);
      const double w0 = ((b - p).x() * (c - p).y() - (b - p).y() * (c - p).x()) / area;
      const double w1 = ((c - p).x() * (a - p).y() - (c - p).y() * (a - p).x()) / area;
      const double w2 = 1.0 - w0 - w1;
      if (w0 >= -1e-9 && w1 >= -1e-9 && w2 >= -1e-9)
        image.set(x, y, colour);
    }
}

Rgb shade(Rgb c, double factor) {
  const auto s = [&](std::uint8_t v) { return static_cast<std::uint8_t>(std::clamp(v * factor, 0.0, 255.0)); };
  return {s(c.r), s(c.g), s(c.b)};
}

} // namespace

RasterImage surface_picture(std::span<const Eigen::Vector3d> vertices,
                            std::span<const Eigen::Vector3d> reference_vertices,
                            std::span<const std::array<std::int32_t, 4>> quads, std::span<const double> values,
                            const SurfacePictureOptions& options) {
  FRAMESIM_CHECK(values.size() == quads.size(), "{} values for {} quads", values.size(), quads.size());
  FRAMESIM_CHECK(options.view_axis >= 0 && options.view_axis < 3, "view axis {}", options.view_axis);
  const int u = options.view_axis == 0 ? 1 : 0;
  const int v = options.view_axis == 2 ? 1 : 2;
  Eigen::AlignedBox2d box;
  for (const auto& x : vertices)
    box.extend(Eigen::Vector2d(x[u], x[v]));
  for (const auto& x : reference_vertices)
    box.extend(Eigen::Vector2d(x[u], x[v]));
  if (box.isEmpty())
    box.extend(Eigen::Vector2d::Zero());
  const Eigen::Vector2d extent = box.sizes().cwiseMax(1e-12);
  const double scale = options.width / std::max(extent.x(), extent.y());
  const int plot_w = std::max(1, static_cast<int>(std::ceil(extent.x() * scale)));
  const int plot_h = std::max(1, static_cast<int>(std::ceil(extent.y() * scale)));
  RasterImage image =
      RasterImage::filled(plot_w + 2 * MARGIN, plot_h + 2 * MARGIN + TITLE_HEIGHT + BAR_HEIGHT, BACKGROUND);
  const auto pixel = [&](const Eigen::Vector3d& x) {
    return Eigen::Vector2d(MARGIN + (x[u] - box.min().x()) * scale,
                           TITLE_HEIGHT + MARGIN + plot_h - (x[v] - box.min().y()) * scale);
  };
  const auto draw_quad = [&](std::span<const Eigen::Vector3d> xs, const std::array<std::int32_t, 4>& q, Rgb colour) {
    const Eigen::Vector2d a = pixel(xs[static_cast<std::size_t>(q[0])]);
    const Eigen::Vector2d b = pixel(xs[static_cast<std::size_t>(q[1])]);
    const Eigen::Vector2d c = pixel(xs[static_cast<std::size_t>(q[2])]);
    const Eigen::Vector2d d = pixel(xs[static_cast<std::size_t>(q[3])]);
    fill_triangle(image, a, b, c, colour);
    fill_triangle(image, a, c, d, colour);
  };
  if (reference_vertices.size() == vertices.size())
    for (const auto& q : quads)
      draw_quad(reference_vertices, q, SILHOUETTE);

  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (double x : values)
    if (std::isfinite(x) && (!options.log_scale || x > 0.0)) {
      lo = std::min(lo, x);
      hi = std::max(hi, x);
    }
  if (!std::isfinite(lo))
    lo = hi = 0.0;
  // Painter's order: farthest first (the viewer is on the negative side of the view axis).
  std::vector<std::size_t> order(quads.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::vector<double> depth(quads.size());
  for (std::size_t i = 0; i < quads.size(); ++i) {
    double d = 0.0;
    for (std::int32_t k : quads[i])
      d += vertices[static_cast<std::size_t>(k)][options.view_axis];
    depth[i] = d;
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return depth[a] > depth[b]; });
  for (std::size_t i : order) {
    const auto& q = quads[i];
    const Eigen::Vector3d& p0 = vertices[static_cast<std::size_t>(q[0])];
    const Eigen::Vector3d n = (vertices[static_cast<std::size_t>(q[1])] - p0)
                                  .cross(vertices[static_cast<std::size_t>(q[3])] - p0)
                                  .normalized();
    const double facing = std::isfinite(n[options.view_axis]) ? std::abs(n[options.view_axis]) : 1.0;
    const double t = std::isnan(values[i]) ? std::nan("") : normalise(values[i], lo, hi, options.log_scale && lo > 0.0);
    draw_quad(vertices, q, shade(viridis(t), 0.55 + 0.45 * facing));
  }

  draw_text(image, MARGIN, 6, options.title, TEXT, 2);
  const int bar_y = TITLE_HEIGHT + 2 * MARGIN + plot_h;
  const int bar_w = std::max(100, plot_w / 2);
  for (int x = 0; x < bar_w; ++x)
    image.fill_rect(MARGIN + x, bar_y, 1, 12, viridis(static_cast<double>(x) / (bar_w - 1)));
  draw_text(image, MARGIN, bar_y + 16, fmt::format("{:.3g}", lo), TEXT);
  const std::string hi_text = fmt::format("{:.3g}", hi);
  draw_text(image, MARGIN + bar_w - 6 * static_cast<int>(hi_text.size()), bar_y + 16, hi_text, TEXT);
  draw_text(image, MARGIN + bar_w + 12, bar_y + 2, options.value_name + (options.log_scale ? " (log)" : ""), TEXT);
  return image;
}

} // namespace framesim::io

#pragma once
/// Pictures of one slice of a per-voxel field (E, labels, distances, weights) with markers and a colour bar.
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framesim/geometry/voxel_grid.hpp"
#include "framesim/io/raster_image.hpp"
#include "framesim/io/rgb.hpp"

namespace framesim::io {

/// How voxel values become colours.
enum class SliceColouring {
  LINEAR,     ///< viridis over [min, max]
  LOG,        ///< viridis over [log10 min, log10 max] (for E spanning decades); values <= 0 get the low colour
  CATEGORICAL ///< categorical(round(value)): one distinct colour per label, with a legend instead of a colour bar
};

/// Marker drawn at a projected 3D point: white with a black outline, about 15 pixels across.
enum class MarkerShape { CROSS, CIRCLE };

/// Options of render_slice().
struct SliceOptions {
  int axis = 2;   ///< the slice is perpendicular to x (0), y (1) or z (2)
  int index = -1; ///< voxel index along `axis`; -1 picks the middle slice, dims[axis] / 2
  SliceColouring colouring = SliceColouring::LINEAR;
  std::optional<double> min;  ///< low end of the colour range; default: smallest finite value of the inside voxels
  std::optional<double> max;  ///< high end; default: largest finite value of the inside voxels (of the whole volume,
                              ///< so slices of one field share a scale)
  Rgb outside = {40, 40, 40}; ///< colour of voxels outside the object
  int target_size = 800;      ///< aimed length in pixels of the slice's longer side (voxels become integer blocks)
  std::vector<Eigen::Vector3d> markers; ///< points (metres) drawn where they project onto the slice plane
  MarkerShape marker_shape = MarkerShape::CROSS;
  std::string title;                    ///< e.g. "E [Pa]"; " (log)" is appended for the LOG colouring
  std::vector<std::string> label_names; ///< CATEGORICAL legend text per label (the label number when missing)
  bool colour_bar = true;               ///< draw the colour bar (or legend) panel below the slice
};

/// A rendered slice and how it maps space to pixels.
struct SliceImage {
  RasterImage image;    ///< RGB; the slice occupies the top-left slice_width × slice_height
  int axis = 2;         ///< as rendered
  int index = 0;        ///< as rendered
  int u_axis = 0;       ///< grid axis drawn left → right
  int v_axis = 1;       ///< grid axis drawn bottom → top
  int block_u = 1;      ///< pixels per voxel along u
  int block_v = 1;      ///< pixels per voxel along v
  int slice_width = 0;  ///< dims[u] · block_u
  int slice_height = 0; ///< dims[v] · block_v
  double min = 0.0;     ///< colour range used (not set for CATEGORICAL)
  double max = 1.0;
  geometry::VoxelGrid grid; ///< the grid rendered

  /// Pixel (x right, y down) where point `p` (metres) projects, possibly outside the slice area.
  [[nodiscard]] Eigen::Vector2i pixel_of(const Eigen::Vector3d& p) const;
};

/// Renders slice `options.index` perpendicular to `options.axis` of the per-voxel field `values` of `grid`.
///
/// Each voxel becomes a block_u × block_v block of pixels with block sizes proportional to the voxel's physical
/// size (so anisotropic grids keep their aspect; blocks are integers, so the aspect is exact up to rounding to
/// whole pixels), scaled so the longer side is close to options.target_size. The v axis points up (y for
/// z-slices, z otherwise). Outside voxels get options.outside, NaN values magenta. Below the slice a panel holds
/// the title, a viridis colour bar with its min and max written in a 5×7 pixel font, or a legend of the labels
/// present in CATEGORICAL mode. Markers are drawn last.
///
/// @param grid    the voxel grid
/// @param values  grid.voxel_count() values, linear voxel order
/// @param inside  grid.voxel_count() flags (1 inside), or empty for "all inside"
/// @throws InputError for an axis not in 0..2, an index outside [0, dims[axis]), a LOG range with min <= 0 or
///         a range with min > max.
[[nodiscard]] SliceImage render_slice(const geometry::VoxelGrid& grid, std::span<const double> values,
                                      std::span<const std::uint8_t> inside, const SliceOptions& options);

} // namespace framesim::io

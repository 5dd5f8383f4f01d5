#pragma once
/// A picture of a quad surface seen along a coordinate axis (orthographic), coloured by a per-quad value: the
/// PNG `framesim run` writes of the deformed object, so a result can be looked at without ParaView.
#include <array>
#include <cstdint>
#include <span>
#include <string>

#include <Eigen/Core>

#include "framesim/io/raster_image.hpp"

namespace framesim::io {

struct SurfacePictureOptions {
  int view_axis = 1;      ///< the axis the viewer looks along (0 x, 1 y, 2 z); the picture shows the other two
  int width = 800;        ///< pixels of the longer side of the object's extent (the picture adds margins)
  std::string title;      ///< drawn at the top
  std::string value_name; ///< the colour bar's caption, e.g. "von Mises [Pa]"
  bool log_scale = false; ///< colour by log10(value) (values <= 0 take the lowest colour)
};

/// Draws `quads` over `vertices` (metres) seen along options.view_axis from the negative side (nearest quads
/// last), filled with viridis(value) shaded by the quad's facing, above a grey silhouette of `reference_vertices`
/// (the rest shape; same quads; may be empty), with a colour bar giving the value range. Axes: the lower-numbered
/// of the two remaining axes runs right, the other up. `values`: one per quad (NaN is drawn magenta).
RasterImage surface_picture(std::span<const Eigen::Vector3d> vertices,
                            std::span<const Eigen::Vector3d> reference_vertices,
                            std::span<const std::array<std::int32_t, 4>> quads, std::span<const double> values,
                            const SurfacePictureOptions& options);

} // namespace framesim::io

#pragma once
/// The --rebuild option of framesim-view: a scripted press of the panel's Rebuild button (tests, demos).
#include <array>
#include <string>

namespace framesim::viewer {

/// The shape-function types the viewer rebuilds with, in the order of its menu (scene `shape_functions.type`).
inline constexpr std::array<const char*, 4> SHAPE_FUNCTION_TYPES = {"voronoi", "shepard", "hat", "harmonic"};

/// At rendered frame `at_frame`, rebuild with `frames` frames in all and shape functions
/// SHAPE_FUNCTION_TYPES[shape_type].
struct RebuildScript {
  int at_frame = 0;
  int frames = 1;
  int shape_type = 0;
};

/// Parses "K:N[:voronoi|shepard|hat|harmonic]" (K >= 0, N >= 1; the type defaults to voronoi). Throws InputError naming
/// the option, the text and what is expected.
RebuildScript parse_rebuild_script(const std::string& text);

} // namespace framesim::viewer

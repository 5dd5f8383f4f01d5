#pragma once
/// The --rebuild option of framesim-view: a scripted press of the panel's Rebuild button (tests, demos).
#include <string>

namespace framesim::viewer {

/// At rendered frame `at_frame`, rebuild with `frames` frames in all and shape functions `shape_type`
/// (0 voronoi, 1 shepard, 2 hat).
struct RebuildScript {
  int at_frame = 0;
  int frames = 1;
  int shape_type = 0;
};

/// Parses "K:N[:voronoi|shepard|hat]" (K >= 0, N >= 1; the type defaults to voronoi). Throws InputError naming the
/// option, the text and what is expected.
RebuildScript parse_rebuild_script(const std::string& text);

} // namespace framesim::viewer

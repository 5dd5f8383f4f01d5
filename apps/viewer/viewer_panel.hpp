#pragma once
/// The Dear ImGui side of the viewer: the control panel, the colour legend and the statistics readout.
#include <string>

#include "core/simulation_worker.hpp"
#include "core/view_surface.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::viewer {

/// What the panel edits (the window applies it).
struct PanelState {
  simulation::LiveSettings live;
  double drag_stiffness = 1.0; ///< N/m
  ColourField colour = ColourField::NONE;
  int frame = 0;       ///< frame of FRAME_WEIGHT
  int frame_count = 0; ///< frames requested for a rebuild (automatic ones + user frames, as /frames/count)
  int shape_type = 0;  ///< index into SHAPE_FUNCTION_TYPES (rebuild)
  bool show_frames = false, show_samples = false, show_rest = false, wireframe = false;
};

/// What the user asked for in this frame.
struct PanelActions {
  bool toggle_play = false, step = false, reset = false, reset_view = false;
  bool live_changed = false, drag_stiffness_changed = false, rebuild = false;
};

/// The colour map's range, for the legend: [lo, hi] in the field's unit, log10 scale for E.
struct LegendRange {
  double lo = 0.0, hi = 1.0;
  bool log_scale = false;
};

/// Everything the readout shows.
struct Readout {
  double render_fps = 0.0;
  WorkerSnapshot snapshot;
  std::string model;    ///< "12 frames, 240 samples, voxel boundary (5,120 triangles)"
  std::string progress; ///< a rebuild in progress ("voronoi weights 40%"), empty otherwise
  double progress_fraction = -1.0;
  std::string rebuild_error;
};

/// Draws the control panel; `frames` is the model's frame count (for the weight's frame slider).
PanelActions draw_panel(PanelState& state, int frames, bool playing, bool rebuilding);
void draw_legend(ColourField field, const LegendRange& range, int frame);
void draw_readout(const Readout& readout);

} // namespace framesim::viewer

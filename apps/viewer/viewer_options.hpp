#pragma once
/// What framesim-view is asked to do (its command line).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/drag_script.hpp"
#include "core/rebuild_script.hpp"
#include "core/view_surface.hpp"

namespace framesim::viewer {

struct ViewerOptions {
  std::filesystem::path scene;
  std::vector<std::string> overrides; ///< --set path=value, as for framesim run
  int width = 1280;                   ///< window and screenshot size, pixels
  int height = 720;
  std::filesystem::path screenshot;       ///< --screenshot: save the last of `frames` frames here and exit
  std::filesystem::path record;           ///< --record: a PNG per frame here (and an MP4 when ffmpeg exists)
  int frames = 0;                         ///< frames to render before exiting (0: until the window closes)
  int newton_iterations = -1;             ///< >= 0: LiveSettings::newton_iterations from the start (-1: the scene's)
  int max_fps = 60;                       ///< interactive: at most this many frames per second (0: no limit)
  int steps_per_frame = 1;                ///< headless (screenshot/record with frames): steps per rendered frame
  std::optional<RebuildScript> rebuild;   ///< --rebuild: press Rebuild at a frame (tests, demos)
  std::optional<DragScript> drag;         ///< --drag: grab this material point and pull it by the offset
  ColourField colour = ColourField::NONE; ///< initial colour map
  int frame = 0;                          ///< frame whose weight FRAME_WEIGHT shows
  bool show_frames = false, show_samples = false, show_rest = false;
  bool play = true; ///< start playing (interactive)
  [[nodiscard]] bool headless() const { return !screenshot.empty() || (!record.empty() && frames > 0); }
};

/// Opens the window and runs until it is closed (or, headless, until `frames` frames are rendered). Returns the
/// process exit code. Throws InputError for a bad scene, std::runtime_error when no OpenGL 3.3 window opens.
int run_viewer(const ViewerOptions& options);

} // namespace framesim::viewer

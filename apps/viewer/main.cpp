// framesim-view: open a scene, see the object, grab it with the mouse and pull.
#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>
#include <tbb/global_control.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/solve/blas_threads.hpp"
#include "viewer_options.hpp"

int main(int argc, char** argv) {
  namespace fv = framesim::viewer;
  CLI::App app{"framesim-view: interactive frame-based simulation (drag the object with the left mouse button)"};
  fv::ViewerOptions options;
  std::string drag, colour = "none";
  bool quiet = false, paused = false;
  int threads = 0;
  app.add_option("scene", options.scene, "scene JSON file")->required();
  app.add_option("--set", options.overrides, "override a scene value, path=value (as framesim run --set)");
  app.add_option("--width", options.width, "window width, pixels")->check(CLI::Range(64, 8192));
  app.add_option("--height", options.height, "window height, pixels")->check(CLI::Range(64, 8192));
  app.add_option("--screenshot", options.screenshot, "render --frames frames off-screen, save the last as PNG, exit");
  app.add_option("--frames", options.frames, "frames to render before exiting (default 60 with --screenshot)")
      ->check(CLI::Range(1, 1000000));
  app.add_option("--steps-per-frame", options.steps_per_frame,
                 "headless: simulation steps per rendered frame (default 1)")
      ->check(CLI::Range(0, 10000));
  app.add_option("--newton-iterations", options.newton_iterations,
                 "Newton iterations per step: 0 converges as the scene says, N >= 1 takes N and accepts the step "
                 "(real time; 1 is the linearly implicit Euler step)")
      ->check(CLI::Range(0, 100));
  app.add_option("--max-fps", options.max_fps, "interactive: at most this many frames per second (0: no limit)")
      ->check(CLI::Range(0, 1000));
  app.add_option("--drag", drag, "grab material point x,y,z and pull it by dx,dy,dz: \"x,y,z:dx,dy,dz\" (metres)");
  std::string rebuild;
  app.add_option("--rebuild", rebuild,
                 "press Rebuild at rendered frame K with N frames and a shape-function type: "
                 "\"K:N[:voronoi|shepard|hat|harmonic]\"");
  app.add_option("--record", options.record,
                 "write every frame as DIR/frame_NNNNNN.png (and DIR/movie.mp4 with ffmpeg)");
  app.add_option("--colour", colour, "colour map: none, E, stress, weight, voronoi")
      ->check(CLI::IsMember({"none", "E", "stress", "weight", "voronoi"}));
  app.add_option("--frame", options.frame, "frame whose weight --colour weight shows")->check(CLI::NonNegativeNumber);
  app.add_flag("--show-frames", options.show_frames, "draw the frames as axis gizmos");
  app.add_flag("--show-samples", options.show_samples, "draw the integration samples as points");
  app.add_flag("--show-rest", options.show_rest, "draw the rest shape as a wireframe");
  app.add_flag("--paused", paused, "start paused (interactive)");
  app.add_flag("-q,--quiet", quiet, "only print warnings and errors");
  app.add_option("-j,--threads", threads, "worker threads (0: all cores)")->check(CLI::NonNegativeNumber);
  try {
    app.parse(argc, argv);
    framesim::logger().set_level(quiet ? spdlog::level::warn : spdlog::level::info);
    if (!drag.empty())
      options.drag = fv::parse_drag_script(drag);
    if (!rebuild.empty())
      options.rebuild = fv::parse_rebuild_script(rebuild);
    const std::map<std::string, fv::ColourField> colours = {{"none", fv::ColourField::NONE},
                                                            {"E", fv::ColourField::YOUNGS_MODULUS},
                                                            {"stress", fv::ColourField::VON_MISES},
                                                            {"weight", fv::ColourField::FRAME_WEIGHT},
                                                            {"voronoi", fv::ColourField::VORONOI}};
    options.colour = colours.at(colour);
    options.play = !paused;
    if (!options.screenshot.empty() && options.frames == 0)
      options.frames = 60;
    const tbb::global_control limit(
        tbb::global_control::max_allowed_parallelism,
        threads > 0 ? static_cast<std::size_t>(threads)
                    : tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    if (threads > 0)
      framesim::solve::set_blas_threads(threads);
    return fv::run_viewer(options);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const framesim::InputError& e) {
    std::fprintf(stderr, "framesim-view: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "framesim-view: %s\n", e.what());
    return 3;
  }
}

#include "framesim/model/precomputation.hpp"

#include <chrono>

#include "framesim/core/log.hpp"
#include "framesim/material/rasterize_shapes.hpp"
#include "framesim/shape_functions/build_shape_functions.hpp"

namespace framesim::model {

namespace {
class Stopwatch {
public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - m_last).count();
    m_last = now;
    return s;
  }

private:
  std::chrono::steady_clock::time_point m_last = std::chrono::steady_clock::now();
};
} // namespace

Precomputation precompute_stages(const scenefile::Scene& scene, bool frames) {
  Precomputation out;
  Stopwatch clock;
  out.material = scene.volume ? material::paint_shapes(*scene.volume, scene.materials, scene.shapes)
                              : material::rasterize_shapes(scene.grid, scene.materials, scene.shapes);
  out.timings.push_back({"material", clock.lap()});
  logger().info("material image: {} x {} x {} voxels, {} inside ({:.3f} s)", scene.grid.dims.x(), scene.grid.dims.y(),
                scene.grid.dims.z(), out.material.inside_count(), out.timings.back().seconds);

  if (!frames)
    return out;
  out.placement = placement::place_frames(out.material, scene.user_frames, scene.placement);
  out.timings.push_back({"frame placement", clock.lap()});
  logger().info("frames: {} ({} user), {} Lloyd iterations{} ({:.3f} s)", out.placement.frames.size(),
                scene.user_frames.size(), out.placement.lloyd_iterations, out.placement.converged ? ", converged" : "",
                out.timings.back().seconds);

  out.shape_functions =
      shape_functions::build_shape_functions(out.material, out.placement.frames, scene.shape_functions, &out.voronoi);
  out.timings.push_back({"shape functions", clock.lap()});
  logger().info("shape functions: {}, {} influences per voxel ({:.3f} s)",
                shape_functions::to_string(scene.shape_functions.kind), scene.shape_functions.influences,
                out.timings.back().seconds);
  return out;
}

} // namespace framesim::model

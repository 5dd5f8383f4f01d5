#include "framesim/model/precomputation.hpp"

#include <chrono>
#include <cstdint>
#include <string_view>

#include <fmt/format.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/core/memory.hpp"
#include "framesim/material/rasterize_shapes.hpp"
#include "framesim/placement/stiff_components.hpp"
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

std::vector<placement::FrameSource> frame_sources(const scenefile::Scene& scene,
                                                  const material::MaterialImage& material) {
  std::vector<placement::FrameSource> sources = scene.user_frames;
  if (!scene.stiff_components.enabled)
    return sources;
  // Which user region frame holds each voxel (the first one, in file order), or −1.
  std::vector<std::int32_t> holder(static_cast<std::size_t>(material.grid.voxel_count()), -1);
  for (std::size_t i = 0; i < scene.user_frames.size(); ++i)
    if (scene.user_frames[i].kind == placement::FrameSource::Kind::REGION)
      for (const std::int64_t v : placement::resolve_frame_source(material, scene.user_frames[i]).seed_voxels)
        if (holder[static_cast<std::size_t>(v)] < 0)
          holder[static_cast<std::size_t>(v)] = static_cast<std::int32_t>(i);
  std::vector<placement::FrameSource> stiff = placement::stiff_components(material, scene.stiff_components, {});
  int rigid = 0;
  for (placement::FrameSource& source : stiff) {
    // A stiff component that reaches into a user's region (a clamp, a grip) belongs to that region: the bone of a
    // clamped finger continues into the clamp, and cut at the clamp's face it would hinge there instead.
    std::int32_t attached = -1;
    for (const std::int64_t v : source.voxels)
      if (holder[static_cast<std::size_t>(v)] >= 0) {
        attached = holder[static_cast<std::size_t>(v)];
        break;
      }
    if (attached >= 0) {
      std::vector<std::int64_t>& extra = sources[static_cast<std::size_t>(attached)].voxels;
      for (const std::int64_t v : source.voxels)
        if (holder[static_cast<std::size_t>(v)] < 0)
          extra.push_back(v);
      logger().info("rigid components: {} voxels of stiff material joined to region frame '{}'", source.voxels.size(),
                    sources[static_cast<std::size_t>(attached)].name);
      continue;
    }
    source.name = fmt::format("rigid_{}", rigid++);
    for (const placement::FrameSource& user : scene.user_frames)
      if (user.name == source.name)
        throw InputError(fmt::format("{}: a user frame is named \"{}\", the name of a rigid component; rename it",
                                     user.where, user.name));
    sources.push_back(std::move(source));
  }
  return sources;
}

namespace {

/// Bytes per grid voxel of the material image (E, ν, ρ, inside, label) and its rasterisation.
constexpr double MATERIAL_BYTES_PER_VOXEL = 3 * sizeof(double) + 1 + sizeof(std::int32_t);
/// Bytes per grid voxel and influence slot of the shape functions: frame index, weight and gradient (36 B), the
/// Hessian (72 B) when fitted, and the distance fields they are computed from (measured: docs/design/022).
constexpr double SHAPE_BYTES_PER_SLOT = 36.0 + 24.0;
constexpr double SHAPE_HESSIAN_BYTES_PER_SLOT = 72.0;

constexpr std::string_view GRID_ADVICE =
    "use a larger /grid/voxel_size or smaller /grid/bounds (memory grows with the voxel count), or raise --max-memory";

} // namespace

Precomputation precompute_stages(const scenefile::Scene& scene, bool frames) {
  Precomputation out;
  Stopwatch clock;
  const double voxels = scene.grid.dims.cast<double>().prod();
  require_memory(
      fmt::format("the {} x {} x {} material image", scene.grid.dims.x(), scene.grid.dims.y(), scene.grid.dims.z()),
      voxels * MATERIAL_BYTES_PER_VOXEL, GRID_ADVICE);
  out.material = scene.volume ? material::paint_shapes(*scene.volume, scene.materials, scene.shapes)
                              : material::rasterize_shapes(scene.grid, scene.materials, scene.shapes);
  out.timings.push_back({"material", clock.lap()});
  logger().info("material image: {} x {} x {} voxels, {} inside ({:.3f} s)", scene.grid.dims.x(), scene.grid.dims.y(),
                scene.grid.dims.z(), out.material.inside_count(), out.timings.back().seconds);

  if (!frames)
    return out;
  const std::vector<placement::FrameSource> sources = frame_sources(scene, out.material);
  out.placement = placement::place_frames(out.material, sources, scene.placement);
  out.timings.push_back({"frame placement", clock.lap()});
  logger().info("frames: {} ({} user), {} Lloyd iterations{} ({:.3f} s)", out.placement.frames.size(), sources.size(),
                out.placement.lloyd_iterations, out.placement.converged ? ", converged" : "",
                out.timings.back().seconds);

  const double slot_bytes =
      SHAPE_BYTES_PER_SLOT + (scene.shape_functions.hessians ? SHAPE_HESSIAN_BYTES_PER_SLOT : 0.0);
  require_memory(fmt::format("the shape functions of {} frames, {} influences per voxel on {:.3g} voxels",
                             out.placement.frames.size(), scene.shape_functions.influences, voxels),
                 voxels * scene.shape_functions.influences * slot_bytes, GRID_ADVICE);
  out.shape_functions =
      shape_functions::build_shape_functions(out.material, out.placement.frames, scene.shape_functions, &out.voronoi);
  out.timings.push_back({"shape functions", clock.lap()});
  logger().info("shape functions: {}, {} influences per voxel ({:.3f} s)",
                shape_functions::to_string(scene.shape_functions.kind), scene.shape_functions.influences,
                out.timings.back().seconds);
  return out;
}

} // namespace framesim::model

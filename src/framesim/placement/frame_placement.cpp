/// place_frames(): user frames fixed, automatic frames by farthest-point insertion then Lloyd relaxation.
#include "framesim/placement/frame_placement.hpp"

#include <algorithm>
#include <random>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/placement/farthest_point_insertion.hpp"
#include "framesim/placement/lloyd_relaxation.hpp"

namespace framesim::placement {

namespace {

std::vector<std::int64_t> inside_voxel_list(const material::MaterialImage& material) {
  std::vector<std::int64_t> inside;
  for (std::size_t v = 0; v < material.inside.size(); ++v)
    if (material.inside[v] != 0)
      inside.push_back(static_cast<std::int64_t>(v));
  return inside;
}

std::int64_t occupied_voxel_count(const std::vector<Frame>& frames) {
  std::vector<std::int64_t> voxels;
  for (const Frame& f : frames)
    voxels.insert(voxels.end(), f.seed_voxels.begin(), f.seed_voxels.end());
  std::sort(voxels.begin(), voxels.end());
  return std::unique(voxels.begin(), voxels.end()) - voxels.begin();
}

} // namespace

std::vector<distance::Seed> frame_seeds(std::span<const Frame> frames) {
  std::vector<distance::Seed> seeds;
  for (std::size_t i = 0; i < frames.size(); ++i)
    for (const std::int64_t v : frames[i].seed_voxels)
      seeds.push_back({v, 0.0, static_cast<std::int32_t>(i)});
  return seeds;
}

FramePlacement place_frames(const material::MaterialImage& material, std::span<const FrameSource> user_frames,
                            const PlacementOptions& options) {
  const std::string where = options.where.empty() ? std::string("frame placement") : options.where;
  if (options.count < 0)
    throw InputError(fmt::format("{}: the number of automatic frames is {}; it must be >= 0", where, options.count));
  if (options.lloyd_iterations < 0)
    throw InputError(fmt::format("{}: lloyd_iterations is {}; it must be >= 0", where, options.lloyd_iterations));
  if (user_frames.empty() && options.count == 0)
    throw InputError(fmt::format("{}: no frames: give user frames or a positive number of automatic frames", where));

  FramePlacement out;
  for (const FrameSource& source : user_frames)
    out.frames.push_back(resolve_frame_source(material, source));
  // A voxel moves with one region at most: two region frames on shared voxels would each claim it rigidly.
  {
    std::vector<std::int32_t> region_of(static_cast<std::size_t>(material.grid.voxel_count()), -1);
    for (std::size_t i = 0; i < out.frames.size(); ++i) {
      if (out.frames[i].source != FrameSource::Kind::REGION)
        continue;
      for (const std::int64_t v : out.frames[i].seed_voxels) {
        std::int32_t& owner = region_of[static_cast<std::size_t>(v)];
        if (owner >= 0) {
          const FrameSource& a = user_frames[static_cast<std::size_t>(owner)];
          const FrameSource& b = user_frames[i];
          const Eigen::Vector3d c = material.grid.centre(v);
          throw InputError(fmt::format(
              "{}: the region of frame '{}' overlaps that of frame '{}' ({}) at the voxel centred at [{:g}, {:g}, "
              "{:g}] m; a voxel moves with one region: make the regions disjoint, or give a boundary condition the "
              "same region as the frame it should hold",
              b.where, b.name, a.name, a.where, c.x(), c.y(), c.z()));
        }
        owner = static_cast<std::int32_t>(i);
      }
    }
  }

  const std::vector<std::int64_t> inside = inside_voxel_list(material);
  const std::int64_t occupied = occupied_voxel_count(out.frames);
  const auto free_voxels = static_cast<std::int64_t>(inside.size()) - occupied;
  if (options.count > free_voxels)
    throw InputError(fmt::format("{}: {} automatic frames do not fit: the object has {} inside voxels and the {} "
                                 "user frames occupy {}, leaving {}; ask for fewer frames or a finer grid",
                                 where, options.count, inside.size(), user_frames.size(), occupied, free_voxels));

  const distance::Slowness s = distance::slowness(material, options.metric);
  distance::Propagator propagator(material.grid, s.values, options.distance_method);
  int to_insert = options.count;
  if (static_cast<std::int64_t>(options.initial_voxels.size()) > options.count)
    throw InputError(fmt::format("{}: {} initial automatic frames for a count of {}", where,
                                 options.initial_voxels.size(), options.count));
  {
    std::vector<std::uint8_t> taken(material.inside.size(), 0);
    for (const Frame& f : out.frames)
      for (const std::int64_t v : f.seed_voxels)
        taken[static_cast<std::size_t>(v)] = 1;
    for (const std::int64_t v : options.initial_voxels) {
      if (v < 0 || v >= static_cast<std::int64_t>(material.inside.size()) ||
          material.inside[static_cast<std::size_t>(v)] == 0)
        throw InputError(fmt::format("{}: initial automatic frame at voxel {} is not an inside voxel", where, v));
      if (taken[static_cast<std::size_t>(v)] != 0)
        throw InputError(fmt::format("{}: initial automatic frame at voxel {} shares it with another frame", where, v));
      taken[static_cast<std::size_t>(v)] = 1;
      Frame frame;
      frame.rest_position = material.grid.centre(v);
      frame.seed_voxels = {v};
      frame.name = fmt::format("auto_{}", out.frames.size() - user_frames.size());
      out.frames.push_back(std::move(frame));
      --to_insert;
    }
  }
  if (out.frames.empty()) {
    // No user frame to start from: a random inside voxel. rng() % n rather than a std distribution keeps the
    // choice identical across standard libraries (the bias is below 2^-40 for any real grid).
    std::mt19937_64 rng(options.seed);
    const std::int64_t v = inside[static_cast<std::size_t>(rng() % inside.size())];
    Frame first;
    first.rest_position = material.grid.centre(v);
    first.seed_voxels = {v};
    first.name = "auto_0";
    out.frames.push_back(std::move(first));
    --to_insert;
  }
  propagator.run(frame_seeds(out.frames));
  insert_farthest_points(propagator, inside, to_insert, out.frames);

  if (options.method == PlacementMethod::FARTHEST_POINT_LLOYD && options.lloyd_iterations > 0) {
    Progress progress("frame placement: Lloyd relaxation", static_cast<std::size_t>(options.lloyd_iterations));
    for (int iteration = 1; iteration <= options.lloyd_iterations; ++iteration) {
      const LloydStep step = lloyd_step(material.grid, propagator.labels(), inside, out.frames, options.density);
      out.lloyd_iterations = iteration;
      logger().debug("{}: Lloyd iteration {}: {} frames moved, largest move {:.4g} m", where, iteration, step.moved,
                     step.max_move);
      progress.advance();
      if (step.moved == 0) {
        out.converged = true;
        break;
      }
      if (options.distance_method == distance::Method::DIJKSTRA) {
        // Only the moved frames' cells change: recompute those (exactly) instead of the whole object.
        std::vector<Frame> moved;
        for (const std::int32_t f : step.moved_frames)
          moved.push_back(out.frames[static_cast<std::size_t>(f)]);
        std::vector<distance::Seed> seeds = frame_seeds(moved);
        for (distance::Seed& seed : seeds)
          seed.label = step.moved_frames[static_cast<std::size_t>(seed.label)];
        propagator.replace_seeds(step.moved_frames, seeds);
      } else {
        propagator.run(frame_seeds(out.frames));
      }
    }
    progress.finish();
    if (!out.converged)
      logger().info("{}: Lloyd relaxation stopped at the cap of {} iterations with frames still moving", where,
                    options.lloyd_iterations);
  }
  out.voronoi = {propagator.distances(), propagator.labels()};
  return out;
}

} // namespace framesim::placement

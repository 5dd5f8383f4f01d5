#include "framesim/placement/lloyd_relaxation.hpp"

#include <algorithm>
#include <limits>
#include <unordered_map>
#include <utility>

#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"

namespace framesim::placement {

namespace {

// The inside voxels are cut into at most MAX_CHUNKS chunks of at least MIN_CHUNK voxels, processed in parallel;
// the chunks' partial results (#frames each) are combined in chunk order, so the result does not depend on the
// number of threads, and the strict comparisons keep the serial scan's tie rule (the lowest voxel index).
constexpr std::size_t MIN_CHUNK = std::size_t{1} << 16;
constexpr std::size_t MAX_CHUNKS = 64;

struct CellSums {
  std::vector<Eigen::Vector3d> sum;
  std::vector<double> mass;
  std::vector<std::int64_t> size;
};

struct Nearest {
  std::vector<double> distance2;
  std::vector<std::int64_t> voxel;
};

} // namespace

LloydStep lloyd_step(const geometry::VoxelGrid& grid, std::span<const std::int32_t> labels,
                     std::span<const std::int64_t> inside_voxels, std::vector<Frame>& frames,
                     std::span<const double> density) {
  const std::size_t n_frames = frames.size();
  FRAMESIM_CHECK(density.empty() || static_cast<std::int64_t>(density.size()) == grid.voxel_count(),
                 "{} densities for {} voxels", density.size(), grid.voxel_count());
  const std::size_t chunk = std::max(MIN_CHUNK, (inside_voxels.size() + MAX_CHUNKS - 1) / MAX_CHUNKS);
  const std::size_t chunks = (inside_voxels.size() + chunk - 1) / chunk;
  auto chunk_range = [&](std::size_t c) {
    return std::pair{c * chunk, std::min(inside_voxels.size(), (c + 1) * chunk)};
  };

  std::vector<CellSums> partial(chunks);
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
    CellSums& p = partial[c];
    p.sum.assign(n_frames, Eigen::Vector3d::Zero());
    p.mass.assign(n_frames, 0.0);
    p.size.assign(n_frames, 0);
    const auto [first, last] = chunk_range(c);
    for (std::size_t a = first; a < last; ++a) {
      const std::int64_t v = inside_voxels[a];
      const std::int32_t l = labels[static_cast<std::size_t>(v)];
      if (l < 0)
        continue;
      FRAMESIM_CHECK(static_cast<std::size_t>(l) < n_frames, "voxel {} has label {} but there are {} frames", v, l,
                     n_frames);
      const double rho = density.empty() ? 1.0 : density[static_cast<std::size_t>(v)];
      p.sum[static_cast<std::size_t>(l)] += rho * grid.centre(v);
      p.mass[static_cast<std::size_t>(l)] += rho;
      ++p.size[static_cast<std::size_t>(l)];
    }
  });
  std::vector<Eigen::Vector3d> sum(n_frames, Eigen::Vector3d::Zero());
  std::vector<double> cell_mass(n_frames, 0.0);
  std::vector<std::int64_t> cell_size(n_frames, 0);
  for (const CellSums& p : partial)
    for (std::size_t f = 0; f < n_frames; ++f) {
      sum[f] += p.sum[f];
      cell_mass[f] += p.mass[f];
      cell_size[f] += p.size[f];
    }
  partial.clear();
  std::vector<Eigen::Vector3d> centroid(n_frames);
  for (std::size_t f = 0; f < n_frames; ++f)
    if (cell_size[f] > 0 && cell_mass[f] > 0.0)
      centroid[f] = sum[f] / cell_mass[f];
    else
      cell_size[f] = 0; // no centroid: the frame stays

  std::unordered_map<std::int64_t, std::int32_t> occupant;
  for (std::size_t f = 0; f < n_frames; ++f)
    for (const std::int64_t v : frames[f].seed_voxels)
      occupant.emplace(v, static_cast<std::int32_t>(f));

  std::vector<Nearest> nearest(chunks);
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t c) {
    Nearest& p = nearest[c];
    p.distance2.assign(n_frames, std::numeric_limits<double>::infinity());
    p.voxel.assign(n_frames, -1);
    const auto [first, last] = chunk_range(c);
    for (std::size_t a = first; a < last; ++a) {
      const std::int64_t v = inside_voxels[a];
      const std::int32_t l = labels[static_cast<std::size_t>(v)];
      if (l < 0 || frames[static_cast<std::size_t>(l)].user)
        continue;
      const auto f = static_cast<std::size_t>(l);
      if (cell_size[f] == 0)
        continue;
      const double dist2 = (grid.centre(v) - centroid[f]).squaredNorm();
      if (dist2 < p.distance2[f]) {
        if (const auto it = occupant.find(v); it != occupant.end() && it->second != l)
          continue; // another frame sits there
        p.distance2[f] = dist2;
        p.voxel[f] = v;
      }
    }
  });
  std::vector<double> best_distance(n_frames, std::numeric_limits<double>::infinity());
  std::vector<std::int64_t> best_voxel(n_frames, -1);
  for (const Nearest& p : nearest)
    for (std::size_t f = 0; f < n_frames; ++f)
      if (p.distance2[f] < best_distance[f]) {
        best_distance[f] = p.distance2[f];
        best_voxel[f] = p.voxel[f];
      }

  LloydStep step;
  for (std::size_t f = 0; f < n_frames; ++f) {
    Frame& frame = frames[f];
    if (frame.user || best_voxel[f] < 0 || frame.seed_voxels.front() == best_voxel[f])
      continue;
    const Eigen::Vector3d target = grid.centre(best_voxel[f]);
    step.max_move = std::max(step.max_move, (target - frame.rest_position).norm());
    ++step.moved;
    step.moved_frames.push_back(static_cast<std::int32_t>(f));
    frame.seed_voxels = {best_voxel[f]};
    frame.rest_position = target;
  }
  return step;
}

} // namespace framesim::placement

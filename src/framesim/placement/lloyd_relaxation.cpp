#include "framesim/placement/lloyd_relaxation.hpp"

#include <algorithm>
#include <limits>
#include <unordered_map>

#include "framesim/core/error.hpp"

namespace framesim::placement {

LloydStep lloyd_step(const geometry::VoxelGrid& grid, std::span<const std::int32_t> labels,
                     std::span<const std::int64_t> inside_voxels, std::vector<Frame>& frames,
                     std::span<const double> density) {
  const std::size_t n_frames = frames.size();
  FRAMESIM_CHECK(density.empty() || static_cast<std::int64_t>(density.size()) == grid.voxel_count(),
                 "{} densities for {} voxels", density.size(), grid.voxel_count());
  std::vector<Eigen::Vector3d> sum(n_frames, Eigen::Vector3d::Zero());
  std::vector<double> cell_mass(n_frames, 0.0);
  std::vector<std::int64_t> cell_size(n_frames, 0);
  for (const std::int64_t v : inside_voxels) {
    const std::int32_t l = labels[static_cast<std::size_t>(v)];
    if (l < 0)
      continue;
    FRAMESIM_CHECK(static_cast<std::size_t>(l) < n_frames, "voxel {} has label {} but there are {} frames", v, l,
                   n_frames);
    const double rho = density.empty() ? 1.0 : density[static_cast<std::size_t>(v)];
    sum[static_cast<std::size_t>(l)] += rho * grid.centre(v);
    cell_mass[static_cast<std::size_t>(l)] += rho;
    ++cell_size[static_cast<std::size_t>(l)];
  }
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

  std::vector<double> best_distance(n_frames, std::numeric_limits<double>::infinity());
  std::vector<std::int64_t> best_voxel(n_frames, -1);
  for (const std::int64_t v : inside_voxels) {
    const std::int32_t l = labels[static_cast<std::size_t>(v)];
    if (l < 0 || frames[static_cast<std::size_t>(l)].user)
      continue;
    const auto f = static_cast<std::size_t>(l);
    if (cell_size[f] == 0)
      continue;
    const double dist2 = (grid.centre(v) - centroid[f]).squaredNorm();
    if (dist2 < best_distance[f]) {
      if (const auto it = occupant.find(v); it != occupant.end() && it->second != l)
        continue; // another frame sits there
      best_distance[f] = dist2;
      best_voxel[f] = v;
    }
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

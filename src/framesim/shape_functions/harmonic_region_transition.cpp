#include "framesim/shape_functions/harmonic_region_transition.hpp"

#include <algorithm>
#include <vector>

#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/distance/metric.hpp"
#include "framesim/shape_functions/harmonic_weights.hpp"
#include "framesim/shape_functions/normalization.hpp"
#include "framesim/shape_functions/region_transition.hpp"
#include "framesim/shape_functions/rigid_regions.hpp"
#include "framesim/shape_functions/top_k.hpp"
#include "framesim/shape_functions/voronoi_weights.hpp"

namespace framesim::shape_functions {

bool harmonic_region_transition_weights(const material::MaterialImage& material,
                                        std::span<const placement::Frame> frames,
                                        std::span<const std::int32_t> rigid_owners, double transition,
                                        distance::Method method, ShapeFunctions& out) {
  const geometry::VoxelGrid& grid = material.grid;
  const std::int64_t n = grid.voxel_count();
  FRAMESIM_CHECK(transition > 0.0, "region transition {} m: must be > 0", transition);
  FRAMESIM_CHECK(static_cast<std::int64_t>(rigid_owners.size()) == n, "{} rigid owners for {} voxels",
                 rigid_owners.size(), n);

  std::vector<std::int32_t> free_index; // local index -> frame index
  std::vector<placement::Frame> free_frames;
  std::vector<distance::Seed> region_seeds, free_seeds;
  std::vector<std::int32_t> free_seed_owner(static_cast<std::size_t>(n), -1);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].source == placement::FrameSource::Kind::REGION) {
      for (const std::int64_t v : frames[i].seed_voxels)
        region_seeds.push_back({v, 0.0, static_cast<std::int32_t>(i)});
      continue;
    }
    for (const std::int64_t v : frames[i].seed_voxels) {
      free_seeds.push_back({v, 0.0, static_cast<std::int32_t>(free_index.size())});
      free_seed_owner[static_cast<std::size_t>(v)] = static_cast<std::int32_t>(i);
    }
    free_index.push_back(static_cast<std::int32_t>(i));
    free_frames.push_back(frames[i]);
  }
  if (free_index.empty() || region_seeds.empty())
    return false;

  const distance::Slowness plain = distance::slowness(material, distance::Metric::EUCLIDEAN);
  {
    const distance::DistanceField reach = distance::propagate(grid, plain.values, free_seeds, method);
    for (std::int64_t v = 0; v < n; ++v) {
      const auto s = static_cast<std::size_t>(v);
      if (material.inside[s] && rigid_owners[s] < 0 && reach.label[s] < 0)
        return false;
    }
  }

  std::vector<Eigen::Vector3d> free_positions;
  for (const placement::Frame& f : free_frames)
    free_positions.push_back(f.rest_position);
  ShapeFunctions free_sf =
      allocate_shape_functions(grid, ShapeFunctionKind::HARMONIC, out.influences, false, std::move(free_positions));
  harmonic_weights(material, free_frames, {}, free_sf);

  // Geodesic distance from the regions' faces (zero length inside them), out to the transition length.
  distance::Slowness euclidean = plain;
  make_regions_rigid(rigid_owners, euclidean.values);
  const distance::DistanceField from_regions =
      distance::propagate(grid, euclidean.values, region_seeds, method, transition + grid.spacing.maxCoeff());

  const auto k = static_cast<std::size_t>(out.influences);
  tbb::parallel_for(std::int64_t{0}, n, [&](std::int64_t v) {
    const auto s = static_cast<std::size_t>(v);
    if (!material.inside[s])
      return;
    const std::size_t s0 = out.slot(v, 0);
    auto frames_v = std::span(out.frames).subspan(s0, k);
    auto weights_v = std::span(out.weights).subspan(s0, k);
    std::fill(frames_v.begin(), frames_v.end(), -1);
    std::fill(weights_v.begin(), weights_v.end(), 0.0);
    if (rigid_owners[s] >= 0) {
      insert_top_k(frames_v, weights_v, rigid_owners[s], 1.0);
      return;
    }
    if (free_seed_owner[s] >= 0) {
      insert_top_k(frames_v, weights_v, free_seed_owner[s], 1.0);
      return;
    }
    double psi = 0.0;
    if (from_regions.label[s] >= 0) {
      psi = region_transition_weight(from_regions.distance[s], transition);
      if (psi >= MIN_VORONOI_WEIGHT)
        insert_top_k(frames_v, weights_v, from_regions.label[s], psi);
    }
    for (std::size_t a = 0; a < k; ++a) {
      const std::size_t slot = free_sf.slot(v, static_cast<int>(a));
      const std::int32_t local = free_sf.frames[slot];
      const double w = (1.0 - psi) * free_sf.weights[slot];
      if (local < 0 || w < MIN_VORONOI_WEIGHT)
        continue;
      insert_top_k(frames_v, weights_v, free_index[static_cast<std::size_t>(local)], w);
    }
    normalize_weights(out, v);
  });
  return true;
}

} // namespace framesim::shape_functions

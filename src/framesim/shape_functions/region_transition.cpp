#include "framesim/shape_functions/region_transition.hpp"

#include <algorithm>
#include <functional>
#include <vector>

#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/shape_functions/harmonic_weights.hpp"
#include "framesim/shape_functions/normalization.hpp"
#include "framesim/shape_functions/rigid_regions.hpp"
#include "framesim/shape_functions/top_k.hpp"
#include "framesim/shape_functions/voronoi_weights.hpp"

namespace framesim::shape_functions {

namespace {

/// Fills `free_sf` (allocated for the free frames, in their order) with the free frames' weights w̃_i.
using FreeWeights = std::function<void(std::span<const placement::Frame> free_frames, ShapeFunctions& free_sf)>;

/// The scheme of region_transition_weights() with the free frames' weights of kind `free_kind` from
/// `free_weights`. `reach_slowness`: the metric in which every deformable voxel must be reached by a free frame.
bool transition_weights(const material::MaterialImage& material, std::span<const double> reach_slowness,
                        std::span<const placement::Frame> frames, std::span<const std::int32_t> rigid_owners,
                        double transition, distance::Method method, ShapeFunctionKind free_kind,
                        const FreeWeights& free_weights, ShapeFunctions& out) {
  const geometry::VoxelGrid& grid = material.grid;
  const std::int64_t n = grid.voxel_count();
  FRAMESIM_CHECK(transition > 0.0, "region transition {} m: must be > 0", transition);
  FRAMESIM_CHECK(static_cast<std::int64_t>(rigid_owners.size()) == n, "{} rigid owners for {} voxels",
                 rigid_owners.size(), n);

  std::vector<std::int32_t> free_index; // local index -> frame index
  std::vector<distance::Seed> region_seeds;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].source == placement::FrameSource::Kind::REGION) {
      for (const std::int64_t v : frames[i].seed_voxels)
        region_seeds.push_back({v, 0.0, static_cast<std::int32_t>(i)});
    } else {
      free_index.push_back(static_cast<std::int32_t>(i));
    }
  }
  if (free_index.empty() || region_seeds.empty())
    return false;

  std::vector<placement::Frame> free_frames;
  std::vector<Eigen::Vector3d> free_positions;
  std::vector<distance::Seed> free_seeds;
  std::vector<std::int32_t> free_seed_owner(static_cast<std::size_t>(n), -1);
  for (std::size_t a = 0; a < free_index.size(); ++a) {
    const placement::Frame& f = frames[static_cast<std::size_t>(free_index[a])];
    free_frames.push_back(f);
    free_positions.push_back(f.rest_position);
    for (const std::int64_t v : f.seed_voxels) {
      free_seeds.push_back({v, 0.0, static_cast<std::int32_t>(a)});
      free_seed_owner[static_cast<std::size_t>(v)] = free_index[a];
    }
  }
  // Every deformable voxel must be reached by a free frame (a part held only by region frames keeps the plain
  // weights).
  {
    const distance::DistanceField reach = distance::propagate(grid, reach_slowness, free_seeds, method);
    for (std::int64_t v = 0; v < n; ++v) {
      const auto s = static_cast<std::size_t>(v);
      if (material.inside[s] && rigid_owners[s] < 0 && reach.label[s] < 0)
        return false;
    }
  }

  ShapeFunctions free_sf = allocate_shape_functions(grid, free_kind, out.influences, false, std::move(free_positions));
  free_weights(free_frames, free_sf);

  // Geodesic distance from the regions' faces (zero compliance inside them), out to the transition length.
  distance::Slowness euclidean = distance::slowness(material, distance::Metric::EUCLIDEAN);
  make_regions_rigid(rigid_owners, euclidean.values);
  const distance::DistanceField from_regions =
      distance::propagate(grid, euclidean.values, region_seeds, method, transition + grid.spacing.maxCoeff());

  const int k = out.influences;
  tbb::parallel_for(std::int64_t{0}, n, [&](std::int64_t v) {
    const auto s = static_cast<std::size_t>(v);
    if (!material.inside[s])
      return;
    const std::size_t s0 = out.slot(v, 0);
    auto frames_v = std::span(out.frames).subspan(s0, static_cast<std::size_t>(k));
    auto weights_v = std::span(out.weights).subspan(s0, static_cast<std::size_t>(k));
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
    for (int a = 0; a < k; ++a) {
      const std::size_t slot = free_sf.slot(v, a);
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

} // namespace

double region_transition_weight(double distance, double transition) {
  if (!(distance > 0.0))
    return 1.0;
  return std::clamp(1.0 - distance / transition, 0.0, 1.0);
}

bool region_transition_weights(const material::MaterialImage& material, std::span<const double> slowness,
                               std::span<const placement::Frame> frames, std::span<const std::int32_t> rigid_owners,
                               double transition, distance::Method method, ShapeFunctions& out) {
  const auto voronoi = [&](std::span<const placement::Frame> free_frames, ShapeFunctions& free_sf) {
    distance::DistanceField free_cells;
    voronoi_weights(material, slowness, free_frames, method, free_sf, free_cells);
  };
  if (!transition_weights(material, slowness, frames, rigid_owners, transition, method, ShapeFunctionKind::VORONOI,
                          voronoi, out))
    return false;
  const auto region_frames = std::count_if(frames.begin(), frames.end(), [](const placement::Frame& f) {
    return f.source == placement::FrameSource::Kind::REGION;
  });
  logger().debug("region transition weights: {} region frames kept within {:.4g} m of their regions", region_frames,
                 transition);
  return true;
}

bool harmonic_region_transition_weights(const material::MaterialImage& material,
                                        std::span<const placement::Frame> frames,
                                        std::span<const std::int32_t> rigid_owners, double transition,
                                        distance::Method method, ShapeFunctions& out) {
  // The regions are ordinary material for the free frames' weights: no Dirichlet node, their own E.
  const distance::Slowness plain = distance::slowness(material, distance::Metric::EUCLIDEAN);
  const auto harmonic = [&](std::span<const placement::Frame> free_frames, ShapeFunctions& free_sf) {
    harmonic_weights(material, free_frames, {}, free_sf);
  };
  return transition_weights(material, plain.values, frames, rigid_owners, transition, method,
                            ShapeFunctionKind::HARMONIC, harmonic, out);
}

} // namespace framesim::shape_functions

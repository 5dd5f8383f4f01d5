#include "framesim/shape_functions/build_shape_functions.hpp"

#include <algorithm>
#include <cmath>

#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/distance/metric.hpp"
#include "framesim/shape_functions/harmonic_weights.hpp"
#include "framesim/shape_functions/image_weights.hpp"
#include "framesim/shape_functions/kernel_weights.hpp"
#include "framesim/shape_functions/region_transition.hpp"
#include "framesim/shape_functions/rigid_regions.hpp"
#include "framesim/shape_functions/voronoi_weights.hpp"
#include "framesim/shape_functions/weight_fit.hpp"

namespace framesim::shape_functions {

namespace {

void validate(const ShapeFunctionOptions& options, std::size_t frame_count) {
  if (options.influences < 1)
    throw InputError(fmt::format("shape functions: influences = {}: must be at least 1", options.influences));
  if (!(options.shepard_power > 0.0) || !std::isfinite(options.shepard_power))
    throw InputError(fmt::format("shape functions: shepard_power = {}: must be > 0", options.shepard_power));
  if (!(options.region_transition >= 0.0) || !std::isfinite(options.region_transition))
    throw InputError(fmt::format("shape functions: region_transition = {} voxels: must be >= 0 (0 = off)",
                                 options.region_transition));
  if (!(options.hat_radius >= 0.0) || !std::isfinite(options.hat_radius))
    throw InputError(
        fmt::format("shape functions: hat_radius = {} m: must be >= 0 (0 = automatic)", options.hat_radius));
  if (frame_count == 0)
    throw InputError("shape functions: there are no frames");
}

Eigen::AlignedBox3d seed_box(const geometry::VoxelGrid& grid, const placement::Frame& frame) {
  Eigen::AlignedBox3d box;
  for (std::int64_t v : frame.seed_voxels)
    box.extend(grid.centre(v));
  return box;
}

std::vector<distance::Seed> all_seeds(std::span<const placement::Frame> frames) {
  std::vector<distance::Seed> seeds;
  for (std::size_t i = 0; i < frames.size(); ++i)
    for (std::int64_t v : frames[i].seed_voxels)
      seeds.push_back({v, 0.0, static_cast<std::int32_t>(i)});
  return seeds;
}

void kernel_shape_functions(const material::MaterialImage& material, ShapeFunctions& sf) {
  const std::int64_t n = material.grid.voxel_count();
  Progress progress(std::string(to_string(sf.kind)) + " weights", static_cast<std::size_t>(n), 20);
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 4096), [&](const tbb::blocked_range<std::int64_t>& r) {
    for (std::int64_t v = r.begin(); v != r.end(); ++v) {
      if (!material.inside[static_cast<std::size_t>(v)])
        continue;
      const std::vector<Influence> list = kernel_influences(sf, material.grid.centre(v));
      for (std::size_t s = 0; s < list.size(); ++s) {
        const std::size_t slot = sf.slot(v, static_cast<int>(s));
        sf.frames[slot] = list[s].frame;
        sf.weights[slot] = list[s].weight;
        sf.gradients[slot] = list[s].gradient;
        if (sf.has_hessians)
          sf.hessians[slot] = list[s].hessian;
      }
    }
    progress.advance(static_cast<std::size_t>(r.size()));
  });
  progress.finish();
}

} // namespace

ShapeFunctions build_shape_functions(const material::MaterialImage& material, std::span<const placement::Frame> frames,
                                     const ShapeFunctionOptions& options, distance::DistanceField* voronoi) {
  validate(options, frames.size());
  std::vector<Eigen::Vector3d> positions;
  positions.reserve(frames.size());
  for (const placement::Frame& f : frames) {
    FRAMESIM_CHECK(!f.seed_voxels.empty(), "frame '{}' has no seed voxel", f.name);
    positions.push_back(f.rest_position);
  }
  // The voxel-sampled weights (Voronoi, harmonic, image) get their derivatives from the fit, after the weights' own
  // workspaces are gone; the kernels write theirs with the weights.
  const bool fitted = voxel_sampled(options.kind);
  ShapeFunctions sf = allocate_shape_functions(material.grid, options.kind, options.influences, options.hessians,
                                               std::move(positions), !fitted);
  for (const placement::Frame& f : frames)
    sf.frame_regions.push_back(seed_box(material.grid, f));
  sf.shepard_power = options.shepard_power;

  distance::Slowness slowness = distance::slowness(material, options.metric);
  std::vector<double> plain_slowness; // the slowness before rigid regions are made fast (rigid regions only)
  std::vector<std::int32_t> rigid_owners;
  if (options.rigid_regions) {
    plain_slowness = slowness.values;
    rigid_owners = rigid_region_owners(material.grid, frames);
    make_regions_rigid(rigid_owners, slowness.values);
  }
  // Only the voxel-sampled weights treat regions as rigid bodies (interpolating, w = 1 there, ∇w = 0 by the fit).
  if (voxel_sampled(options.kind) &&
      std::any_of(rigid_owners.begin(), rigid_owners.end(), [](std::int32_t o) { return o >= 0; }))
    sf.rigid_owner = rigid_owners;
  distance::DistanceField cells;
  if (options.kind == ShapeFunctionKind::VORONOI) {
    voronoi_weights(material, slowness.values, frames, options.distance_method, sf, cells);
    if (!sf.rigid_owner.empty() && options.region_transition > 0.0) {
      const double transition = options.region_transition * material.grid.spacing.minCoeff();
      if (region_transition_weights(material, plain_slowness, frames, rigid_owners, transition, options.distance_method,
                                    sf))
        logger().info("shape functions: region frames reach {:.4g} m beyond their regions", transition);
    }
    Progress fit("weight derivative fit", 1);
    allocate_derivatives(sf);
    fit_weight_derivatives(material, sf, rigid_owners);
    fit.advance();
    fit.finish();
  } else if (options.kind == ShapeFunctionKind::HARMONIC) {
    bool transition = false;
    if (!sf.rigid_owner.empty() && options.region_transition > 0.0) {
      const double delta = options.region_transition * material.grid.spacing.minCoeff();
      transition =
          harmonic_region_transition_weights(material, frames, rigid_owners, delta, options.distance_method, sf);
      if (transition)
        logger().info("shape functions: region frames reach {:.4g} m beyond their regions", delta);
    }
    if (!transition)
      harmonic_weights(material, frames, sf.rigid_owner, sf);
    cells = distance::propagate(material.grid, slowness.values, all_seeds(frames), options.distance_method);
    Progress fit("weight derivative fit", 1);
    allocate_derivatives(sf);
    fit_weight_derivatives(material, sf, rigid_owners);
    fit.advance();
    fit.finish();
  } else if (options.kind == ShapeFunctionKind::IMAGE) {
    image_weights(material, frames, options.image, sf.rigid_owner, sf);
    cells = distance::propagate(material.grid, slowness.values, all_seeds(frames), options.distance_method);
    Progress fit("weight derivative fit", 1);
    allocate_derivatives(sf);
    fit_weight_derivatives(material, sf, rigid_owners);
    fit.advance();
    fit.finish();
  } else {
    const std::vector<distance::Seed> seeds = all_seeds(frames);
    cells = distance::propagate(material.grid, slowness.values, seeds, options.distance_method);
    if (options.kind == ShapeFunctionKind::HAT) {
      sf.hat_radius = options.hat_radius;
      if (sf.hat_radius == 0.0) {
        // Automatic: twice the largest geodesic distance to the nearest frame, so every inside point sees at
        // least one frame well within the support (geodesic >= Euclidean distance).
        const distance::Slowness euclid = distance::slowness(material, distance::Metric::EUCLIDEAN);
        const distance::DistanceField geo =
            distance::propagate(material.grid, euclid.values, seeds, options.distance_method);
        double dmax = 0.0;
        for (std::size_t v = 0; v < geo.distance.size(); ++v)
          if (material.inside[v] && std::isfinite(geo.distance[v]))
            dmax = std::max(dmax, geo.distance[v]);
        sf.hat_radius = std::max(2.0 * dmax, material.grid.spacing.maxCoeff());
      }
    }
    kernel_shape_functions(material, sf);
  }
  if (voronoi)
    *voronoi = std::move(cells);
  return sf;
}

} // namespace framesim::shape_functions

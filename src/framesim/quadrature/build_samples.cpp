#include "framesim/quadrature/build_samples.hpp"

#include <queue>

#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/quadrature/influence_truncation.hpp"
#include "framesim/quadrature/region_bisector.hpp"
#include "framesim/quadrature/region_partition.hpp"
#include "framesim/quadrature/region_sample.hpp"
#include "framesim/quadrature/smoothed_gradients.hpp"

namespace framesim::quadrature {

namespace {

void voxel_samples(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf, Samples& out) {
  std::vector<std::int64_t> inside;
  for (std::int64_t v = 0; v < material.grid.voxel_count(); ++v)
    if (material.inside[static_cast<std::size_t>(v)]) {
      out.voxel_sample[static_cast<std::size_t>(v)] = static_cast<std::int32_t>(inside.size());
      inside.push_back(v);
    }
  out.samples.resize(inside.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, inside.size(), 4096),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i)
                        out.samples[i] = voxel_sample(material, sf, inside[i]);
                    });
  out.region_count = static_cast<int>(out.samples.size());
}

bool splittable(const Sample& s, const SampleOptions& options) {
  return s.voxel_count >= 2 && s.fit_error > options.linear_tolerance * s.volume;
}

// Bisects the worst regions until the target count (Faure et al. 2011, §5; ElastonSampler in SOFA).
void split_regions(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf,
                   const SampleOptions& options, std::vector<std::vector<std::int64_t>>& regions, Samples& out) {
  // Max-heap on the error, lowest index first on ties. Errors of a region never change once fitted, and a split
  // region's entry is popped before it is replaced, so no entry goes stale.
  using Entry = std::pair<double, std::int32_t>;
  const auto worse = [](const Entry& a, const Entry& b) {
    return a.first < b.first || (a.first == b.first && a.second > b.second);
  };
  std::priority_queue<Entry, std::vector<Entry>, decltype(worse)> queue(worse);
  for (std::size_t r = 0; r < out.samples.size(); ++r)
    if (splittable(out.samples[r], options))
      queue.emplace(out.samples[r].fit_error, static_cast<std::int32_t>(r));

  RegionBisector bisector(material.grid, options.geodesic_split);
  while (static_cast<int>(out.samples.size()) < options.target_count && !queue.empty()) {
    const std::int32_t r = queue.top().second;
    queue.pop();
    Bisection halves = bisector.split(regions[static_cast<std::size_t>(r)], options.lloyd_iterations);
    const auto added = static_cast<std::int32_t>(out.samples.size());
    for (std::int64_t v : halves.second)
      out.voxel_sample[static_cast<std::size_t>(v)] = added;
    regions[static_cast<std::size_t>(r)] = std::move(halves.first);
    regions.push_back(std::move(halves.second));
    out.samples[static_cast<std::size_t>(r)] =
        region_sample(material, sf, regions[static_cast<std::size_t>(r)], options.fit_order);
    out.samples.push_back(region_sample(material, sf, regions.back(), options.fit_order));
    for (std::int32_t s : {r, added})
      if (splittable(out.samples[static_cast<std::size_t>(s)], options))
        queue.emplace(out.samples[static_cast<std::size_t>(s)].fit_error, s);
    ++out.splits;
  }
}

// What every mode does last: the smoothed gradients (after any bisection, on the final partition), the rigid
// samples, and the truncated influences (on the final gradients).
void finish(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf,
            const SampleOptions& options, Samples& out) {
  if (options.gradients == GradientMode::SMOOTHED)
    smooth_gradients(material, sf, options.boundary_extrapolation, out);
  mark_rigid_samples(sf, out);
  if (options.truncation.active()) {
    const TruncationReport r = truncate_influences(options.truncation, out);
    const double n = static_cast<double>(std::max<std::size_t>(1, out.size()));
    logger().info("{}: truncated influences: {:.2f} -> {:.2f} per sample ({} of {} samples changed; largest "
                  "dropped reach {:.3g})",
                  options.where, static_cast<double>(r.influences_before) / n,
                  static_cast<double>(r.influences_after) / n, r.samples_changed, out.size(), r.largest_dropped_reach);
  }
}

} // namespace

Samples build_samples(const material::MaterialImage& material, const shape_functions::ShapeFunctions& sf,
                      const SampleOptions& options) {
  validate(options);
  FRAMESIM_CHECK(material.grid.dims == sf.grid.dims && material.grid.spacing == sf.grid.spacing,
                 "build_samples: the material image and the shape functions are on different grids");
  Samples out;
  out.mode = options.mode;
  out.grid = material.grid;
  out.voxel_sample.assign(static_cast<std::size_t>(material.grid.voxel_count()), -1);
  if (options.mode == SampleMode::VOXEL) {
    voxel_samples(material, sf, out);
    finish(material, sf, options, out);
    return out;
  }

  RegionPartition partition = partition_regions(material, sf, options.split_disconnected);
  out.voxel_sample = std::move(partition.voxel_region);
  std::vector<std::vector<std::int64_t>>& regions = partition.regions;
  out.samples.resize(regions.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, regions.size(), 16),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i)
                        out.samples[i] = region_sample(material, sf, regions[i], options.fit_order);
                    });
  out.region_count = static_cast<int>(out.samples.size());
  if (options.mode == SampleMode::ELASTON)
    split_regions(material, sf, options, regions, out);
  finish(material, sf, options, out);
  logger().debug("{}: {} {} samples ({} regions, {} splits), max linear-fit error {:.3g} m³", options.where,
                 out.samples.size(), to_string(options.mode), out.region_count, out.splits, out.max_fit_error());
  return out;
}

} // namespace framesim::quadrature

#include "framesim/shape_functions/image_weights.hpp"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/io/metaimage.hpp"
#include "framesim/io/nrrd.hpp"
#include "framesim/shape_functions/normalization.hpp"
#include "framesim/shape_functions/top_k.hpp"

namespace framesim::shape_functions {

namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string extension = path.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension;
}

std::string voxel_text(const geometry::VoxelGrid& grid, std::int64_t v) {
  const Eigen::Vector3i ijk = grid.coords(v);
  const Eigen::Vector3d c = grid.centre(v);
  return fmt::format("voxel ({}, {}, {}) at ({:.6g}, {:.6g}, {:.6g}) m", ijk.x(), ijk.y(), ijk.z(), c.x(), c.y(),
                     c.z());
}

std::string vector_text(const Eigen::Vector3d& x) {
  return fmt::format("[{:.17g}, {:.17g}, {:.17g}]", x.x(), x.y(), x.z());
}

/// InputError "<label>: grid mismatch: ..." unless `file` is `object` (dims equal, spacing and origin within
/// WEIGHT_GRID_TOLERANCE of the value; an origin near 0 is compared relative to the spacing).
void check_grid(const geometry::VoxelGrid& object, const geometry::VoxelGrid& file, const std::string& label) {
  if (file.dims != object.dims)
    throw InputError(
        fmt::format("{}: grid mismatch: the volume has {} x {} x {} voxels, the object's grid {} x {} x {}", label,
                    file.dims.x(), file.dims.y(), file.dims.z(), object.dims.x(), object.dims.y(), object.dims.z()));
  for (int a = 0; a < 3; ++a) {
    const double s = object.spacing[a];
    if (!(std::abs(file.spacing[a] - s) <= WEIGHT_GRID_TOLERANCE * std::abs(s)))
      throw InputError(fmt::format("{}: grid mismatch: the volume's spacing is {} m, the object's grid {} m "
                                   "(relative tolerance {:g})",
                                   label, vector_text(file.spacing), vector_text(object.spacing),
                                   WEIGHT_GRID_TOLERANCE));
    const double scale = std::max({std::abs(object.origin[a]), std::abs(file.origin[a]), std::abs(s)});
    if (!(std::abs(file.origin[a] - object.origin[a]) <= WEIGHT_GRID_TOLERANCE * scale))
      throw InputError(fmt::format("{}: grid mismatch: the volume's origin is {} m, the object's grid {} m "
                                   "(relative tolerance {:g})",
                                   label, vector_text(file.origin), vector_text(object.origin), WEIGHT_GRID_TOLERANCE));
  }
}

/// Lowers `target` to `value` if it is smaller.
void lower_to(std::atomic<std::int64_t>& target, std::int64_t value) {
  std::int64_t current = target.load();
  while (value < current && !target.compare_exchange_weak(current, value)) {
  }
}

} // namespace

io::ScalarImage read_weight_volume(const WeightVolume& volume) {
  const std::string extension = lower_extension(volume.path);
  try {
    if (extension == ".mhd" || extension == ".mha")
      return io::read_metaimage(volume.path);
    if (extension == ".nrrd" || extension == ".nhdr")
      return io::read_scalar_nrrd(volume.path);
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", volume.where, e.what()));
  }
  throw InputError(fmt::format("{}: {}: unknown image format '{}' (expected .nrrd, .nhdr, .mhd or .mha)", volume.where,
                               volume.path.string(), extension));
}

void image_weights(const material::MaterialImage& material, std::span<const placement::Frame> frames,
                   const ImageWeightOptions& options, std::span<const std::int32_t> rigid_owners, ShapeFunctions& out) {
  const geometry::VoxelGrid& grid = material.grid;
  const std::int64_t n = grid.voxel_count();
  const std::size_t frame_count = frames.size();
  FRAMESIM_CHECK(out.grid.voxel_count() == n && out.influences >= 1, "storage of {} voxels for a grid of {}",
                 out.grid.voxel_count(), n);
  FRAMESIM_CHECK(rigid_owners.empty() || static_cast<std::int64_t>(rigid_owners.size()) == n,
                 "{} rigid owners for a grid of {} voxels", rigid_owners.size(), n);
  const std::string list_where = options.where.empty() ? std::string("shape functions: weights") : options.where;
  const double tolerance = options.partition_tolerance;
  if (!(tolerance > 0.0 && tolerance < 1.0))
    throw InputError(fmt::format("{}: partition_tolerance = {:g}: must be in (0, 1)", list_where, tolerance));
  if (options.volumes.empty())
    throw InputError(fmt::format("{}: no weights volume given", list_where));
  if (options.channels && options.volumes.size() != 1)
    throw InputError(fmt::format("{}: one multi-component volume, not {}", list_where, options.volumes.size()));
  if (!options.channels && options.volumes.size() != frame_count) {
    const auto user = static_cast<std::size_t>(
        std::count_if(frames.begin(), frames.end(), [](const placement::Frame& f) { return f.user; }));
    throw InputError(fmt::format("{}: {} weight volumes for {} frames ({} user, {} automatic): give one volume per "
                                 "frame, in frame order (user frames first, then the automatic ones)",
                                 list_where, options.volumes.size(), frame_count, user, frame_count - user));
  }
  // The key of volume i, and "<key>: <file>" (with the component under `channels`) for messages.
  const auto key_of = [&](std::size_t i) {
    const WeightVolume& v = options.volumes[options.channels ? 0 : i];
    return v.where.empty() ? fmt::format("{}/{}", list_where, options.channels ? 0 : i) : v.where;
  };
  const auto label_of = [&](std::size_t i) {
    const WeightVolume& v = options.volumes[options.channels ? 0 : i];
    return options.channels ? fmt::format("{}: {}, component {}", key_of(i), v.path.string(), i)
                            : fmt::format("{}: {}", key_of(i), v.path.string());
  };

  std::optional<io::ComponentImage> components;
  if (options.channels) {
    const WeightVolume& volume = options.volumes[0];
    const std::string extension = lower_extension(volume.path);
    if (extension != ".nrrd" && extension != ".nhdr")
      throw InputError(fmt::format("{}: {}: one weights file for all frames is a NRRD (.nrrd, .nhdr) with one "
                                   "component per frame on its first axis; give a list of scalar volumes otherwise",
                                   key_of(0), volume.path.string()));
    try {
      components = io::read_component_nrrd(
          volume.path, static_cast<unsigned>(frame_count),
          fmt::format("a weights volume of {} frames (frame c's weight in component c)", frame_count));
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", key_of(0), e.what()));
    }
    check_grid(grid, components->grid, fmt::format("{}: {}", key_of(0), volume.path.string()));
  }

  const int k = out.influences;
  std::vector<double> sum(static_cast<std::size_t>(n), 0.0);
  std::vector<double> values;
  Progress progress("image weights", frame_count);
  for (std::size_t i = 0; i < frame_count; ++i) {
    const std::string label = label_of(i);
    if (components) {
      values.resize(static_cast<std::size_t>(n));
      for (std::size_t v = 0; v < values.size(); ++v)
        values[v] = components->values[v * frame_count + i];
    } else {
      WeightVolume volume = options.volumes[i];
      volume.where = key_of(i);
      io::ScalarImage image = read_weight_volume(volume);
      check_grid(grid, image.grid, label);
      values = std::move(image.values);
    }
    std::atomic<std::int64_t> first_bad{n};
    std::atomic<bool> positive{false};
    const auto frame = static_cast<std::int32_t>(i);
    tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 4096), [&](const tbb::blocked_range<std::int64_t>& r) {
      bool any = false;
      for (std::int64_t v = r.begin(); v != r.end(); ++v) {
        const auto u = static_cast<std::size_t>(v);
        if (!material.inside[u])
          continue;
        const double w = values[u];
        if (!std::isfinite(w) || w < 0.0) {
          lower_to(first_bad, v);
          break;
        }
        if (w == 0.0)
          continue;
        any = true;
        sum[u] += w;
        const std::size_t s0 = out.slot(v, 0);
        insert_top_k(std::span(out.frames).subspan(s0, static_cast<std::size_t>(k)),
                     std::span(out.weights).subspan(s0, static_cast<std::size_t>(k)), frame, w);
      }
      if (any)
        positive = true;
    });
    if (const std::int64_t bad = first_bad.load(); bad < n)
      throw InputError(fmt::format("{}: weight {} of frame {} ('{}') at {}: weights must be finite and >= 0", label,
                                   values[static_cast<std::size_t>(bad)], i, frames[i].name, voxel_text(grid, bad)));
    if (!positive)
      throw InputError(fmt::format("{}: frame {} ('{}') has weight 0 on every inside voxel of the object", label, i,
                                   frames[i].name));
    progress.advance();
  }
  progress.finish();

  // Partition of unity, before the truncation: the first inside voxel (in grid order) that breaks it is reported.
  std::atomic<std::int64_t> first_bad{n};
  tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, n, 4096), [&](const tbb::blocked_range<std::int64_t>& r) {
    for (std::int64_t v = r.begin(); v != r.end(); ++v) {
      const auto u = static_cast<std::size_t>(v);
      if (material.inside[u] && !(std::abs(sum[u] - 1.0) <= tolerance)) {
        lower_to(first_bad, v);
        break;
      }
    }
  });
  if (const std::int64_t bad = first_bad.load(); bad < n) {
    std::string largest;
    for (int s = 0; s < out.count(bad); ++s) {
      const std::size_t slot = out.slot(bad, s);
      largest += fmt::format("{}frame {} ({}) {:.17g}", s == 0 ? "" : ", ", out.frames[slot],
                             label_of(static_cast<std::size_t>(out.frames[slot])), out.weights[slot]);
    }
    throw InputError(fmt::format("{}: the weights sum to {:.17g} at {}, not 1 within partition_tolerance = {:g} "
                                 "(largest: {})",
                                 list_where, sum[static_cast<std::size_t>(bad)], voxel_text(grid, bad), tolerance,
                                 largest.empty() ? "none" : largest));
  }

  // Rigid regions: the region's frame alone, with weight 1 (as the computed weights have it there).
  for (std::int64_t v = 0; v < n && !rigid_owners.empty(); ++v) {
    const std::int32_t owner = rigid_owners[static_cast<std::size_t>(v)];
    if (owner < 0 || !material.inside[static_cast<std::size_t>(v)])
      continue;
    const double w = out.weight_of(v, owner);
    if (!(w >= 1.0 - tolerance))
      throw InputError(fmt::format("{}: weight {:.17g} of frame {} ('{}') at {}, a voxel of its rigid region: there "
                                   "the region's frame has weight 1 (within partition_tolerance = {:g})",
                                   label_of(static_cast<std::size_t>(owner)), w, owner,
                                   frames[static_cast<std::size_t>(owner)].name, voxel_text(grid, v), tolerance));
    for (int s = 0; s < k; ++s) {
      out.frames[out.slot(v, s)] = s == 0 ? owner : -1;
      out.weights[out.slot(v, s)] = s == 0 ? 1.0 : 0.0;
    }
  }
  if (options.normalize)
    tbb::parallel_for(std::int64_t{0}, n, [&](std::int64_t v) {
      if (material.inside[static_cast<std::size_t>(v)])
        normalize_weights(out, v);
    });
}

} // namespace framesim::shape_functions

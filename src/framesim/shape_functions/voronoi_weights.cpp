#include "framesim/shape_functions/voronoi_weights.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"
#include "framesim/shape_functions/normalization.hpp"
#include "framesim/shape_functions/top_k.hpp"

namespace framesim::shape_functions {

double voronoi_weight(double d, double b, bool in_cell) {
  if (d <= 0.0)
    return 1.0;
  if (in_cell)
    return 0.5 * (1.0 + b / (d + b));
  if (d <= b)
    return 0.0;
  return std::max(0.0, 0.5 * (1.0 - b / (d - b)));
}

namespace {

constexpr std::array<std::array<int, 3>, 6> FACE_OFFSETS{
    {{{1, 0, 0}}, {{-1, 0, 0}}, {{0, 1, 0}}, {{0, -1, 0}}, {{0, 0, 1}}, {{0, 0, -1}}}};

struct Workspace {
  Workspace(const geometry::VoxelGrid& grid, std::span<const double> slowness, distance::Method method)
      : from_frame(grid, slowness, method), from_border(grid, slowness, method) {}
  distance::Propagator from_frame;
  distance::Propagator from_border;
  std::vector<distance::Seed> seeds;
};

// Stripes of locks so that frames processed in parallel can insert into the same voxel's list.
constexpr std::size_t LOCK_STRIPES = 4096;

} // namespace

void voronoi_weights(const material::MaterialImage& material, std::span<const double> slowness,
                     std::span<const placement::Frame> frames, distance::Method method, ShapeFunctions& out,
                     distance::DistanceField& voronoi) {
  const geometry::VoxelGrid& grid = material.grid;
  const auto frame_count = static_cast<std::int32_t>(frames.size());
  FRAMESIM_CHECK(frame_count > 0, "no frames");
  FRAMESIM_CHECK(out.grid.voxel_count() == grid.voxel_count(), "storage of {} voxels for a grid of {}",
                 out.grid.voxel_count(), grid.voxel_count());

  // 1. Global Voronoi diagram of all frames.
  std::vector<distance::Seed> all_seeds;
  for (std::int32_t i = 0; i < frame_count; ++i)
    for (std::int64_t v : frames[static_cast<std::size_t>(i)].seed_voxels)
      all_seeds.push_back({v, 0.0, i});
  voronoi = distance::propagate(grid, slowness, all_seeds, method);
  const std::vector<double>& D = voronoi.distance;
  const std::vector<std::int32_t>& cell = voronoi.label;

  // Voxels of each cell (counting sort by label).
  const std::int64_t n = grid.voxel_count();
  std::vector<std::int64_t> cell_start(static_cast<std::size_t>(frame_count) + 1, 0);
  for (std::int64_t v = 0; v < n; ++v)
    if (cell[static_cast<std::size_t>(v)] >= 0)
      ++cell_start[static_cast<std::size_t>(cell[static_cast<std::size_t>(v)]) + 1];
  for (std::size_t i = 0; i < static_cast<std::size_t>(frame_count); ++i)
    cell_start[i + 1] += cell_start[i];
  std::vector<std::int64_t> cell_voxels(static_cast<std::size_t>(cell_start.back()));
  {
    std::vector<std::int64_t> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::int64_t v = 0; v < n; ++v) {
      const std::int32_t c = cell[static_cast<std::size_t>(v)];
      if (c >= 0)
        cell_voxels[static_cast<std::size_t>(fill[static_cast<std::size_t>(c)]++)] = v;
    }
  }

  // Every inside voxel must belong to some cell.
  for (std::int64_t v = 0; v < n; ++v) {
    if (material.inside[static_cast<std::size_t>(v)] && cell[static_cast<std::size_t>(v)] < 0) {
      const Eigen::Vector3d c = grid.centre(v);
      const Eigen::Vector3i ijk = grid.coords(v);
      throw InputError(fmt::format("voxel ({}, {}, {}) at ({:.4g}, {:.4g}, {:.4g}) m is not connected to any frame: "
                                   "the object has a part without a frame; add a frame in every connected part",
                                   ijk.x(), ijk.y(), ijk.z(), c.x(), c.y(), c.z()));
    }
  }

  // Shape functions interpolate: at a frame's own seed voxels no other frame has weight (w_i(c_j) = δ_ij).
  std::vector<std::int32_t> seed_owner(static_cast<std::size_t>(n), -1);
  for (std::int32_t i = 0; i < frame_count; ++i)
    for (std::int64_t v : frames[static_cast<std::size_t>(i)].seed_voxels)
      seed_owner[static_cast<std::size_t>(v)] = i;

  const int k = out.influences;
  std::vector<std::mutex> locks(LOCK_STRIPES);
  tbb::enumerable_thread_specific<Workspace> workspaces([&] { return Workspace(grid, slowness, method); });
  Progress progress("voronoi weights", static_cast<std::size_t>(frame_count));

  auto neighbour = [&](std::int64_t v, const std::array<int, 3>& o, std::int64_t& u) {
    const Eigen::Vector3i ijk = grid.coords(v) + Eigen::Vector3i(o[0], o[1], o[2]);
    if (!grid.contains(ijk))
      return false;
    u = grid.index(ijk);
    return material.inside[static_cast<std::size_t>(u)] != 0;
  };

  tbb::parallel_for(std::int32_t{0}, frame_count, [&](std::int32_t i) {
    Workspace& ws = workspaces.local();
    const auto first = static_cast<std::size_t>(cell_start[static_cast<std::size_t>(i)]);
    const auto last = static_cast<std::size_t>(cell_start[static_cast<std::size_t>(i) + 1]);

    // Cell radius: the largest D over the cell and the voxels just across its border.
    // Support bound. For a border pair (x in the cell, y across), the bisector lies at β = ½(D(y) + d_i(y)) from
    // the frame, and d_i(y) <= D(x) + c(x,y) with c the edge cost; so β <= ½(D(x) + D(y) + c(x,y)) =: β_xy.
    // A point outside the cell has w_i > 0 only if b < d − b, i.e. b < β and d < 2β for the border it sees, so
    // d_i needs propagating to 2·max β_xy and b_i to max β_xy; one edge cost of margin absorbs the sub-voxel
    // estimate of the border position.
    double beta = 0.0;
    double margin = 0.0;
    double radius = 0.0; // the largest D over the cell: d_i = D there, and every cell voxel needs its d_i
    bool border_found = false;
    for (std::size_t a = first; a < last; ++a) {
      const std::int64_t x = cell_voxels[a];
      radius = std::max(radius, D[static_cast<std::size_t>(x)]);
      for (std::size_t o = 0; o < FACE_OFFSETS.size(); ++o) {
        std::int64_t y = 0;
        if (!neighbour(x, FACE_OFFSETS[o], y) || cell[static_cast<std::size_t>(y)] == i)
          continue;
        const double c = grid.spacing[static_cast<int>(o / 2)] * 0.5 *
                         (slowness[static_cast<std::size_t>(x)] + slowness[static_cast<std::size_t>(y)]);
        beta = std::max(beta, 0.5 * (D[static_cast<std::size_t>(x)] + D[static_cast<std::size_t>(y)] + c));
        margin = std::max(margin, c);
        border_found = true;
      }
    }
    // A cell can reach farther from its frame than 2β: a frame next to a stiff neighbour's border whose cell runs
    // far into soft material behind it (a bar's soft end beyond the frame nearest to it). Its voxels there have no
    // other frame, so without d_i they would have no weight at all.
    const double frame_cutoff =
        border_found ? std::max(2.0 * beta, radius) + 2.0 * margin : distance::INFINITE_DISTANCE;
    const double border_cutoff = beta + 2.0 * margin;

    ws.seeds.clear();
    for (std::int64_t v : frames[static_cast<std::size_t>(i)].seed_voxels)
      ws.seeds.push_back({v, 0.0, i});
    ws.from_frame.run(ws.seeds, frame_cutoff);
    const distance::Propagator& dP = ws.from_frame;

    // Border seeds at sub-voxel precision.
    ws.seeds.clear();
    for (std::size_t a = first; a < last; ++a) {
      const std::int64_t x = cell_voxels[a];
      for (const auto& o : FACE_OFFSETS) {
        std::int64_t y = 0;
        if (!neighbour(x, o, y) || cell[static_cast<std::size_t>(y)] == i)
          continue;
        const double dPy = dP.distance(y);
        if (!std::isfinite(dPy))
          continue;
        const double Dy = D[static_cast<std::size_t>(y)];
        const double Dx = D[static_cast<std::size_t>(x)];
        ws.seeds.push_back({y, std::max(0.0, 0.5 * (dPy - Dy)), i});
        ws.seeds.push_back({x, std::max(0.0, 0.5 * (Dy + dPy) - Dx), i});
      }
    }
    const bool has_border = !ws.seeds.empty();
    if (has_border)
      ws.from_border.run(ws.seeds, border_cutoff);

    for (std::int64_t v : dP.reached()) {
      const double d = dP.distance(v);
      const bool in_cell = cell[static_cast<std::size_t>(v)] == i;
      double w = 0.0;
      if (!has_border) {
        w = in_cell ? 1.0 : 0.0; // the frame's cell is a whole connected part of the object
      } else {
        const double b = ws.from_border.distance(v);
        if (!std::isfinite(b))
          w = in_cell ? 1.0 : 0.0;
        else
          w = voronoi_weight(d, b, in_cell);
      }
      const std::int32_t owner = seed_owner[static_cast<std::size_t>(v)];
      if (w < MIN_VORONOI_WEIGHT || (owner >= 0 && owner != i))
        continue;
      const std::size_t s0 = out.slot(v, 0);
      std::lock_guard lock(locks[static_cast<std::size_t>(v) % LOCK_STRIPES]);
      insert_top_k(std::span(out.frames).subspan(s0, static_cast<std::size_t>(k)),
                   std::span(out.weights).subspan(s0, static_cast<std::size_t>(k)), i, w);
    }
    logger().debug("voronoi weights: frame {} cell {} voxels, support {} voxels, border seeds {}", i, last - first,
                   dP.reached().size(), ws.seeds.size());
    progress.advance();
  });
  progress.finish();

  tbb::parallel_for(std::int64_t{0}, n, [&](std::int64_t v) {
    if (material.inside[static_cast<std::size_t>(v)])
      normalize_weights(out, v);
  });
}

} // namespace framesim::shape_functions

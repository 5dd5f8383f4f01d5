#include "framesim/placement/farthest_point_insertion.hpp"

#include <algorithm>

#include "framesim/core/error.hpp"
#include "framesim/core/log.hpp"

namespace framesim::placement {

std::int64_t farthest_voxel(const distance::Propagator& propagator, std::span<const std::int64_t> inside_voxels) {
  FRAMESIM_CHECK(!inside_voxels.empty(), "farthest_voxel needs at least one inside voxel");
  const std::vector<double>& d = propagator.distances();
  std::int64_t best = inside_voxels.front();
  double best_distance = d[static_cast<std::size_t>(best)];
  for (const std::int64_t v : inside_voxels) {
    const double dv = d[static_cast<std::size_t>(v)];
    if (dv > best_distance) { // strict: ties keep the lowest index
      best_distance = dv;
      best = v;
    }
  }
  return best;
}

namespace {

/// The farthest inside voxel, kept up to date across insertions: the inside voxels are split into blocks of
/// consecutive indices, each block remembers its farthest voxel, and an insertion rescans only the blocks whose
/// voxels it changed. farthest() is then a scan of the block maxima. Within a block and across blocks the strict
/// comparison keeps the lowest index among ties, so the choice is farthest_voxel()'s.
class FarthestTracker {
public:
  static constexpr int BLOCK_BITS = 12; // 4,096 voxel indices per block

  FarthestTracker(const distance::Propagator& propagator, std::span<const std::int64_t> inside_voxels)
      : m_d(propagator.distances()), m_inside(inside_voxels) {
    const std::int64_t blocks = ((propagator.grid().voxel_count() - 1) >> BLOCK_BITS) + 1;
    m_start.assign(static_cast<std::size_t>(blocks) + 1, 0);
    for (const std::int64_t v : inside_voxels)
      ++m_start[static_cast<std::size_t>(v >> BLOCK_BITS) + 1];
    for (std::size_t b = 0; b + 1 < m_start.size(); ++b)
      m_start[b + 1] += m_start[b];
    m_best.assign(static_cast<std::size_t>(blocks), -1);
    m_dirty.assign(static_cast<std::size_t>(blocks), 0);
    for (std::size_t b = 0; b < m_best.size(); ++b)
      rescan(b);
  }

  /// Marks the blocks of the voxels the last update changed.
  void changed(std::span<const std::int64_t> voxels) {
    for (const std::int64_t v : voxels) {
      const auto b = static_cast<std::size_t>(v >> BLOCK_BITS);
      if (m_dirty[b] == 0) {
        m_dirty[b] = 1;
        m_dirty_list.push_back(b);
      }
    }
  }

  std::int64_t farthest() {
    for (const std::size_t b : m_dirty_list) {
      rescan(b);
      m_dirty[b] = 0;
    }
    m_dirty_list.clear();
    std::int64_t best = -1;
    double best_distance = 0.0;
    for (const std::int64_t v : m_best) {
      if (v < 0)
        continue;
      const double dv = m_d[static_cast<std::size_t>(v)];
      if (best < 0 || dv > best_distance) {
        best = v;
        best_distance = dv;
      }
    }
    return best;
  }

private:
  void rescan(std::size_t b) {
    const auto first = static_cast<std::size_t>(m_start[b]);
    const auto last = static_cast<std::size_t>(m_start[b + 1]);
    if (first == last)
      return;
    std::int64_t best = m_inside[first];
    double best_distance = m_d[static_cast<std::size_t>(best)];
    for (std::size_t a = first + 1; a < last; ++a) {
      const std::int64_t v = m_inside[a];
      const double dv = m_d[static_cast<std::size_t>(v)];
      if (dv > best_distance) {
        best_distance = dv;
        best = v;
      }
    }
    m_best[b] = best;
  }

  const std::vector<double>& m_d;
  std::span<const std::int64_t> m_inside;
  std::vector<std::int64_t> m_start; // #blocks + 1: first position in m_inside of each block
  std::vector<std::int64_t> m_best;  // #blocks: the block's farthest inside voxel, -1 for a block with none
  std::vector<std::uint8_t> m_dirty; // #blocks
  std::vector<std::size_t> m_dirty_list;
};

} // namespace

void insert_farthest_points(distance::Propagator& propagator, std::span<const std::int64_t> inside_voxels, int count,
                            std::vector<Frame>& frames) {
  const auto automatic = std::count_if(frames.begin(), frames.end(), [](const Frame& f) { return !f.user; });
  Progress progress("frame placement: farthest-point insertion", static_cast<std::size_t>(std::max(count, 0)));
  if (count <= 0) {
    progress.finish();
    return;
  }
  FRAMESIM_CHECK(!inside_voxels.empty(), "farthest-point insertion needs at least one inside voxel");
  FarthestTracker tracker(propagator, inside_voxels);
  propagator.track_lowered(true);
  for (int n = 0; n < count; ++n) {
    const std::int64_t v = tracker.farthest();
    FRAMESIM_CHECK(propagator.distance(v) > 0.0, "no free inside voxel left for automatic frame {}", n);
    Frame frame;
    frame.rest_position = propagator.grid().centre(v);
    frame.seed_voxels = {v};
    frame.name = fmt::format("auto_{}", automatic + n);
    const distance::Seed seed{v, 0.0, static_cast<std::int32_t>(frames.size())};
    frames.push_back(std::move(frame));
    propagator.extend(std::span(&seed, 1));
    tracker.changed(propagator.lowered());
    progress.advance();
  }
  propagator.track_lowered(false);
  progress.finish();
}

} // namespace framesim::placement

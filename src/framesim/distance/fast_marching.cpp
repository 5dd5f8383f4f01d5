/// Propagator::march_fast_marching: 6-neighbour first-order fast marching for |∇d| = s
/// (docs/derivations/compliance-distance.md).
#include <algorithm>
#include <array>

#include "framesim/distance/eikonal_update.hpp"
#include "framesim/distance/propagator.hpp"
#include "framesim/distance/propagator_state.hpp"

namespace framesim::distance {

// Face slowness: the step to an upwind neighbour n along axis k has metric length h_k·½(s_v + s_n), so a
// one-dimensional front gives exactly Dijkstra's trapezoid rule Σ h·½(s_a + s_b), and a uniform material
// gives the textbook update. The update reads every neighbour's current value, not only frozen ones: a voxel
// is frozen only after all smaller values are final, so this is the same solution, and it lets extend()
// lower voxels frozen by an earlier pass (the update is monotone, so the result equals a fresh run).
void Propagator::march_fast_marching(double max_distance) {
  const int dims[3] = {m_grid.dims.x(), m_grid.dims.y(), m_grid.dims.z()};
  const std::int64_t strides[3] = {1, dims[0], std::int64_t{dims[0]} * dims[1]};
  const double* s = m_slowness.data();
  const double* d = m_distance.data();
  std::uint8_t* state = m_state.data();

  // Upwind update of inside voxel w at integer coordinates c; `nearest` receives the neighbour with the
  // smallest distance, whose label w takes (the seed the front came from).
  auto update = [&](std::int64_t w, const int* c, std::int64_t& nearest) {
    std::array<UpwindTerm, 3> terms{};
    int count = 0;
    double smallest = INFINITE_DISTANCE;
    const double sw = s[w];
    for (int axis = 0; axis < 3; ++axis) {
      double best = INFINITE_DISTANCE;
      double s_best = 0.0;
      std::int64_t best_voxel = -1;
      for (int side = -1; side <= 1; side += 2) {
        if (c[axis] + side < 0 || c[axis] + side >= dims[axis])
          continue;
        const std::int64_t n = w + side * strides[axis];
        if (s[n] > 0.0 && d[n] < best) {
          best = d[n];
          s_best = s[n];
          best_voxel = n;
        }
      }
      if (best_voxel < 0)
        continue;
      terms[static_cast<std::size_t>(count++)] = {best, m_grid.spacing[axis] * 0.5 * (sw + s_best)};
      if (best < smallest) {
        smallest = best;
        nearest = best_voxel;
      }
    }
    return eikonal_update(terms, count);
  };

  while (!m_queue.empty()) {
    const RadixHeap::Item top = m_queue.pop();
    const std::int64_t v = top.voxel;
    if (top.distance > d[v] || (state[v] & detail::FROZEN) != 0)
      continue; // stale entry (lazy deletion)
    state[v] |= detail::FROZEN;
    m_frozen.push_back(v);
    const Eigen::Vector3i ijk = m_grid.coords(v);
    for (int axis = 0; axis < 3; ++axis) {
      for (int side = -1; side <= 1; side += 2) {
        int c[3] = {ijk.x(), ijk.y(), ijk.z()};
        c[axis] += side;
        if (c[axis] < 0 || c[axis] >= dims[axis])
          continue;
        const std::int64_t w = v + side * strides[axis];
        if (s[w] <= 0.0 || (state[w] & detail::FROZEN) != 0)
          continue;
        // The exact update exceeds d_v; rounding may not, and the radix heap needs monotone keys.
        std::int64_t nearest = v;
        const double dw = std::max(update(w, c, nearest), top.distance);
        if (dw < d[w] && dw <= max_distance)
          lower(w, dw, m_label[static_cast<std::size_t>(nearest)]);
      }
    }
  }
}

} // namespace framesim::distance

/// Propagator::march_dijkstra: the 26-neighbour Dijkstra propagation (docs/derivations/compliance-distance.md).
#include <algorithm>
#include <array>

#include "framesim/distance/propagator.hpp"
#include "framesim/distance/propagator_state.hpp"

namespace framesim::distance {

namespace {

/// One of the 26 neighbour steps: linear index offset, integer offset and half its Euclidean length (metres).
struct Step {
  std::int64_t offset;
  int di, dj, dk;
  double half_length;
};

std::array<Step, 26> neighbour_steps(const geometry::VoxelGrid& grid) {
  std::array<Step, 26> steps{};
  const std::int64_t nx = grid.dims.x();
  const std::int64_t nxy = nx * grid.dims.y();
  std::size_t n = 0;
  for (int dk = -1; dk <= 1; ++dk)
    for (int dj = -1; dj <= 1; ++dj)
      for (int di = -1; di <= 1; ++di) {
        if (di == 0 && dj == 0 && dk == 0)
          continue;
        const Eigen::Vector3d step = Eigen::Vector3d(di, dj, dk).cwiseProduct(grid.spacing);
        steps[n++] = {di + nx * dj + nxy * dk, di, dj, dk, 0.5 * step.norm()};
      }
  return steps;
}

} // namespace

void Propagator::march_dijkstra(double max_distance) {
  const std::array<Step, 26> steps = neighbour_steps(m_grid);
  const int nx = m_grid.dims.x();
  const int ny = m_grid.dims.y();
  const int nz = m_grid.dims.z();
  const std::int64_t nxy = std::int64_t{nx} * ny;
  const double* s = m_slowness.data();
  const double* d = m_distance.data();

  // An edge a→b of length ℓ costs ℓ·½(s_a + s_b): the exact integral of a slowness that is constant per voxel
  // along the segment joining the two centres (half of it lies in each voxel).
  auto relax = [&](std::int64_t v, double dv, double sv, std::int32_t lv, const Step& step) {
    const std::int64_t w = v + step.offset;
    const double sw = s[w];
    if (sw <= 0.0)
      return;
    const double dw = dv + step.half_length * (sv + sw);
    if (dw < d[w] && dw <= max_distance)
      lower(w, dw, lv);
  };

  std::uint8_t* state = m_state.data();
  while (!m_buckets.empty()) {
    const std::int64_t v = m_buckets.pop().voxel;
    if ((state[v] & detail::SETTLED) != 0)
      continue; // stale entry: the voxel was popped at a smaller or equal distance (lazy deletion)
    state[v] |= detail::SETTLED;
    const double dv = d[v];
    const double sv = s[v];
    const std::int32_t lv = m_label[static_cast<std::size_t>(v)];
    const int k = static_cast<int>(v / nxy);
    const std::int64_t rest = v - k * nxy;
    const int j = static_cast<int>(rest / nx);
    const int i = static_cast<int>(rest - std::int64_t{j} * nx);
    if (i > 0 && i < nx - 1 && j > 0 && j < ny - 1 && k > 0 && k < nz - 1) {
      for (const Step& step : steps)
        relax(v, dv, sv, lv, step);
    } else {
      for (const Step& step : steps) {
        const int a = i + step.di;
        const int b = j + step.dj;
        const int c = k + step.dk;
        if (a < 0 || a >= nx || b < 0 || b >= ny || c < 0 || c >= nz)
          continue;
        relax(v, dv, sv, lv, step);
      }
    }
  }
}

} // namespace framesim::distance

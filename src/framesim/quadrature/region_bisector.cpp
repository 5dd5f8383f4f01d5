#include "framesim/quadrature/region_bisector.hpp"

#include <limits>

#include "framesim/core/error.hpp"

namespace framesim::quadrature {

namespace {

Eigen::Vector3d centroid_of(const geometry::VoxelGrid& grid, std::span<const std::int64_t> voxels,
                            std::span<const std::uint8_t> side, std::uint8_t which) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t count = 0;
  for (std::size_t i = 0; i < voxels.size(); ++i)
    if (side.empty() || side[i] == which) {
      sum += grid.centre(voxels[i]);
      ++count;
    }
  return sum / static_cast<double>(count);
}

// The voxel of the selected part nearest to `point` (lowest index on ties).
std::int64_t nearest_to(const geometry::VoxelGrid& grid, std::span<const std::int64_t> voxels,
                        std::span<const std::uint8_t> side, std::uint8_t which, const Eigen::Vector3d& point) {
  std::int64_t best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    if (!side.empty() && side[i] != which)
      continue;
    const double d2 = (grid.centre(voxels[i]) - point).squaredNorm();
    if (d2 < best_d2 || (d2 == best_d2 && voxels[i] < best)) {
      best_d2 = d2;
      best = voxels[i];
    }
  }
  return best;
}

} // namespace

RegionBisector::RegionBisector(const geometry::VoxelGrid& grid, bool geodesic)
    : m_grid(grid), m_geodesic(geodesic), m_slowness(static_cast<std::size_t>(grid.voxel_count()), 0.0),
      m_propagator(m_grid, m_slowness, distance::Method::DIJKSTRA) {}

void RegionBisector::assign(std::span<const std::int64_t> voxels, std::int64_t seed0, std::int64_t seed1) {
  m_side.assign(voxels.size(), 0);
  const Eigen::Vector3d c0 = m_grid.centre(seed0);
  const Eigen::Vector3d c1 = m_grid.centre(seed1);
  const auto euclidean_side = [&](std::int64_t v) {
    const Eigen::Vector3d p = m_grid.centre(v);
    return static_cast<std::uint8_t>((p - c1).squaredNorm() < (p - c0).squaredNorm() ? 1 : 0);
  };
  if (!m_geodesic) {
    for (std::size_t i = 0; i < voxels.size(); ++i)
      m_side[i] = euclidean_side(voxels[i]);
  } else {
    const distance::Seed seeds[] = {{seed0, 0.0, 0}, {seed1, 0.0, 1}};
    m_propagator.run(seeds);
    for (std::size_t i = 0; i < voxels.size(); ++i) {
      const std::int32_t label = m_propagator.label(voxels[i]);
      m_side[i] = label < 0 ? euclidean_side(voxels[i]) : static_cast<std::uint8_t>(label);
    }
  }
  // A seed always keeps its own voxel (distance 0 against > 0), so neither half is empty.
}

Bisection RegionBisector::split(std::span<const std::int64_t> voxels, int lloyd_iterations) {
  FRAMESIM_CHECK(voxels.size() >= 2, "RegionBisector::split: a region of {} voxel(s) cannot be split", voxels.size());
  for (std::int64_t v : voxels)
    m_slowness[static_cast<std::size_t>(v)] = 1.0;

  const Eigen::Vector3d centroid = centroid_of(m_grid, voxels, {}, 0);
  std::int64_t seed0 = nearest_to(m_grid, voxels, {}, 0, centroid);
  std::int64_t seed1 = -1;
  double far_d2 = -1.0;
  for (std::int64_t v : voxels) {
    if (v == seed0)
      continue;
    const double d2 = (m_grid.centre(v) - centroid).squaredNorm();
    if (d2 > far_d2 || (d2 == far_d2 && v < seed1)) {
      far_d2 = d2;
      seed1 = v;
    }
  }

  Bisection out;
  assign(voxels, seed0, seed1);
  for (int it = 0; it < lloyd_iterations; ++it) {
    const std::int64_t next0 = nearest_to(m_grid, voxels, m_side, 0, centroid_of(m_grid, voxels, m_side, 0));
    const std::int64_t next1 = nearest_to(m_grid, voxels, m_side, 1, centroid_of(m_grid, voxels, m_side, 1));
    if (next0 == seed0 && next1 == seed1)
      break;
    seed0 = next0;
    seed1 = next1;
    ++out.lloyd_iterations;
    assign(voxels, seed0, seed1);
  }

  for (std::size_t i = 0; i < voxels.size(); ++i)
    (m_side[i] == 0 ? out.first : out.second).push_back(voxels[i]);
  for (std::int64_t v : voxels)
    m_slowness[static_cast<std::size_t>(v)] = 0.0;
  FRAMESIM_CHECK(!out.first.empty() && !out.second.empty(), "RegionBisector::split: an empty half ({} + {})",
                 out.first.size(), out.second.size());
  return out;
}

} // namespace framesim::quadrature

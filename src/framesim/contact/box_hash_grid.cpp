#include "framesim/contact/box_hash_grid.hpp"

#include <algorithm>
#include <cmath>

#include "framesim/core/error.hpp"

namespace framesim::contact {

namespace {

/// Cell coordinates beyond ±2⁴⁰ are clamped (a box that far from the others shares no cell with them anyway).
constexpr double MAX_CELL = 1099511627776.0;

/// Number of cells of the closed integer range [lo, hi] along each axis, multiplied (as a double: no overflow).
double cell_span(const std::int64_t lo[3], const std::int64_t hi[3]) {
  double count = 1.0;
  for (int axis = 0; axis < 3; ++axis)
    count *= static_cast<double>(hi[axis] - lo[axis] + 1);
  return count;
}

} // namespace

std::size_t BoxHashGrid::CellHash::operator()(const CellKey& key) const {
  // Large odd multipliers (Teschner et al. 2003 use primes) mixed, then folded: distinct cells rarely collide.
  auto h = static_cast<std::uint64_t>(key.i) * 73856093ULL;
  h ^= static_cast<std::uint64_t>(key.j) * 19349663ULL + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  h ^= static_cast<std::uint64_t>(key.k) * 83492791ULL + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  return static_cast<std::size_t>(h ^ (h >> 29));
}

BoxHashGrid::CellKey BoxHashGrid::cell(const Eigen::Vector3d& x) const {
  const Eigen::Vector3d c = ((x - m_origin) / m_cell_size).array().floor().cwiseMax(-MAX_CELL).cwiseMin(MAX_CELL);
  return {static_cast<std::int64_t>(c.x()), static_cast<std::int64_t>(c.y()), static_cast<std::int64_t>(c.z())};
}

BoxHashGrid::BoxHashGrid(std::vector<Eigen::AlignedBox3d> boxes, double min_cell_size) : m_boxes(std::move(boxes)) {
  FRAMESIM_CHECK(min_cell_size > 0.0 && std::isfinite(min_cell_size), "cell size {} must be > 0 and finite",
                 min_cell_size);
  m_cell_size = min_cell_size;
  if (m_boxes.empty())
    return;
  double extent = 0.0;
  m_origin = m_boxes.front().min();
  for (std::size_t b = 0; b < m_boxes.size(); ++b) {
    const Eigen::AlignedBox3d& box = m_boxes[b];
    FRAMESIM_CHECK(!box.isEmpty() && box.min().allFinite() && box.max().allFinite(),
                   "box {} is empty or not finite: min ({}, {}, {}), max ({}, {}, {})", b, box.min().x(), box.min().y(),
                   box.min().z(), box.max().x(), box.max().y(), box.max().z());
    extent += box.sizes().maxCoeff();
    m_origin = m_origin.cwiseMin(box.min());
  }
  m_cell_size = std::max(min_cell_size, extent / static_cast<double>(m_boxes.size()));
  const double budget = 16.0 * static_cast<double>(m_boxes.size()) + 64.0;
  for (;;) {
    double entries = 0.0;
    for (const Eigen::AlignedBox3d& box : m_boxes) {
      const CellKey lo = cell(box.min());
      const CellKey hi = cell(box.max());
      const std::int64_t l[3] = {lo.i, lo.j, lo.k};
      const std::int64_t u[3] = {hi.i, hi.j, hi.k};
      entries += cell_span(l, u);
    }
    if (entries <= budget)
      break;
    m_cell_size *= 2.0;
  }
  std::vector<std::pair<CellKey, std::int32_t>> listed;
  for (std::size_t b = 0; b < m_boxes.size(); ++b) {
    const CellKey lo = cell(m_boxes[b].min());
    const CellKey hi = cell(m_boxes[b].max());
    for (std::int64_t i = lo.i; i <= hi.i; ++i)
      for (std::int64_t j = lo.j; j <= hi.j; ++j)
        for (std::int64_t k = lo.k; k <= hi.k; ++k)
          listed.emplace_back(CellKey{i, j, k}, static_cast<std::int32_t>(b));
  }
  std::sort(listed.begin(), listed.end());
  m_entries.reserve(listed.size());
  m_cells.reserve(listed.size());
  for (std::size_t first = 0; first < listed.size();) {
    std::size_t last = first;
    while (last < listed.size() && listed[last].first == listed[first].first)
      m_entries.push_back(listed[last++].second);
    m_cells.emplace(listed[first].first,
                    std::pair{static_cast<std::uint32_t>(first), static_cast<std::uint32_t>(last)});
    first = last;
  }
}

void BoxHashGrid::query(const Eigen::AlignedBox3d& box, std::vector<std::int32_t>& out) const {
  FRAMESIM_CHECK(!box.isEmpty() && box.min().allFinite() && box.max().allFinite(),
                 "query box is empty or not finite: min ({}, {}, {}), max ({}, {}, {})", box.min().x(), box.min().y(),
                 box.min().z(), box.max().x(), box.max().y(), box.max().z());
  const std::size_t first = out.size();
  const CellKey lo = cell(box.min());
  const CellKey hi = cell(box.max());
  const std::int64_t l[3] = {lo.i, lo.j, lo.k};
  const std::int64_t u[3] = {hi.i, hi.j, hi.k};
  if (cell_span(l, u) > static_cast<double>(m_cells.size())) {
    for (std::size_t b = 0; b < m_boxes.size(); ++b)
      if (m_boxes[b].intersects(box))
        out.push_back(static_cast<std::int32_t>(b));
    return; // already increasing and unique
  }
  for (std::int64_t i = lo.i; i <= hi.i; ++i)
    for (std::int64_t j = lo.j; j <= hi.j; ++j)
      for (std::int64_t k = lo.k; k <= hi.k; ++k) {
        const auto it = m_cells.find(CellKey{i, j, k});
        if (it == m_cells.end())
          continue;
        for (std::uint32_t e = it->second.first; e < it->second.second; ++e)
          if (m_boxes[static_cast<std::size_t>(m_entries[e])].intersects(box))
            out.push_back(m_entries[e]);
      }
  const auto begin = out.begin() + static_cast<std::ptrdiff_t>(first);
  std::sort(begin, out.end());
  out.erase(std::unique(begin, out.end()), out.end());
}

} // namespace framesim::contact

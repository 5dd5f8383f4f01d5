#pragma once
/// The broad phase of BodyContactEnergy shared by its evaluation and its step bound (internal to contact/).
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "framesim/contact/box_hash_grid.hpp"
#include "framesim/contact/contact_surface.hpp"

namespace framesim::contact::detail {

inline constexpr std::size_t GRAIN = 64; ///< points (or pairs) per TBB task

using Positions = std::vector<std::vector<Eigen::Vector3d>>; ///< #bodies × #points, metres

/// The points of every (point body, triangle body) pair flattened into one index range for parallel loops.
class PointTasks {
public:
  PointTasks(const std::vector<ContactSurface>& surfaces, const std::vector<std::pair<int, int>>& ordered) {
    for (const auto& [point_body, triangle_body] : ordered)
      m_start.push_back(m_start.back() + surfaces[static_cast<std::size_t>(point_body)].points.size());
  }
  [[nodiscard]] std::size_t size() const { return m_start.back(); }
  /// (ordered pair, point) of task g.
  [[nodiscard]] std::pair<std::size_t, std::size_t> locate(std::size_t g) const {
    const auto it = std::upper_bound(m_start.begin(), m_start.end(), g) - 1;
    return {static_cast<std::size_t>(it - m_start.begin()), g - *it};
  }

private:
  std::vector<std::size_t> m_start{0};
};

/// The box of body `body`'s vertices `vertices` at x (and at x + dx when `dx` is given: the swept box of a linear
/// motion), not inflated.
template <class Vertices>
Eigen::AlignedBox3d vertex_box(const Positions& x, const Positions* dx, std::size_t body, const Vertices& vertices) {
  Eigen::AlignedBox3d box;
  for (const std::int32_t v : vertices) {
    const Eigen::Vector3d& y = x[body][static_cast<std::size_t>(v)];
    box.extend(y);
    if (dx != nullptr)
      box.extend(Eigen::Vector3d(y + (*dx)[body][static_cast<std::size_t>(v)]));
  }
  return box;
}

/// Per body that holds triangles of some pair, the grid of its triangles' boxes: the box of the vertices at x (and
/// at x + dx when `dx` is given: the swept box of a linear motion), inflated by `inflation` metres.
inline std::vector<BoxHashGrid> triangle_grids(const std::vector<ContactSurface>& surfaces,
                                               const std::vector<std::pair<int, int>>& ordered, const Positions& x,
                                               const Positions* dx, double inflation) {
  std::vector<BoxHashGrid> grids(surfaces.size());
  std::vector<bool> needed(surfaces.size(), false);
  for (const auto& [point_body, triangle_body] : ordered)
    needed[static_cast<std::size_t>(triangle_body)] = true;
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(inflation);
  for (std::size_t body = 0; body < surfaces.size(); ++body) {
    if (!needed[body])
      continue;
    std::vector<Eigen::AlignedBox3d> boxes;
    boxes.reserve(surfaces[body].triangles.size());
    for (const auto& triangle : surfaces[body].triangles) {
      const Eigen::AlignedBox3d box = vertex_box(x, dx, body, triangle);
      boxes.emplace_back(box.min() - pad, box.max() + pad);
    }
    grids[body] = BoxHashGrid(std::move(boxes), inflation);
  }
  return grids;
}

/// Calls visit(point_body, point, triangle_body, triangle) in parallel (visit must be thread-safe) for every point
/// of every ordered pair whose box `point_box(point_body, point)` meets a triangle box of the other body's grid.
template <class PointBox, class Visit>
void visit_candidates(const std::vector<ContactSurface>& surfaces, const std::vector<std::pair<int, int>>& ordered,
                      const std::vector<BoxHashGrid>& grids, const PointBox& point_box, const Visit& visit) {
  const PointTasks tasks(surfaces, ordered);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, tasks.size(), GRAIN), [&](const auto& range) {
    std::vector<std::int32_t> found;
    for (std::size_t g = range.begin(); g != range.end(); ++g) {
      const auto [o, p] = tasks.locate(g);
      const auto [point_body, triangle_body] = ordered[o];
      found.clear();
      grids[static_cast<std::size_t>(triangle_body)].query(point_box(point_body, p), found);
      for (const std::int32_t t : found)
        visit(point_body, static_cast<std::int32_t>(p), triangle_body, t);
    }
  });
}

} // namespace framesim::contact::detail

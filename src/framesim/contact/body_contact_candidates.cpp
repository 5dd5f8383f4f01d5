// BodyContactEnergy's point–triangle candidate pairs: the Verlet list reused while no point has moved its margin,
// the broad phase over the triangle hash grids, and the merging of pairs that share a closest feature.
#include <algorithm>
#include <cmath>
#include <mutex>
#include <tuple>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "framesim/contact/body_contact_broad_phase.hpp"
#include "framesim/contact/body_contact_energy.hpp"
#include "framesim/contact/box_hash_grid.hpp"
#include "framesim/contact/edge_edge_distance.hpp"
#include "framesim/contact/point_triangle_distance.hpp"

namespace framesim::contact {

using detail::GRAIN;
using detail::triangle_grids;
using detail::visit_candidates;

double BodyContactEnergy::displacement_since_reference(const Positions& x) const {
  double moved = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i)
    for (std::size_t p = 0; p < x[i].size(); ++p)
      moved = std::max(moved, (x[i][p] - m_neighbourhood.reference[i][p]).squaredNorm());
  return std::sqrt(moved);
}

std::vector<BodyContactEnergy::Candidate> BodyContactEnergy::close_pairs(const Positions& x, double range) const {
  const double dhat = m_parameters.dhat;
  if (!(range <= dhat))
    return broad_phase_pairs(x, range);
  const std::lock_guard<std::mutex> lock(m_neighbourhood_mutex);
  const bool rebuilt = update_neighbourhood(x);
  std::vector<Candidate> pairs = m_neighbourhood.candidates;
  if (!rebuilt)
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pairs.size(), GRAIN), [&](const auto& r) {
      for (std::size_t k = r.begin(); k != r.end(); ++k) {
        const auto v = vertices(x, pairs[k]);
        pairs[k].distance = point_triangle_distance_value(*v[0], *v[1], *v[2], *v[3], &pairs[k].region);
      }
    });
  std::erase_if(pairs, [&](const Candidate& c) { return !(c.distance < range); });
  return pairs;
}

bool BodyContactEnergy::update_neighbourhood(const Positions& x) const {
  const double dhat = m_parameters.dhat;
  Neighbourhood& near = m_neighbourhood;
  const double moved = near.valid ? displacement_since_reference(x) : 0.0;
  if (near.valid && moved < near.margin)
    return false;
  // The margin follows the motion that outdated the list (the first list gets d̂), within [d̂, 10 d̂]: a wider
  // list lasts longer but holds more pairs to filter.
  near.margin = std::clamp(moved, dhat, 10.0 * dhat);
  near.reference = x;
  near.candidates = broad_phase_pairs(x, dhat + 2.0 * near.margin);
  near.edge_candidates = broad_phase_edge_pairs(x, dhat + 2.0 * near.margin);
  near.valid = true;
  return true;
}

std::vector<BodyContactEnergy::EdgeCandidate> BodyContactEnergy::close_edge_pairs(const Positions& x,
                                                                                  double range) const {
  if (!(range <= m_parameters.dhat))
    return broad_phase_edge_pairs(x, range);
  const std::lock_guard<std::mutex> lock(m_neighbourhood_mutex);
  const bool rebuilt = update_neighbourhood(x);
  std::vector<EdgeCandidate> pairs = m_neighbourhood.edge_candidates;
  if (!rebuilt)
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pairs.size(), GRAIN), [&](const auto& r) {
      for (std::size_t k = r.begin(); k != r.end(); ++k) {
        const auto v = edge_vertices(x, pairs[k]);
        pairs[k].distance = edge_edge_distance_value(*v[0], *v[1], *v[2], *v[3]);
      }
    });
  std::erase_if(pairs, [&](const EdgeCandidate& c) { return !(c.distance < range); });
  return pairs;
}

std::vector<BodyContactEnergy::Candidate> BodyContactEnergy::broad_phase_pairs(const Positions& x, double range) const {
  const std::vector<BoxHashGrid> grids = triangle_grids(m_surfaces, m_ordered_pairs, x, nullptr, range);
  tbb::enumerable_thread_specific<std::vector<Candidate>> found;
  const auto point_box = [&](int body, std::size_t p) {
    const Eigen::Vector3d& y = x[static_cast<std::size_t>(body)][p];
    return Eigen::AlignedBox3d(y, y);
  };
  visit_candidates(m_surfaces, m_ordered_pairs, grids, point_box,
                   [&](std::int32_t point_body, std::int32_t point, std::int32_t triangle_body, std::int32_t triangle) {
                     Candidate c{point_body, point, triangle_body, triangle, 0.0};
                     const auto v = vertices(x, c);
                     c.distance = point_triangle_distance_value(*v[0], *v[1], *v[2], *v[3], &c.region);
                     if (c.distance < range)
                       found.local().push_back(c);
                   });
  std::vector<Candidate> pairs;
  for (const std::vector<Candidate>& local : found)
    pairs.insert(pairs.end(), local.begin(), local.end());
  std::sort(pairs.begin(), pairs.end(), [](const Candidate& a, const Candidate& b) {
    return std::tie(a.point_body, a.point, a.triangle_body, a.triangle) <
           std::tie(b.point_body, b.point, b.triangle_body, b.triangle);
  });
  return pairs;
}

std::vector<BodyContactEnergy::Candidate> BodyContactEnergy::merged(std::vector<Candidate> pairs) const {
  // The closest feature as (kind, index, index): 0 a vertex, 1 an edge (sorted vertices), 2 the triangle's face.
  const auto feature = [&](const Candidate& c) {
    const auto& t =
        m_surfaces[static_cast<std::size_t>(c.triangle_body)].triangles[static_cast<std::size_t>(c.triangle)];
    const auto edge = [](std::int32_t u, std::int32_t v) { return std::make_tuple(1, std::min(u, v), std::max(u, v)); };
    switch (c.region) {
    case PointTriangleRegion::VERTEX_A:
      return std::make_tuple(0, t[0], 0);
    case PointTriangleRegion::VERTEX_B:
      return std::make_tuple(0, t[1], 0);
    case PointTriangleRegion::VERTEX_C:
      return std::make_tuple(0, t[2], 0);
    case PointTriangleRegion::EDGE_AB:
      return edge(t[0], t[1]);
    case PointTriangleRegion::EDGE_BC:
      return edge(t[1], t[2]);
    case PointTriangleRegion::EDGE_CA:
      return edge(t[2], t[0]);
    case PointTriangleRegion::FACE:
    default:
      return std::make_tuple(2, c.triangle, 0);
    }
  };
  std::vector<Candidate> out;
  out.reserve(pairs.size());
  std::vector<std::pair<std::tuple<int, std::int32_t, std::int32_t>, std::size_t>> run;
  for (std::size_t begin = 0; begin < pairs.size();) {
    std::size_t end = begin + 1;
    while (end < pairs.size() && pairs[end].point_body == pairs[begin].point_body &&
           pairs[end].point == pairs[begin].point && pairs[end].triangle_body == pairs[begin].triangle_body)
      ++end;
    run.clear();
    for (std::size_t k = begin; k < end; ++k)
      run.emplace_back(feature(pairs[k]), k);
    std::sort(run.begin(), run.end()); // by feature, then by triangle (pairs are sorted by triangle)
    for (std::size_t r = 0; r < run.size(); ++r) {
      if (r > 0 && run[r].first == run[r - 1].first && pairs[run[r].second].distance > 0.0) {
        ++out.back().multiplicity;
        continue;
      }
      out.push_back(pairs[run[r].second]);
    }
    begin = end;
  }
  return out;
}

} // namespace framesim::contact

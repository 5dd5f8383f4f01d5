// BodyContactEnergy's continuous-collision step bound (max_step) and its closest-distance queries (min_distance).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "framesim/contact/body_contact_broad_phase.hpp"
#include "framesim/contact/body_contact_energy.hpp"
#include "framesim/contact/conservative_advancement.hpp"
#include "framesim/contact/edge_edge_distance.hpp"
#include "framesim/contact/point_triangle_distance.hpp"
#include "framesim/core/error.hpp"

namespace framesim::contact {

namespace {

using detail::GRAIN;
using detail::triangle_grids;
using detail::visit_candidates;

/// Conservative advancement of one pair on the linear trajectories x + α dx over [α₀, α₁]: the first α there
/// where its distance(α) reaches the floor min(CCD_SEPARATION · d(0), d̂) (within 1e-3 of the clearance above it,
/// capped at 10 d̂), α₁ when it does not. Each advance is the clearance left over `bound`, a bound on |∂d/∂α| (for
/// a point and a triangle |dp| + max_i |dv_i|: d is 1-Lipschitz in the point and in each vertex, and a triangle
/// point moves at most as fast as its fastest vertex; for two edges max |da_i| + max |db_j|), so d stays above the
/// floor. Capping the floor at d̂ makes the answer independent of the sub-steps: a pair that is no candidate in a
/// sub-step stays farther than d̂ in it. 0 when the pair starts in contact.
template <class Distance>
double advancement(const Distance& distance, double bound, double alpha_begin, double alpha_end, double dhat) {
  const double d0 = distance(0.0);
  if (!(d0 > 0.0))
    return 0.0;
  if (bound == 0.0)
    return alpha_end;
  // floor = CCD_SEPARATION · min(d₀, 10 d̂) = min(CCD_SEPARATION · d₀, d̂); the tolerance scales with it.
  const double reference = std::min(d0, dhat / CCD_SEPARATION);
  const double floor = CCD_SEPARATION * reference;
  const double tolerance = 1e-3 * (reference - floor);
  // It converges geometrically towards the first time the floor is reached (or passes α₁ when it is not).
  constexpr int MAX_ADVANCES = 100;
  double alpha = alpha_begin;
  double clearance = alpha_begin == 0.0 ? d0 - floor : distance(alpha_begin) - floor;
  for (int i = 0; i < MAX_ADVANCES && clearance > tolerance; ++i) {
    const double advance = clearance / bound;
    if (alpha + advance >= alpha_end)
      return alpha_end;
    alpha += advance;
    clearance = distance(alpha) - floor;
  }
  return alpha; // at the floor: this is the step bound
}

/// advancement() of a point–triangle pair [x_p, x_a, x_b, x_c].
double pair_advancement(const std::array<const Eigen::Vector3d*, 4>& x, const std::array<const Eigen::Vector3d*, 4>& dx,
                        double alpha_begin, double alpha_end, double dhat) {
  const auto distance = [&](double alpha) {
    return point_triangle_distance_value(*x[0] + alpha * *dx[0], *x[1] + alpha * *dx[1], *x[2] + alpha * *dx[2],
                                         *x[3] + alpha * *dx[3]);
  };
  const double bound = dx[0]->norm() + std::max({dx[1]->norm(), dx[2]->norm(), dx[3]->norm()});
  return advancement(distance, bound, alpha_begin, alpha_end, dhat);
}

/// advancement() of an edge pair [a0, a1, b0, b1].
double edge_advancement(const std::array<const Eigen::Vector3d*, 4>& x, const std::array<const Eigen::Vector3d*, 4>& dx,
                        double alpha_begin, double alpha_end, double dhat) {
  const auto distance = [&](double alpha) {
    return edge_edge_distance_value(*x[0] + alpha * *dx[0], *x[1] + alpha * *dx[1], *x[2] + alpha * *dx[2],
                                    *x[3] + alpha * *dx[3]);
  };
  const double bound = std::max(dx[0]->norm(), dx[1]->norm()) + std::max(dx[2]->norm(), dx[3]->norm());
  return advancement(distance, bound, alpha_begin, alpha_end, dhat);
}
} // namespace

double BodyContactEnergy::max_step(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const {
  if (m_ordered_pairs.empty())
    return 1.0;
  if (!q.allFinite() || !dq.allFinite())
    return 0.0; // no step along a broken direction
  const Positions x = positions(q);
  const Positions dx = positions(dq);
  {
    // Within the neighbourhood's margin every pair that comes closer than d̂ along the sweep is a candidate (a pair
    // that stays farther never reaches its floor min(CCD_SEPARATION · d₀, d̂)).
    const std::lock_guard<std::mutex> lock(m_neighbourhood_mutex);
    if (m_neighbourhood.valid) {
      double sweep = 0.0;
      for (std::size_t i = 0; i < x.size(); ++i)
        for (std::size_t p = 0; p < x[i].size(); ++p)
          sweep = std::max(sweep, (x[i][p] - m_neighbourhood.reference[i][p]).norm() + dx[i][p].norm());
      if (sweep < m_neighbourhood.margin) {
        const std::vector<Candidate>& candidates = m_neighbourhood.candidates;
        tbb::enumerable_thread_specific<double> alpha(1.0);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, candidates.size(), GRAIN), [&](const auto& r) {
          double& local = alpha.local();
          for (std::size_t k = r.begin(); k != r.end(); ++k)
            local = std::min(local, pair_advancement(vertices(x, candidates[k]), vertices(dx, candidates[k]), 0.0, 1.0,
                                                     m_parameters.dhat));
        });
        const std::vector<EdgeCandidate>& edges = m_neighbourhood.edge_candidates;
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, edges.size(), GRAIN), [&](const auto& r) {
          double& local = alpha.local();
          for (std::size_t k = r.begin(); k != r.end(); ++k)
            local = std::min(local, edge_advancement(edge_vertices(x, edges[k]), edge_vertices(dx, edges[k]), 0.0, 1.0,
                                                     m_parameters.dhat));
        });
        double result = 1.0;
        for (const double a : alpha)
          result = std::min(result, a);
        return result;
      }
    }
  }
  // Swept boxes much longer than the triangles would make the grid's cells huge and the broad phase quadratic, so
  // the step is cut into K sub-steps whose sweeps are about four triangle boxes long (K <= MAX_INTERVALS: a
  // measured balance between the cells a sweep spans and the grids built), taken in order: the first sub-step in
  // which some pair reaches its floor holds the bound, later ones are never built.
  constexpr int MAX_INTERVALS = 16;
  double longest = 0.0;
  double extent = 0.0;
  std::size_t triangles = 0;
  for (const auto& [point_body, triangle_body] : m_ordered_pairs) {
    for (const Eigen::Vector3d& d : dx[static_cast<std::size_t>(point_body)])
      longest = std::max(longest, d.norm());
    for (const auto& triangle : m_surfaces[static_cast<std::size_t>(triangle_body)].triangles) {
      Eigen::AlignedBox3d box;
      for (const std::int32_t v : triangle)
        box.extend(x[static_cast<std::size_t>(triangle_body)][static_cast<std::size_t>(v)]);
      extent += box.sizes().maxCoeff() + 2.0 * m_parameters.dhat;
      ++triangles;
    }
  }
  if (triangles == 0 || longest == 0.0)
    return 1.0;
  extent /= static_cast<double>(triangles);
  const int intervals = static_cast<int>(std::clamp(std::ceil(longest / (4.0 * extent)), 1.0, double{MAX_INTERVALS}));
  Positions y = x;
  Positions step = dx;
  for (std::vector<Eigen::Vector3d>& body : step)
    for (Eigen::Vector3d& d : body)
      d /= intervals;
  for (int k = 0; k < intervals; ++k) {
    const double alpha_begin = static_cast<double>(k) / intervals;
    const double alpha_end = k + 1 == intervals ? 1.0 : static_cast<double>(k + 1) / intervals;
    for (std::size_t i = 0; i < y.size(); ++i)
      for (std::size_t p = 0; p < y[i].size(); ++p)
        y[i][p] = x[i][p] + alpha_begin * dx[i][p];
    const std::vector<BoxHashGrid> grids = triangle_grids(m_surfaces, m_ordered_pairs, y, &step, m_parameters.dhat);
    tbb::enumerable_thread_specific<double> alpha(alpha_end);
    const auto point_box = [&](int body, std::size_t p) {
      const Eigen::Vector3d& start = y[static_cast<std::size_t>(body)][p];
      Eigen::AlignedBox3d box(start, start);
      box.extend(Eigen::Vector3d(start + step[static_cast<std::size_t>(body)][p]));
      return box;
    };
    visit_candidates(
        m_surfaces, m_ordered_pairs, grids, point_box,
        [&](std::int32_t point_body, std::int32_t point, std::int32_t triangle_body, std::int32_t triangle) {
          const Candidate c{point_body, point, triangle_body, triangle, 0.0};
          double& local = alpha.local();
          if (local > alpha_begin) // else this sub-step already holds the bound (no pair gives less)
            local = std::min(
                local, pair_advancement(vertices(x, c), vertices(dx, c), alpha_begin, alpha_end, m_parameters.dhat));
        });
    const std::vector<EdgeCandidate> edges = broad_phase_edge_pairs(y, m_parameters.dhat, &step);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, edges.size(), GRAIN), [&](const auto& r) {
      double& local = alpha.local();
      for (std::size_t e = r.begin(); e != r.end(); ++e)
        if (local > alpha_begin)
          local = std::min(local, edge_advancement(edge_vertices(x, edges[e]), edge_vertices(dx, edges[e]), alpha_begin,
                                                   alpha_end, m_parameters.dhat));
    });
    double result = alpha_end;
    for (const double a : alpha)
      result = std::min(result, a);
    if (result < alpha_end)
      return result;
  }
  return 1.0;
}
double BodyContactEnergy::min_distance(const Eigen::VectorXd& q, double range) const {
  FRAMESIM_CHECK(range > 0.0, "min_distance range {} must be > 0", range);
  const Positions x = positions(q);
  double closest = std::numeric_limits<double>::infinity();
  if (std::isfinite(range)) {
    for (const Candidate& c : close_pairs(x, range))
      closest = std::min(closest, c.distance);
    for (const EdgeCandidate& c : close_edge_pairs(x, range))
      closest = std::min(closest, c.distance);
    return closest;
  }
  // Every pair: no broad phase can bound an infinite range.
  for (const auto& [point_body, triangle_body] : m_ordered_pairs) {
    const ContactSurface& triangles = m_surfaces[static_cast<std::size_t>(triangle_body)];
    for (std::size_t p = 0; p < x[static_cast<std::size_t>(point_body)].size(); ++p)
      for (std::size_t t = 0; t < triangles.triangles.size(); ++t) {
        const Candidate c{point_body, static_cast<std::int32_t>(p), triangle_body, static_cast<std::int32_t>(t), 0.0};
        const auto v = vertices(x, c);
        closest = std::min(closest, point_triangle_distance_value(*v[0], *v[1], *v[2], *v[3]));
      }
  }
  for (const auto& [i, j] : m_pairs)
    for (std::size_t a = 0; a < m_edges[static_cast<std::size_t>(i)].size(); ++a)
      for (std::size_t b = 0; b < m_edges[static_cast<std::size_t>(j)].size(); ++b) {
        const auto v =
            edge_vertices(x, EdgeCandidate{i, static_cast<std::int32_t>(a), j, static_cast<std::int32_t>(b), 0.0});
        closest = std::min(closest, edge_edge_distance_value(*v[0], *v[1], *v[2], *v[3]));
      }
  return closest;
}

} // namespace framesim::contact

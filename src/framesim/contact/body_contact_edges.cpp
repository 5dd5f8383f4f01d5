// BodyContactEnergy's edge–edge term: the surfaces' edges, their broad phase and the mollified barrier of one pair.
#include <algorithm>
#include <cmath>
#include <tuple>

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "framesim/contact/barrier.hpp"
#include "framesim/contact/body_contact_broad_phase.hpp"
#include "framesim/contact/body_contact_energy.hpp"
#include "framesim/contact/box_hash_grid.hpp"
#include "framesim/contact/distance_duals.hpp"
#include "framesim/contact/edge_edge_distance.hpp"

namespace framesim::contact {

namespace {

constexpr std::size_t EDGE_GRAIN = 64; ///< edges per TBB task

/// IPC's threshold of the parallel-edge mollifier: ε× = EPSILON_CROSS |e_a|² |e_b|² at rest (Li et al. 2020, §4.3).
constexpr double EPSILON_CROSS = 1e-3;

} // namespace

std::array<const Eigen::Vector3d*, 4> BodyContactEnergy::edge_vertices(const Positions& x,
                                                                       const EdgeCandidate& c) const {
  const auto ba = static_cast<std::size_t>(c.body_a);
  const auto bb = static_cast<std::size_t>(c.body_b);
  const auto& ea = m_edges[ba][static_cast<std::size_t>(c.edge_a)];
  const auto& eb = m_edges[bb][static_cast<std::size_t>(c.edge_b)];
  return {&x[ba][static_cast<std::size_t>(ea[0])], &x[ba][static_cast<std::size_t>(ea[1])],
          &x[bb][static_cast<std::size_t>(eb[0])], &x[bb][static_cast<std::size_t>(eb[1])]};
}

std::vector<BodyContactEnergy::EdgeCandidate>
BodyContactEnergy::broad_phase_edge_pairs(const Positions& x, double range, const Positions* dx) const {
  std::vector<EdgeCandidate> pairs;
  const Eigen::Vector3d pad = Eigen::Vector3d::Constant(range);
  const auto edge_box = [&](std::size_t body, const std::array<std::int32_t, 2>& e) {
    return detail::vertex_box(x, dx, body, e);
  };
  for (const auto& [i, j] : m_pairs) {
    const auto bi = static_cast<std::size_t>(i);
    const auto bj = static_cast<std::size_t>(j);
    if (m_edges[bi].empty() || m_edges[bj].empty())
      continue;
    std::vector<Eigen::AlignedBox3d> boxes;
    boxes.reserve(m_edges[bj].size());
    for (const auto& e : m_edges[bj]) {
      const Eigen::AlignedBox3d box = edge_box(bj, e);
      boxes.emplace_back(box.min() - pad, box.max() + pad);
    }
    const BoxHashGrid grid(std::move(boxes), range);
    tbb::enumerable_thread_specific<std::vector<EdgeCandidate>> found;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, m_edges[bi].size(), EDGE_GRAIN), [&](const auto& r) {
      std::vector<std::int32_t> hits;
      std::vector<EdgeCandidate>& local = found.local();
      for (std::size_t a = r.begin(); a != r.end(); ++a) {
        hits.clear();
        grid.query(edge_box(bi, m_edges[bi][a]), hits);
        for (const std::int32_t b : hits) {
          EdgeCandidate c{i, static_cast<std::int32_t>(a), j, b, 0.0};
          const auto v = edge_vertices(x, c);
          c.distance = edge_edge_distance_value(*v[0], *v[1], *v[2], *v[3]);
          if (dx != nullptr || c.distance < range) // swept: every box overlap is a candidate of the step bound
            local.push_back(c);
        }
      }
    });
    for (const std::vector<EdgeCandidate>& local : found)
      pairs.insert(pairs.end(), local.begin(), local.end());
  }
  std::sort(pairs.begin(), pairs.end(), [](const EdgeCandidate& a, const EdgeCandidate& b) {
    return std::tie(a.body_a, a.edge_a, a.body_b, a.edge_b) < std::tie(b.body_a, b.edge_a, b.body_b, b.edge_b);
  });
  return pairs;
}

BodyContactEnergy::EdgeTerms BodyContactEnergy::edge_terms(const Positions& x, const EdgeCandidate& c,
                                                           int order) const {
  EdgeTerms out;
  const double dhat = m_parameters.dhat;
  const auto v = edge_vertices(x, c);
  const EdgeEdgeDistance d = edge_edge_distance(*v[0], *v[1], *v[2], *v[3], order >= 2);
  if (!(d.value < dhat))
    return out;
  const auto ba = static_cast<std::size_t>(c.body_a);
  const auto bb = static_cast<std::size_t>(c.body_b);
  const auto& ea = m_edges[ba][static_cast<std::size_t>(c.edge_a)];
  const auto& eb = m_edges[bb][static_cast<std::size_t>(c.edge_b)];
  // The pair's weight: κ times the mean collision area of its four endpoints.
  const auto& areas_a = m_surfaces[ba].points.areas;
  const auto& areas_b = m_surfaces[bb].points.areas;
  const double weight = m_parameters.stiffness * 0.25 *
                        (areas_a[static_cast<std::size_t>(ea[0])] + areas_a[static_cast<std::size_t>(ea[1])] +
                         areas_b[static_cast<std::size_t>(eb[0])] + areas_b[static_cast<std::size_t>(eb[1])]);
  // The mollifier m(c), c = |e_a × e_b|², of its exact derivatives (dual numbers over the 12 coordinates).
  using D = detail::Dual<12, true>;
  std::array<detail::Vec3<D>, 4> y{};
  for (int k = 0; k < 4; ++k)
    y[static_cast<std::size_t>(k)] = {D::variable(v[static_cast<std::size_t>(k)]->x(), 3 * k),
                                      D::variable(v[static_cast<std::size_t>(k)]->y(), 3 * k + 1),
                                      D::variable(v[static_cast<std::size_t>(k)]->z(), 3 * k + 2)};
  const detail::Vec3<D> n = detail::cross(y[1] - y[0], y[3] - y[2]);
  const D cross = detail::dot(n, n);
  const double epsilon = EPSILON_CROSS * m_edge_rest_squared[ba][static_cast<std::size_t>(c.edge_a)] *
                         m_edge_rest_squared[bb][static_cast<std::size_t>(c.edge_b)];
  double m = 1.0, m1 = 0.0, m2 = 0.0; // m, dm/dc, d²m/dc²
  if (epsilon > 0.0 && cross.v < epsilon) {
    const double r = cross.v / epsilon;
    m = (2.0 - r) * r;
    m1 = (2.0 - 2.0 * r) / epsilon;
    m2 = -2.0 / (epsilon * epsilon);
  }
  const double b = barrier(d.value, dhat);
  out.value = weight * m * b;
  if (order < 1 || !(d.value > 0.0))
    return out;
  const double b1 = barrier_first_derivative(d.value, dhat);
  out.gradient = weight * (m * b1 * d.gradient + b * m1 * cross.g);
  if (order < 2)
    return out;
  const double b2 = barrier_second_derivative(d.value, dhat);
  out.hessian = weight * (m * (b2 * d.gradient * d.gradient.transpose() + b1 * d.hessian) +
                          b * (m2 * cross.g * cross.g.transpose() + m1 * cross.h) +
                          m1 * b1 * (d.gradient * cross.g.transpose() + cross.g * d.gradient.transpose()));
  return out;
}

} // namespace framesim::contact

#include "framesim/contact/body_contact_energy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <utility>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "framesim/contact/barrier.hpp"
#include "framesim/contact/body_contact_broad_phase.hpp"
#include "framesim/contact/box_hash_grid.hpp"
#include "framesim/contact/conservative_advancement.hpp"
#include "framesim/contact/edge_edge_distance.hpp"
#include "framesim/contact/point_triangle_distance.hpp"
#include "framesim/core/error.hpp"
#include "framesim/core/project_psd.hpp"
#include "framesim/kinematics/frame_type.hpp"

namespace framesim::contact {

namespace {

using Matrix12 = Eigen::Matrix<double, 12, 12>;
using Vector12 = Eigen::Matrix<double, 12, 1>;
using Positions = std::vector<std::vector<Eigen::Vector3d>>;

using detail::GRAIN;

/// The corners of [x_p, x_a, x_b, x_c] the distance of `region` depends on (the others' rows of its derivatives are
/// zero): all four on the face, the point and two vertices on an edge, the point and one vertex at a vertex.
struct Corners {
  std::array<int, 4> index{};
  int count = 0;
};
Corners region_corners(PointTriangleRegion region) {
  switch (region) {
  case PointTriangleRegion::EDGE_AB:
    return {{0, 1, 2, 0}, 3};
  case PointTriangleRegion::EDGE_BC:
    return {{0, 2, 3, 0}, 3};
  case PointTriangleRegion::EDGE_CA:
    return {{0, 3, 1, 0}, 3};
  case PointTriangleRegion::VERTEX_A:
    return {{0, 1, 0, 0}, 2};
  case PointTriangleRegion::VERTEX_B:
    return {{0, 2, 0, 0}, 2};
  case PointTriangleRegion::VERTEX_C:
    return {{0, 3, 0, 0}, 2};
  case PointTriangleRegion::FACE:
  default:
    return {{0, 1, 2, 3}, 4};
  }
}

/// The PSD projection of the pair block K (12×12) restricted to the C corners `c` (K is zero outside them). The
/// distance does not change when all its points translate together, so K annihilates the common translations
/// 1_C ⊗ u: with Q = H ⊗ I₃, H a C × (C − 1) orthonormal basis of 1_C's complement (Helmert's contrasts),
/// K = Q (Qᵀ K Q) Qᵀ and its projection is Q (Qᵀ K Q)₊ Qᵀ, an eigenproblem of 3(C − 1): 3×3 at a vertex (closed
/// form), 6×6 on an edge, 9×9 on the face instead of 6, 9 and 12.
template <int C>
void project_psd_on_corners(Matrix12& K, const Corners& c) {
  constexpr int N = 3 * C;
  constexpr int R = 3 * (C - 1);
  Eigen::Matrix<double, N, N> sub;
  for (int a = 0; a < C; ++a)
    for (int b = 0; b < C; ++b)
      sub.template block<3, 3>(3 * a, 3 * b) =
          K.block<3, 3>(3 * c.index[static_cast<std::size_t>(a)], 3 * c.index[static_cast<std::size_t>(b)]);
  Eigen::Matrix<double, N, R> Q = Eigen::Matrix<double, N, R>::Zero();
  for (int j = 1; j < C; ++j) {
    const double scale = 1.0 / std::sqrt(static_cast<double>(j * (j + 1)));
    for (int i = 0; i <= j; ++i)
      Q.template block<3, 3>(3 * i, 3 * (j - 1)) = Eigen::Matrix3d::Identity() * (i < j ? scale : -j * scale);
  }
  const Eigen::Matrix<double, R, R> reduced = Q.transpose() * sub * Q;
  sub = Q * core::project_psd<R>(reduced) * Q.transpose();
  for (int a = 0; a < C; ++a)
    for (int b = 0; b < C; ++b)
      K.block<3, 3>(3 * c.index[static_cast<std::size_t>(a)], 3 * c.index[static_cast<std::size_t>(b)]) =
          sub.template block<3, 3>(3 * a, 3 * b);
}

} // namespace

BodyContactEnergy::BodyContactEnergy(std::vector<ContactSurface> surfaces, Eigen::Index total_dofs,
                                     std::vector<std::pair<int, int>> pairs, ContactParameters parameters,
                                     bool edge_edge)
    : m_surfaces(std::move(surfaces)), m_total_dofs(total_dofs), m_parameters(parameters) {
  m_edge_edge = edge_edge;
  FRAMESIM_CHECK(parameters.dhat > 0.0 && parameters.stiffness > 0.0, "contact parameters d̂ {}, κ {} must be > 0",
                 parameters.dhat, parameters.stiffness);
  FRAMESIM_CHECK(total_dofs >= 0, "total_dofs {}", total_dofs);
  // Blocks of one frame's DOFs; without bodies any block size works (the pattern is then the diagonal).
  m_frame_dofs = m_surfaces.empty() ? 1 : kinematics::dof_count(m_surfaces.front().points.map.frame_type());
  const Eigen::Index n = m_frame_dofs;
  FRAMESIM_CHECK(total_dofs % n == 0, "{} DOFs are not whole frames of {} DOFs", total_dofs, n);
  std::vector<std::pair<Eigen::Index, Eigen::Index>> ranges;
  for (std::size_t i = 0; i < m_surfaces.size(); ++i) {
    const ContactSurface& s = m_surfaces[i];
    const kinematics::LinearMap& map = s.points.map;
    FRAMESIM_CHECK(map.frame_type() == m_surfaces.front().points.map.frame_type(),
                   "body {} has frame type {}, body 0 {}: all bodies must share one", i,
                   kinematics::frame_type_name(map.frame_type()),
                   kinematics::frame_type_name(m_surfaces.front().points.map.frame_type()));
    FRAMESIM_CHECK(s.points.areas.size() == map.point_count(), "body {}: {} areas for {} collision points", i,
                   s.points.areas.size(), map.point_count());
    FRAMESIM_CHECK(s.dof_offset >= 0 && s.dof_offset % n == 0 && s.dof_offset + map.dof_count() <= total_dofs,
                   "body {}: DOFs [{}, {}) are not whole frames within [0, {})", i, s.dof_offset,
                   s.dof_offset + map.dof_count(), total_dofs);
    for (std::size_t t = 0; t < s.triangles.size(); ++t)
      for (const std::int32_t v : s.triangles[t])
        FRAMESIM_CHECK(v >= 0 && static_cast<std::size_t>(v) < map.point_count(),
                       "body {}: triangle {} names point {} of {}", i, t, v, map.point_count());
    ranges.emplace_back(s.dof_offset, s.dof_offset + map.dof_count());
    m_frame_offsets.push_back(static_cast<std::int32_t>(s.dof_offset / n));
  }
  std::sort(ranges.begin(), ranges.end());
  for (std::size_t i = 1; i < ranges.size(); ++i)
    FRAMESIM_CHECK(ranges[i].first >= ranges[i - 1].second, "bodies' DOF ranges [{}, {}) and [{}, {}) overlap",
                   ranges[i - 1].first, ranges[i - 1].second, ranges[i].first, ranges[i].second);
  const int bodies = static_cast<int>(m_surfaces.size());
  for (auto [i, j] : pairs) {
    FRAMESIM_CHECK(i >= 0 && i < bodies && j >= 0 && j < bodies && i != j,
                   "contact pair ({}, {}) must name two different bodies of {}", i, j, bodies);
    m_pairs.emplace_back(std::min(i, j), std::max(i, j));
  }
  std::sort(m_pairs.begin(), m_pairs.end());
  m_pairs.erase(std::unique(m_pairs.begin(), m_pairs.end()), m_pairs.end());
  for (const auto& [i, j] : m_pairs) {
    m_ordered_pairs.emplace_back(i, j);
    m_ordered_pairs.emplace_back(j, i);
  }
  for (const ContactSurface& surface : m_surfaces) {
    std::vector<std::array<std::int32_t, 2>> edges;
    if (!m_edge_edge) { // no edges: every edge loop is empty
      m_edges.emplace_back();
      m_edge_rest_squared.emplace_back();
      continue;
    }
    for (const auto& t : surface.triangles)
      for (int k = 0; k < 3; ++k) {
        const std::int32_t u = t[static_cast<std::size_t>(k)], v = t[static_cast<std::size_t>((k + 1) % 3)];
        if (u != v)
          edges.push_back({std::min(u, v), std::max(u, v)});
      }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    std::vector<double> rest;
    for (const auto& e : edges)
      rest.push_back((surface.points.map.rest_position(static_cast<std::size_t>(e[1])) -
                      surface.points.map.rest_position(static_cast<std::size_t>(e[0])))
                         .squaredNorm());
    m_edges.push_back(std::move(edges));
    m_edge_rest_squared.push_back(std::move(rest));
  }

  // The pattern: within each colliding body the frames sharing a point or a triangle; across each pair all frames
  // that move some collision point (others never get a value).
  std::vector<std::pair<std::int32_t, std::int32_t>> coupled;
  std::vector<std::vector<std::int32_t>> used(m_surfaces.size());
  std::vector<bool> colliding(m_surfaces.size(), false);
  for (const auto& [i, j] : m_pairs)
    colliding[static_cast<std::size_t>(i)] = colliding[static_cast<std::size_t>(j)] = true;
  const auto couple_all = [&](const std::vector<std::int32_t>& frames) {
    for (std::size_t a = 0; a < frames.size(); ++a)
      for (std::size_t b = a; b < frames.size(); ++b)
        coupled.emplace_back(frames[a], frames[b]);
  };
  std::vector<std::int32_t> frames;
  for (std::size_t i = 0; i < m_surfaces.size(); ++i) {
    if (!colliding[i])
      continue;
    const kinematics::LinearMap& map = m_surfaces[i].points.map;
    const std::int32_t offset = m_frame_offsets[i];
    for (std::size_t p = 0; p < map.point_count(); ++p) {
      frames.clear();
      for (int s = 0; s < map.influence_count(p); ++s)
        frames.push_back(offset + map.frame(p, s));
      couple_all(frames);
      used[i].insert(used[i].end(), frames.begin(), frames.end());
    }
    for (const auto& triangle : m_surfaces[i].triangles) {
      frames.clear();
      for (const std::int32_t v : triangle)
        for (int s = 0; s < map.influence_count(static_cast<std::size_t>(v)); ++s)
          frames.push_back(offset + map.frame(static_cast<std::size_t>(v), s));
      std::sort(frames.begin(), frames.end());
      frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
      couple_all(frames);
    }
    std::sort(used[i].begin(), used[i].end());
    used[i].erase(std::unique(used[i].begin(), used[i].end()), used[i].end());
  }
  for (const auto& [i, j] : m_pairs)
    for (const std::int32_t a : used[static_cast<std::size_t>(i)])
      for (const std::int32_t b : used[static_cast<std::size_t>(j)])
        coupled.emplace_back(a, b);
  m_pattern = energy::BlockPattern(static_cast<std::int32_t>(total_dofs / n), m_frame_dofs, coupled);
  m_positions = m_pattern.assembled_positions();
}

BodyContactEnergy::Positions BodyContactEnergy::positions(const Eigen::VectorXd& q) const {
  FRAMESIM_CHECK(q.size() == m_total_dofs, "{} DOFs for a contact term of {}", q.size(), m_total_dofs);
  FRAMESIM_CHECK(q.allFinite(), "contact positions of non-finite DOFs");
  Positions x(m_surfaces.size());
  for (std::size_t i = 0; i < m_surfaces.size(); ++i) {
    const kinematics::LinearMap& map = m_surfaces[i].points.map;
    x[i] = map.points(Eigen::VectorXd(q.segment(m_surfaces[i].dof_offset, map.dof_count())));
  }
  return x;
}

std::array<const Eigen::Vector3d*, 4> BodyContactEnergy::vertices(const Positions& x, const Candidate& c) const {
  const auto pb = static_cast<std::size_t>(c.point_body);
  const auto tb = static_cast<std::size_t>(c.triangle_body);
  const auto& triangle = m_surfaces[tb].triangles[static_cast<std::size_t>(c.triangle)];
  return {&x[pb][static_cast<std::size_t>(c.point)], &x[tb][static_cast<std::size_t>(triangle[0])],
          &x[tb][static_cast<std::size_t>(triangle[1])], &x[tb][static_cast<std::size_t>(triangle[2])]};
}

double BodyContactEnergy::value(const Eigen::VectorXd& q) const {
  if (!q.allFinite())
    return std::numeric_limits<double>::quiet_NaN(); // as the other terms: the solver reports it
  const Positions x = positions(q);
  const double dhat = m_parameters.dhat;
  double sum = 0.0;
  for (const Candidate& c : merged(close_pairs(x, dhat))) {
    if (!(c.distance > 0.0))
      return std::numeric_limits<double>::infinity();
    sum += c.multiplicity *
           m_surfaces[static_cast<std::size_t>(c.point_body)].points.areas[static_cast<std::size_t>(c.point)] *
           barrier(c.distance, dhat);
  }
  double edges = 0.0;
  for (const EdgeCandidate& c : close_edge_pairs(x, dhat)) {
    if (!(c.distance > 0.0))
      return std::numeric_limits<double>::infinity();
    edges += edge_terms(x, c, 0).value;
  }
  return m_parameters.stiffness * sum + edges;
}

std::vector<Eigen::Matrix<double, 12, 1>> BodyContactEnergy::pair_gradients(const Positions& x,
                                                                            const std::vector<Candidate>& pairs) const {
  std::vector<Vector12> g(pairs.size(), Vector12::Zero());
  const double dhat = m_parameters.dhat;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pairs.size(), GRAIN), [&](const auto& range) {
    for (std::size_t k = range.begin(); k != range.end(); ++k) {
      const Candidate& c = pairs[k];
      if (!(c.distance > 0.0))
        continue; // on the triangle: E = +inf, no derivative
      const auto v = vertices(x, c);
      const PointTriangleDistance d = point_triangle_distance(*v[0], *v[1], *v[2], *v[3], false);
      const double weight =
          c.multiplicity * m_parameters.stiffness *
          m_surfaces[static_cast<std::size_t>(c.point_body)].points.areas[static_cast<std::size_t>(c.point)];
      g[k] = weight * barrier_first_derivative(d.value, dhat) * d.gradient;
    }
  });
  return g;
}

Eigen::VectorXd BodyContactEnergy::gradient(const Eigen::VectorXd& q) const {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(m_total_dofs);
  add_gradient(q, 1.0, g);
  return g;
}

BodyContactEnergy::Forces BodyContactEnergy::forces(const Eigen::VectorXd& q) const {
  const Positions x = positions(q);
  const std::vector<Candidate> pairs = merged(close_pairs(x, m_parameters.dhat));
  const std::vector<Vector12> g = pair_gradients(x, pairs);
  Forces out;
  out.on_points.resize(m_surfaces.size());
  for (std::size_t i = 0; i < m_surfaces.size(); ++i)
    out.on_points[i].assign(m_surfaces[i].points.size(), Eigen::Vector3d::Zero());
  out.totals.assign(m_surfaces.size(), Eigen::Vector3d::Zero());
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const Candidate& c = pairs[k];
    if (c.distance > 0.0)
      out.active += c.multiplicity;
    const auto pb = static_cast<std::size_t>(c.point_body);
    const auto tb = static_cast<std::size_t>(c.triangle_body);
    const auto& triangle = m_surfaces[tb].triangles[static_cast<std::size_t>(c.triangle)];
    out.on_points[pb][static_cast<std::size_t>(c.point)] -= g[k].segment<3>(0);
    for (int v = 0; v < 3; ++v)
      out.on_points[tb][static_cast<std::size_t>(triangle[static_cast<std::size_t>(v)])] -= g[k].segment<3>(3 + 3 * v);
  }
  const std::vector<EdgeCandidate> edges = close_edge_pairs(x, m_parameters.dhat);
  std::vector<Vector12> ge(edges.size(), Vector12::Zero());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, edges.size(), GRAIN), [&](const auto& range) {
    for (std::size_t k = range.begin(); k != range.end(); ++k)
      if (edges[k].distance > 0.0)
        ge[k] = edge_terms(x, edges[k], 1).gradient;
  });
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const EdgeCandidate& c = edges[k];
    if (c.distance > 0.0)
      ++out.active_edges;
    const auto& ea = m_edges[static_cast<std::size_t>(c.body_a)][static_cast<std::size_t>(c.edge_a)];
    const auto& eb = m_edges[static_cast<std::size_t>(c.body_b)][static_cast<std::size_t>(c.edge_b)];
    const std::array<std::pair<std::size_t, std::size_t>, 4> ends{
        {{static_cast<std::size_t>(c.body_a), static_cast<std::size_t>(ea[0])},
         {static_cast<std::size_t>(c.body_a), static_cast<std::size_t>(ea[1])},
         {static_cast<std::size_t>(c.body_b), static_cast<std::size_t>(eb[0])},
         {static_cast<std::size_t>(c.body_b), static_cast<std::size_t>(eb[1])}}};
    for (std::size_t v = 0; v < 4; ++v)
      out.on_points[ends[v].first][ends[v].second] -= ge[k].segment<3>(static_cast<Eigen::Index>(3 * v));
  }
  for (std::size_t i = 0; i < m_surfaces.size(); ++i)
    for (const Eigen::Vector3d& f : out.on_points[i])
      out.totals[i] += f;
  return out;
}

void BodyContactEnergy::add_gradient(const Eigen::VectorXd& q, double weight, Eigen::VectorXd& g) const {
  FRAMESIM_CHECK(g.size() == m_total_dofs, "gradient of {} entries for a contact term of {}", g.size(), m_total_dofs);
  if (!q.allFinite()) {
    g.setConstant(std::numeric_limits<double>::quiet_NaN());
    return;
  }
  const Forces f = forces(q);
  for (std::size_t i = 0; i < m_surfaces.size(); ++i) {
    const kinematics::LinearMap& map = m_surfaces[i].points.map;
    auto body_g = g.segment(m_surfaces[i].dof_offset, map.dof_count());
    for (std::size_t p = 0; p < f.on_points[i].size(); ++p)
      if (!f.on_points[i][p].isZero(0.0))
        map.add_point_transpose_times(p, -weight * f.on_points[i][p], body_g);
  }
}

bool BodyContactEnergy::hessian_blocks(const Eigen::VectorXd& q, bool project) const {
  if (!q.allFinite()) {
    m_blocks.assign(m_pattern.value_count(), std::numeric_limits<double>::quiet_NaN());
    return true;
  }
  const Positions x = positions(q);
  const std::vector<Candidate> pairs = merged(close_pairs(x, m_parameters.dhat));
  const std::vector<EdgeCandidate> edges = close_edge_pairs(x, m_parameters.dhat);
  m_blocks.assign(m_pattern.value_count(), 0.0);
  if (pairs.empty() && edges.empty())
    return false;
  const double dhat = m_parameters.dhat;
  std::vector<Matrix12> K(pairs.size(), Matrix12::Zero());
  std::vector<Corners> corners(pairs.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pairs.size(), 16), [&](const auto& range) {
    for (std::size_t k = range.begin(); k != range.end(); ++k) {
      const Candidate& c = pairs[k];
      if (!(c.distance > 0.0))
        continue;
      const auto v = vertices(x, c);
      const PointTriangleDistance d = point_triangle_distance(*v[0], *v[1], *v[2], *v[3], true);
      const double weight =
          c.multiplicity * m_parameters.stiffness *
          m_surfaces[static_cast<std::size_t>(c.point_body)].points.areas[static_cast<std::size_t>(c.point)];
      const Matrix12 exact = weight * (barrier_second_derivative(d.value, dhat) * d.gradient * d.gradient.transpose() +
                                       barrier_first_derivative(d.value, dhat) * d.hessian);
      corners[k] = region_corners(d.region);
      K[k] = 0.5 * (exact + exact.transpose());
      if (!project)
        continue;
      if (corners[k].count == 2)
        project_psd_on_corners<2>(K[k], corners[k]);
      else if (corners[k].count == 3)
        project_psd_on_corners<3>(K[k], corners[k]);
      else
        project_psd_on_corners<4>(K[k], corners[k]);
    }
  });
  std::vector<Matrix12> KE(edges.size(), Matrix12::Zero());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, edges.size(), 16), [&](const auto& range) {
    for (std::size_t k = range.begin(); k != range.end(); ++k) {
      if (!(edges[k].distance > 0.0))
        continue;
      const Matrix12 exact = edge_terms(x, edges[k], 2).hessian;
      KE[k] = 0.5 * (exact + exact.transpose());
      if (project)
        project_psd_on_corners<4>(KE[k], Corners{{0, 1, 2, 3}, 4});
    }
  });
  // Serial: the point–point 3×3 blocks of every pair (between the corners its region involves) into K J rows, then
  // Jᵀ (K J) once per (point, frame).
  PointHessianAssembler& assembler = this->assembler();
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (K[k].isZero(0.0))
      continue;
    const Candidate& c = pairs[k];
    const auto& triangle =
        m_surfaces[static_cast<std::size_t>(c.triangle_body)].triangles[static_cast<std::size_t>(c.triangle)];
    const std::array<std::pair<int, std::size_t>, 4> points{{{c.point_body, static_cast<std::size_t>(c.point)},
                                                             {c.triangle_body, static_cast<std::size_t>(triangle[0])},
                                                             {c.triangle_body, static_cast<std::size_t>(triangle[1])},
                                                             {c.triangle_body, static_cast<std::size_t>(triangle[2])}}};
    const Corners& used = corners[k];
    for (int i = 0; i < used.count; ++i)
      for (int j = 0; j < used.count; ++j) {
        const auto a = static_cast<std::size_t>(used.index[static_cast<std::size_t>(i)]);
        const auto b = static_cast<std::size_t>(used.index[static_cast<std::size_t>(j)]);
        assembler.add(points[a].first, points[a].second, points[b].first, points[b].second,
                      K[k].block<3, 3>(static_cast<Eigen::Index>(3 * a), static_cast<Eigen::Index>(3 * b)));
      }
  }
  for (std::size_t k = 0; k < edges.size(); ++k) {
    if (KE[k].isZero(0.0))
      continue;
    const EdgeCandidate& c = edges[k];
    const auto& ea = m_edges[static_cast<std::size_t>(c.body_a)][static_cast<std::size_t>(c.edge_a)];
    const auto& eb = m_edges[static_cast<std::size_t>(c.body_b)][static_cast<std::size_t>(c.edge_b)];
    const std::array<std::pair<int, std::size_t>, 4> ends{{{c.body_a, static_cast<std::size_t>(ea[0])},
                                                           {c.body_a, static_cast<std::size_t>(ea[1])},
                                                           {c.body_b, static_cast<std::size_t>(eb[0])},
                                                           {c.body_b, static_cast<std::size_t>(eb[1])}}};
    for (std::size_t a = 0; a < 4; ++a)
      for (std::size_t b = 0; b < 4; ++b)
        assembler.add(ends[a].first, ends[a].second, ends[b].first, ends[b].second,
                      KE[k].block<3, 3>(static_cast<Eigen::Index>(3 * a), static_cast<Eigen::Index>(3 * b)));
  }
  assembler.add_to(m_pattern, m_blocks);
  return true;
}

PointHessianAssembler& BodyContactEnergy::assembler() const {
  std::vector<const kinematics::LinearMap*> maps;
  for (const ContactSurface& s : m_surfaces)
    maps.push_back(&s.points.map);
  if (m_assembler.maps() != maps)
    m_assembler = PointHessianAssembler(std::move(maps), m_frame_offsets);
  m_assembler.clear();
  return m_assembler;
}

Eigen::SparseMatrix<double> BodyContactEnergy::hessian_pattern() const {
  const std::vector<double> zeros(m_pattern.value_count(), 0.0);
  Eigen::SparseMatrix<double> H = m_pattern.assemble(zeros);
  H.makeCompressed();
  return H;
}

Eigen::SparseMatrix<double> BodyContactEnergy::assembled_hessian(const Eigen::VectorXd& q, bool project) const {
  hessian_blocks(q, project);
  Eigen::SparseMatrix<double> H = m_pattern.assemble(m_blocks);
  H.makeCompressed();
  return H;
}

Eigen::SparseMatrix<double> BodyContactEnergy::hessian(const Eigen::VectorXd& q) const {
  return assembled_hessian(q, true);
}

Eigen::SparseMatrix<double> BodyContactEnergy::unprojected_hessian(const Eigen::VectorXd& q) const {
  return assembled_hessian(q, false);
}

void BodyContactEnergy::add_hessian_values(const Eigen::VectorXd& q, solve::Tangent /*tangent*/, double weight,
                                           std::span<const std::int32_t> slots, std::span<double> values) const {
  FRAMESIM_CHECK(slots.size() == m_positions.size(), "{} slots for a contact pattern of {} entries", slots.size(),
                 m_positions.size());
  if (!hessian_blocks(q, true))
    return;
  for (std::size_t v = 0; v < m_blocks.size(); ++v) {
    const std::int32_t slot = slots[static_cast<std::size_t>(m_positions[v])];
    if (slot >= 0 && m_blocks[v] != 0.0)
      values[static_cast<std::size_t>(slot)] += weight * m_blocks[v];
  }
}

std::vector<BodyContactEnergy::ActivePair> BodyContactEnergy::active_pairs(const Eigen::VectorXd& q) const {
  const Positions x = positions(q);
  std::vector<ActivePair> out;
  for (const Candidate& c : close_pairs(x, m_parameters.dhat)) {
    if (!(c.distance > 0.0))
      continue;
    const auto v = vertices(x, c);
    ActivePair a;
    a.point_body = c.point_body;
    a.point = c.point;
    a.triangle_body = c.triangle_body;
    a.triangle = c.triangle;
    a.distance = c.distance;
    a.normal_force =
        -m_parameters.stiffness *
        m_surfaces[static_cast<std::size_t>(c.point_body)].points.areas[static_cast<std::size_t>(c.point)] *
        barrier_first_derivative(c.distance, m_parameters.dhat);
    const PointTriangleDistance d = point_triangle_distance(*v[0], *v[1], *v[2], *v[3], false);
    const Eigen::Vector3d g = d.gradient.head<3>(); // ∂d/∂x_p: the unit direction from the closest point
    if (g.norm() > 0.0)
      a.normal = g.normalized();
    // Barycentric coordinates of the closest point y = x_p − d n on the triangle (least squares in its plane).
    const Eigen::Vector3d y = *v[0] - c.distance * a.normal;
    Eigen::Matrix<double, 3, 2> E;
    E.col(0) = *v[2] - *v[1];
    E.col(1) = *v[3] - *v[1];
    const Eigen::Vector2d st = E.colPivHouseholderQr().solve(y - *v[1]);
    a.barycentric = Eigen::Vector3d(1.0 - st.x() - st.y(), st.x(), st.y()).cwiseMax(0.0);
    // Exactly zero on the vertices the region leaves out (an edge's third vertex, a vertex's other two), so terms
    // built on the pair skip them.
    const Corners used = region_corners(d.region);
    Eigen::Vector3d kept = Eigen::Vector3d::Zero();
    for (int i = 1; i < used.count; ++i) {
      const int vertex = used.index[static_cast<std::size_t>(i)] - 1;
      kept[vertex] = a.barycentric[vertex];
    }
    a.barycentric = kept.sum() > 0.0 ? Eigen::Vector3d(kept / kept.sum()) : kept;
    if (!(kept.sum() > 0.0))
      a.barycentric[used.index[1] - 1] = 1.0;
    out.push_back(a);
  }
  return out;
}

} // namespace framesim::contact

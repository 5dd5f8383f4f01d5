#include "framesim/contact/mesh_obstacle.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/geometry/mesh_topology.hpp"
#include "framesim/geometry/winding_number.hpp"

namespace framesim::contact {
namespace {

constexpr std::int64_t MAX_NODES = std::int64_t{1} << 27;
constexpr double MIN_PADDING_CELLS = 3.0;
constexpr double DEFAULT_PADDING_CELLS = 4.0;

using Corners = std::array<Eigen::Vector3d, 3>;

/// Closest point to p on the segment [a, b] (a point when a == b).
Eigen::Vector3d closest_on_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double length2 = ab.squaredNorm();
  if (!(length2 > 0.0))
    return a;
  return a + std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) * ab;
}

/// Squared distance from p to triangle (a, b, c) by Voronoi regions of the closest point (Ericson, "Real-Time
/// Collision Detection", 2005, §5.1.5). Degenerate (zero-area) triangles fall back to their three edges.
double point_triangle_distance2(const Eigen::Vector3d& p, const Corners& t) {
  const Eigen::Vector3d& a = t[0];
  const Eigen::Vector3d& b = t[1];
  const Eigen::Vector3d& c = t[2];
  const Eigen::Vector3d ab = b - a;
  const Eigen::Vector3d ac = c - a;
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0)
    return ap.squaredNorm();
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3)
    return bp.squaredNorm();
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0)
    return (p - (a + d1 / (d1 - d3) * ab)).squaredNorm();
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6)
    return cp.squaredNorm();
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0)
    return (p - (a + d2 / (d2 - d6) * ac)).squaredNorm();
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0)
    return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).squaredNorm();
  const double sum = va + vb + vc;
  if (!(sum > 0.0))
    return std::min({(p - closest_on_segment(p, a, b)).squaredNorm(), (p - closest_on_segment(p, b, c)).squaredNorm(),
                     (p - closest_on_segment(p, c, a)).squaredNorm()});
  return (p - (a + (vb / sum) * ab + (vc / sum) * ac)).squaredNorm();
}

/// Bounding-volume hierarchy over triangles for nearest-triangle queries (branch and bound on box distances).
class TriangleTree {
public:
  explicit TriangleTree(const geometry::TriangleMesh& mesh) {
    m_corners.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles)
      m_corners.push_back({mesh.vertices[static_cast<std::size_t>(t[0])], mesh.vertices[static_cast<std::size_t>(t[1])],
                           mesh.vertices[static_cast<std::size_t>(t[2])]});
    std::vector<Eigen::Vector3d> centroids;
    centroids.reserve(m_corners.size());
    for (const Corners& c : m_corners)
      centroids.push_back((c[0] + c[1] + c[2]) / 3.0);
    m_nodes.reserve(2 * m_corners.size() / LEAF_SIZE + 2);
    build(0, static_cast<std::int32_t>(m_corners.size()), centroids);
  }

  /// Lowers `best2` (squared metres) to the squared distance from p to the nearest triangle if that is smaller and
  /// sets `best` to its index; a good initial (best2, best) from a nearby query prunes most of the tree.
  void nearest(const Eigen::Vector3d& p, double& best2, std::int32_t& best) const {
    // Entries carry their box's squared distance, computed once when the parent pushed them.
    std::array<std::pair<std::int32_t, double>, 64> stack{};
    std::size_t top = 0;
    stack[top++] = {0, m_nodes[0].box.squaredExteriorDistance(p)};
    while (top > 0) {
      const auto [id, box_distance2] = stack[--top];
      if (box_distance2 >= best2)
        continue;
      const Node& node = m_nodes[static_cast<std::size_t>(id)];
      if (node.left < 0) {
        for (std::int32_t t = node.begin; t < node.end; ++t) {
          const double d2 = point_triangle_distance2(p, m_corners[static_cast<std::size_t>(t)]);
          if (d2 < best2) {
            best2 = d2;
            best = t;
          }
        }
        continue;
      }
      const double dl = m_nodes[static_cast<std::size_t>(node.left)].box.squaredExteriorDistance(p);
      const double dr = m_nodes[static_cast<std::size_t>(node.right)].box.squaredExteriorDistance(p);
      // Push the farther child first so that the nearer one is searched first and tightens best2.
      if (dl <= dr) {
        if (dr < best2)
          stack[top++] = {node.right, dr};
        if (dl < best2)
          stack[top++] = {node.left, dl};
      } else {
        if (dl < best2)
          stack[top++] = {node.left, dl};
        if (dr < best2)
          stack[top++] = {node.right, dr};
      }
    }
  }

  [[nodiscard]] double distance2(const Eigen::Vector3d& p, std::int32_t t) const {
    return point_triangle_distance2(p, m_corners[static_cast<std::size_t>(t)]);
  }

private:
  static constexpr std::int32_t LEAF_SIZE = 8;

  struct Node {
    Eigen::AlignedBox3d box;
    std::int32_t begin = 0;
    std::int32_t end = 0;
    std::int32_t left = -1; ///< children, -1 for a leaf
    std::int32_t right = -1;
  };

  /// Median split along the longest axis of the centroids' box; the depth stays below log2(#triangles) + 1, far
  /// under the query stack's 64 entries.
  std::int32_t build(std::int32_t begin, std::int32_t end, std::vector<Eigen::Vector3d>& centroids) {
    const auto id = static_cast<std::int32_t>(m_nodes.size());
    m_nodes.emplace_back();
    Eigen::AlignedBox3d box;
    Eigen::AlignedBox3d centre_box;
    for (std::int32_t t = begin; t < end; ++t) {
      const auto ut = static_cast<std::size_t>(t);
      for (const Eigen::Vector3d& v : m_corners[ut])
        box.extend(v);
      centre_box.extend(centroids[ut]);
    }
    m_nodes[static_cast<std::size_t>(id)].box = box;
    m_nodes[static_cast<std::size_t>(id)].begin = begin;
    m_nodes[static_cast<std::size_t>(id)].end = end;
    if (end - begin <= LEAF_SIZE)
      return id;
    Eigen::Index axis = 0;
    centre_box.sizes().maxCoeff(&axis);
    const std::int32_t middle = begin + (end - begin) / 2;
    std::vector<std::int32_t> order(static_cast<std::size_t>(end - begin));
    std::iota(order.begin(), order.end(), begin);
    std::nth_element(order.begin(), order.begin() + (middle - begin), order.end(), [&](std::int32_t l, std::int32_t r) {
      return centroids[static_cast<std::size_t>(l)][axis] < centroids[static_cast<std::size_t>(r)][axis];
    });
    std::vector<Corners> corners(order.size());
    std::vector<Eigen::Vector3d> centres(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      corners[k] = m_corners[static_cast<std::size_t>(order[k])];
      centres[k] = centroids[static_cast<std::size_t>(order[k])];
    }
    std::copy(corners.begin(), corners.end(), m_corners.begin() + begin);
    std::copy(centres.begin(), centres.end(), centroids.begin() + begin);
    const std::int32_t left = build(begin, middle, centroids);
    const std::int32_t right = build(middle, end, centroids);
    m_nodes[static_cast<std::size_t>(id)].left = left;
    m_nodes[static_cast<std::size_t>(id)].right = right;
    return id;
  }

  std::vector<Corners> m_corners = {}; ///< in tree order
  std::vector<Node> m_nodes = {};
};

/// Catmull–Rom weights of the four stencil nodes i − 1 … i + 2 of one axis and their first and second derivatives
/// with respect to the grid coordinate, with the linear extrapolation of the missing node folded in on the first and
/// last cell: the interpolant is sum_a w[a] v[start + a].
struct AxisStencil {
  std::int32_t start = 0;
  std::array<double, 4> w = {};
  std::array<double, 4> dw = {};
  std::array<double, 4> ddw = {};
};

/// `u` is the grid coordinate (position / cell, in [0, n − 1]) along an axis with `n` >= 4 nodes.
AxisStencil axis_stencil(double u, std::int32_t n) {
  const std::int32_t i = std::clamp(static_cast<std::int32_t>(std::floor(u)), std::int32_t{0}, n - 2);
  const double t = std::clamp(u - i, 0.0, 1.0);
  const double t2 = t * t;
  const double t3 = t2 * t;
  AxisStencil s;
  s.start = i - 1;
  s.w = {0.5 * (-t3 + 2.0 * t2 - t), 0.5 * (3.0 * t3 - 5.0 * t2 + 2.0), 0.5 * (-3.0 * t3 + 4.0 * t2 + t),
         0.5 * (t3 - t2)};
  s.dw = {0.5 * (-3.0 * t2 + 4.0 * t - 1.0), 0.5 * (9.0 * t2 - 10.0 * t), 0.5 * (-9.0 * t2 + 8.0 * t + 1.0),
          0.5 * (3.0 * t2 - 2.0 * t)};
  s.ddw = {0.5 * (-6.0 * t + 4.0), 0.5 * (18.0 * t - 10.0), 0.5 * (-18.0 * t + 8.0), 0.5 * (6.0 * t - 2.0)};
  // Ghost node v[−1] = 2 v[0] − v[1] (and v[n] = 2 v[n − 1] − v[n − 2]): the first stencil weight moves onto the
  // next two nodes (the last onto the previous two), keeping the interpolant C¹ and exact at the nodes.
  const auto fold_low = [](std::array<double, 4>& a) { a = {a[1] + 2.0 * a[0], a[2] - a[0], a[3], 0.0}; };
  const auto fold_high = [](std::array<double, 4>& a) { a = {0.0, a[0], a[1] - a[3], a[2] + 2.0 * a[3]}; };
  if (i == 0) {
    s.start = 0;
    fold_low(s.w);
    fold_low(s.dw);
    fold_low(s.ddw);
  } else if (i == n - 2) {
    s.start = n - 4;
    fold_high(s.w);
    fold_high(s.dw);
    fold_high(s.ddw);
  }
  return s;
}

std::string vector_text(const Eigen::Vector3d& v) {
  return fmt::format("({}, {}, {})", v.x(), v.y(), v.z());
}

void validate_mesh(const geometry::TriangleMesh& mesh) {
  if (mesh.triangles.empty())
    throw InputError(fmt::format("mesh obstacle: the mesh has {} triangles and {} vertices; it needs at least one "
                                 "triangle (a closed surface)",
                                 mesh.triangle_count(), mesh.vertex_count()));
  const auto n = static_cast<std::int64_t>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::int32_t v : mesh.triangles[t])
      if (v < 0 || v >= n)
        throw InputError(
            fmt::format("mesh obstacle: triangle {} has vertex index {}; allowed are 0 to {}", t, v, n - 1));
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    if (!mesh.vertices[v].allFinite())
      throw InputError(
          fmt::format("mesh obstacle: vertex {} is {}; coordinates must be finite", v, vector_text(mesh.vertices[v])));
}

} // namespace

MeshObstacle::MeshObstacle(const geometry::TriangleMesh& mesh, double cell, double padding)
    : m_mesh(mesh), m_cell(cell) {
  validate_mesh(mesh);
  if (!std::isfinite(cell) || !(cell > 0.0))
    throw InputError(fmt::format("mesh obstacle: cell size {} must be > 0 (and finite)", cell));
  if (std::isnan(padding) || std::isinf(padding))
    throw InputError(fmt::format("mesh obstacle: padding {} must be finite", padding));
  if (padding < 0.0)
    padding = DEFAULT_PADDING_CELLS * cell;
  else if (padding < MIN_PADDING_CELLS * cell * (1.0 - 1e-9)) // round-off slack: 0.3 for cell 0.1 is 3 cells
    throw InputError(fmt::format("mesh obstacle: padding {} must be >= 3 cells ({} m for cell {}) so that the "
                                 "interpolation near the surface stays inside the grid",
                                 padding, MIN_PADDING_CELLS * cell, cell));

  // Node counts from the padded bounds, checked in floating point before anything is allocated or converted.
  const Eigen::AlignedBox3d bounds = mesh.bounds();
  const Eigen::Vector3d span = bounds.sizes() + Eigen::Vector3d::Constant(2.0 * padding);
  // The 1e-9 keeps round-off in span / cell (18.000000000000004 for 1.8 / 0.1) from adding a layer of nodes.
  const Eigen::Vector3d counts = (span / cell - Eigen::Vector3d::Constant(1e-9)).array().ceil() + 1.0;
  const double total = counts.prod();
  if (!(total <= static_cast<double>(MAX_NODES)))
    throw InputError(fmt::format("mesh obstacle: a grid of {} x {} x {} = {} nodes (cell {} m, padding {} m over "
                                 "mesh bounds {} m) exceeds the limit of 2^27 = {} nodes; use a larger cell",
                                 counts.x(), counts.y(), counts.z(), total, cell, padding, vector_text(bounds.sizes()),
                                 MAX_NODES));
  m_counts = counts.cast<int>();
  m_origin = bounds.center() - 0.5 * cell * (counts - Eigen::Vector3d::Ones());

  const TriangleTree tree(mesh);
  const geometry::WindingNumberTree winding(mesh);
  // On a closed mesh the winding number is constant off the surface, so the sign carries along a grid row between
  // two nodes when the segment joining them cannot meet the surface: when one node's nearest triangle is farther
  // than the segment's length (its empty ball contains the segment). Only the nodes next to the surface and the
  // first of each row then need a winding number, about a tenth of them. The winding number of an open mesh
  // (w ≈ ½ across a hole) or of one whose neighbouring triangles disagree on orientation varies in free space, so
  // there every node gets its own.
  const double weld_tolerance = 1e-9 * bounds.diagonal().norm();
  const bool closed = geometry::analyse_topology(geometry::weld_vertices(mesh, weld_tolerance)).oriented();
  const double carry_distance = (1.0 + 1e-6) * cell;
  const auto nx = static_cast<std::size_t>(m_counts.x());
  const auto ny = static_cast<std::size_t>(m_counts.y());
  const auto nz = static_cast<std::size_t>(m_counts.z());
  m_values.assign(nx * ny * nz, 0.0);
  // One task per run of x-rows; along a row the previous node's nearest triangle bounds the next query, which then
  // visits only a few leaves.
  tbb::parallel_for(tbb::blocked_range2d<std::size_t>(0, nz, 1, 0, ny, 4), [&](const auto& range) {
    for (std::size_t k = range.rows().begin(); k < range.rows().end(); ++k)
      for (std::size_t j = range.cols().begin(); j < range.cols().end(); ++j) {
        std::int32_t best = 0;
        double previous_distance = 0.0;
        bool previous_inside = false;
        for (std::size_t i = 0; i < nx; ++i) {
          const Eigen::Vector3d p =
              m_origin + cell * Eigen::Vector3d(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
          double best2 = tree.distance2(p, best);
          tree.nearest(p, best2, best);
          const double d = std::sqrt(best2);
          const bool carry = closed && i > 0 && std::max(d, previous_distance) > carry_distance;
          const bool inside = carry ? previous_inside : winding(p) >= 0.5;
          m_values[i + nx * (j + ny * k)] = inside ? -d : d;
          previous_distance = d;
          previous_inside = inside;
        }
      }
  });
}

double MeshObstacle::node_value(const Eigen::Vector3i& index) const {
  FRAMESIM_CHECK((index.array() >= 0).all() && (index.array() < m_counts.array()).all(),
                 "node ({}, {}, {}) outside the grid of {} x {} x {} nodes", index.x(), index.y(), index.z(),
                 m_counts.x(), m_counts.y(), m_counts.z());
  const auto nx = static_cast<std::size_t>(m_counts.x());
  const auto ny = static_cast<std::size_t>(m_counts.y());
  return m_values[static_cast<std::size_t>(index.x()) +
                  nx * (static_cast<std::size_t>(index.y()) + ny * static_cast<std::size_t>(index.z()))];
}

SignedDistance MeshObstacle::interpolate(const Eigen::Vector3d& y) const {
  const Eigen::Vector3d u = (y - m_origin) / m_cell;
  const AxisStencil sx = axis_stencil(u.x(), m_counts.x());
  const AxisStencil sy = axis_stencil(u.y(), m_counts.y());
  const AxisStencil sz = axis_stencil(u.z(), m_counts.z());
  const auto nx = static_cast<std::size_t>(m_counts.x());
  const auto ny = static_cast<std::size_t>(m_counts.y());
  // Accumulate in grid coordinates, then scale by 1/cell per derivative.
  double value = 0.0;
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  double hxx = 0.0, hyy = 0.0, hzz = 0.0, hxy = 0.0, hxz = 0.0, hyz = 0.0;
  for (std::size_t c = 0; c < 4; ++c) {
    const auto k = static_cast<std::size_t>(sz.start) + c;
    for (std::size_t b = 0; b < 4; ++b) {
      const auto j = static_cast<std::size_t>(sy.start) + b;
      const double* row = m_values.data() + static_cast<std::size_t>(sx.start) + nx * (j + ny * k);
      // Contract the x axis first: the row's value and x derivatives.
      double v = 0.0, vx = 0.0, vxx = 0.0;
      for (std::size_t a = 0; a < 4; ++a) {
        v += sx.w[a] * row[a];
        vx += sx.dw[a] * row[a];
        vxx += sx.ddw[a] * row[a];
      }
      const double wy = sy.w[b], dwy = sy.dw[b], ddwy = sy.ddw[b];
      const double wz = sz.w[c], dwz = sz.dw[c], ddwz = sz.ddw[c];
      value += v * wy * wz;
      g.x() += vx * wy * wz;
      g.y() += v * dwy * wz;
      g.z() += v * wy * dwz;
      hxx += vxx * wy * wz;
      hyy += v * ddwy * wz;
      hzz += v * wy * ddwz;
      hxy += vx * dwy * wz;
      hxz += vx * wy * dwz;
      hyz += v * dwy * dwz;
    }
  }
  SignedDistance sd;
  sd.value = value;
  sd.gradient = g / m_cell;
  sd.hessian << hxx, hxy, hxz, hxy, hyy, hyz, hxz, hyz, hzz;
  sd.hessian /= m_cell * m_cell;
  return sd;
}

SignedDistance MeshObstacle::rest_distance(const Eigen::Vector3d& x) const {
  const Eigen::Vector3d lo = m_origin;
  const Eigen::Vector3d hi = m_origin + m_cell * (m_counts - Eigen::Vector3i::Ones()).cast<double>();
  const Eigen::Vector3d clamped = x.cwiseMax(lo).cwiseMin(hi);
  if (clamped == x)
    return interpolate(x);
  // Outside: value(x) = |x − x_B| + s(x_B). Along the axes where x is outside the box x_B does not move, along the
  // others it moves with x, so the derivatives are those of |x − x_B| over the outside axes plus those of the
  // interpolant over the inside axes.
  SignedDistance sd = interpolate(clamped);
  const Eigen::Vector3d r = x - clamped;
  const double d = r.norm();
  const Eigen::Vector3d n = r / d;
  Eigen::Vector3d inside = Eigen::Vector3d::Zero();
  for (int a = 0; a < 3; ++a)
    inside[a] = r[a] == 0.0 ? 1.0 : 0.0;
  const Eigen::Matrix3d p_in = inside.asDiagonal();
  const Eigen::Matrix3d p_out = Eigen::Matrix3d::Identity() - p_in;
  sd.value += d;
  sd.gradient = n + p_in * sd.gradient;
  sd.hessian = (p_out - n * n.transpose()) / d + p_in * sd.hessian * p_in;
  return sd;
}

geometry::TriangleMesh MeshObstacle::rest_surface(double /*extent*/) const {
  return m_mesh;
}

} // namespace framesim::contact

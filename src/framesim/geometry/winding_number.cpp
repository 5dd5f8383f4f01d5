#include "framesim/geometry/winding_number.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"

namespace framesim::geometry {
namespace {

constexpr double INV_FOUR_PI = 0.25 * std::numbers::inv_pi;
constexpr std::int32_t LEAF_SIZE = 8;

void check_indices(const TriangleMesh& mesh) {
  const auto n = static_cast<std::int64_t>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::int32_t v : mesh.triangles[t])
      FRAMESIM_CHECK(v >= 0 && v < n, "triangle {} has vertex index {} (mesh has {} vertices)", t, v, n);
}

std::array<Eigen::Vector3d, 3> corners(const TriangleMesh& mesh, const std::array<std::int32_t, 3>& t) {
  return {mesh.vertices[static_cast<std::size_t>(t[0])], mesh.vertices[static_cast<std::size_t>(t[1])],
          mesh.vertices[static_cast<std::size_t>(t[2])]};
}

} // namespace

double solid_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   const Eigen::Vector3d& p) {
  const Eigen::Vector3d x = a - p;
  const Eigen::Vector3d y = b - p;
  const Eigen::Vector3d z = c - p;
  const double lx = x.norm();
  const double ly = y.norm();
  const double lz = z.norm();
  const double numerator = x.dot(y.cross(z));
  const double denominator = lx * ly * lz + x.dot(y) * lz + y.dot(z) * lx + z.dot(x) * ly;
  return 2.0 * std::atan2(numerator, denominator);
}

double winding_number(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  check_indices(mesh);
  double sum = 0.0;
  for (const auto& t : mesh.triangles) {
    const auto v = corners(mesh, t);
    sum += solid_angle(v[0], v[1], v[2], p);
  }
  return sum * INV_FOUR_PI;
}

WindingNumberTree::WindingNumberTree(const TriangleMesh& mesh, double accuracy) : m_accuracy(accuracy) {
  check_indices(mesh);
  FRAMESIM_CHECK(accuracy > 1.0, "winding number tree accuracy {} must be > 1", accuracy);
  FRAMESIM_CHECK(mesh.triangles.size() < static_cast<std::size_t>(INT32_MAX), "too many triangles: {}",
                 mesh.triangles.size());
  m_corners.reserve(mesh.triangles.size());
  std::vector<Eigen::Vector3d> centroids;
  centroids.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    m_corners.push_back(corners(mesh, t));
    centroids.push_back((m_corners.back()[0] + m_corners.back()[1] + m_corners.back()[2]) / 3.0);
  }
  if (!m_corners.empty()) {
    m_nodes.reserve(2 * m_corners.size() / LEAF_SIZE + 2);
    build(0, static_cast<std::int32_t>(m_corners.size()), centroids);
  }
}

std::int32_t WindingNumberTree::build(std::int32_t begin, std::int32_t end, std::vector<Eigen::Vector3d>& centroids) {
  const auto id = static_cast<std::int32_t>(m_nodes.size());
  m_nodes.push_back(Node{});
  Node node;
  node.begin = begin;
  node.end = end;
  double area = 0.0;
  Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
  Eigen::AlignedBox3d box;
  for (std::int32_t t = begin; t < end; ++t) {
    const auto& v = m_corners[static_cast<std::size_t>(t)];
    const Eigen::Vector3d n = 0.5 * (v[1] - v[0]).cross(v[2] - v[0]);
    const double a = n.norm();
    node.normal += n;
    area += a;
    weighted += a * centroids[static_cast<std::size_t>(t)];
    box.extend(centroids[static_cast<std::size_t>(t)]);
  }
  node.centre = area > 0.0 ? Eigen::Vector3d(weighted / area) : box.center();
  for (std::int32_t t = begin; t < end; ++t) {
    const auto& v = m_corners[static_cast<std::size_t>(t)];
    for (const Eigen::Vector3d& x : v)
      node.radius = std::max(node.radius, (x - node.centre).norm());
    const Eigen::Vector3d n = 0.5 * (v[1] - v[0]).cross(v[2] - v[0]);
    node.moment += (centroids[static_cast<std::size_t>(t)] - node.centre) * n.transpose();
  }
  if (end - begin > LEAF_SIZE) {
    // Median split of the centroids along the box's longest axis.
    int axis = 0;
    box.sizes().maxCoeff(&axis);
    const std::int32_t mid = begin + (end - begin) / 2;
    std::vector<std::int32_t> order(static_cast<std::size_t>(end - begin));
    std::iota(order.begin(), order.end(), begin);
    std::nth_element(order.begin(), order.begin() + (mid - begin), order.end(), [&](std::int32_t x, std::int32_t y) {
      return centroids[static_cast<std::size_t>(x)][axis] < centroids[static_cast<std::size_t>(y)][axis];
    });
    std::vector<std::array<Eigen::Vector3d, 3>> c(order.size());
    std::vector<Eigen::Vector3d> m(order.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
      c[i] = m_corners[static_cast<std::size_t>(order[i])];
      m[i] = centroids[static_cast<std::size_t>(order[i])];
    }
    std::copy(c.begin(), c.end(), m_corners.begin() + begin);
    std::copy(m.begin(), m.end(), centroids.begin() + begin);
    node.left = build(begin, mid, centroids);
    node.right = build(mid, end, centroids);
  }
  m_nodes[static_cast<std::size_t>(id)] = node;
  return id;
}

double WindingNumberTree::operator()(const Eigen::Vector3d& p) const {
  if (m_nodes.empty())
    return 0.0;
  double sum = 0.0; // Σ solid angles
  std::array<std::int32_t, 128> stack = {};
  std::size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = m_nodes[static_cast<std::size_t>(stack[--top])];
    const Eigen::Vector3d d = node.centre - p;
    const double distance = d.norm();
    if (distance > m_accuracy * node.radius) {
      const double inv3 = 1.0 / (distance * distance * distance);
      sum += (d.dot(node.normal) + node.moment.trace()) * inv3 -
             3.0 * d.dot(node.moment * d) * inv3 / (distance * distance);
    } else if (node.left < 0) {
      for (std::int32_t t = node.begin; t < node.end; ++t) {
        const auto& v = m_corners[static_cast<std::size_t>(t)];
        sum += solid_angle(v[0], v[1], v[2], p);
      }
    } else {
      // A balanced median-split tree over < 2^31 triangles is at most ~32 levels deep: 2 entries per level fit.
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  return sum * INV_FOUR_PI;
}

std::vector<double> WindingNumberTree::evaluate(std::span<const Eigen::Vector3d> points) const {
  std::vector<double> w(points.size(), 0.0);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, points.size(), 64), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i)
      w[i] = (*this)(points[i]);
  });
  return w;
}

} // namespace framesim::geometry

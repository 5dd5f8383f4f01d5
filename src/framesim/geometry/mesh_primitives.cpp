#include "framesim/geometry/mesh_primitives.hpp"

#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "framesim/core/error.hpp"
#include "framesim/geometry/mesh_topology.hpp"

namespace framesim::geometry {

namespace {

/// Reverses every triangle when the mesh encloses a negative volume, so that normals point out.
void orient_outward(TriangleMesh& m) {
  if (signed_volume(m) < 0.0)
    for (auto& t : m.triangles)
      std::swap(t[1], t[2]);
}

} // namespace

TriangleMesh icosphere(double radius, int levels, const Eigen::Vector3d& centre) {
  FRAMESIM_CHECK(radius > 0.0 && levels >= 0 && levels <= 10, "icosphere needs radius > 0 and 0 <= levels <= 10");
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  TriangleMesh m;
  m.vertices = {{-1, g, 0},  {1, g, 0},  {-1, -g, 0}, {1, -g, 0}, {0, -1, g},  {0, 1, g},
                {0, -1, -g}, {0, 1, -g}, {g, 0, -1},  {g, 0, 1},  {-g, 0, -1}, {-g, 0, 1}};
  for (auto& v : m.vertices)
    v.normalize();
  m.triangles = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> mid;
    const auto midpoint = [&](std::int32_t a, std::int32_t b) {
      const auto key = std::minmax(a, b);
      if (const auto it = mid.find(key); it != mid.end())
        return it->second;
      const auto id = static_cast<std::int32_t>(m.vertices.size());
      m.vertices.push_back(
          (m.vertices[static_cast<std::size_t>(a)] + m.vertices[static_cast<std::size_t>(b)]).normalized());
      mid.emplace(key, id);
      return id;
    };
    std::vector<std::array<std::int32_t, 3>> next;
    next.reserve(4 * m.triangles.size());
    for (const auto& t : m.triangles) {
      const std::int32_t ab = midpoint(t[0], t[1]);
      const std::int32_t bc = midpoint(t[1], t[2]);
      const std::int32_t ca = midpoint(t[2], t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({t[1], bc, ab});
      next.push_back({t[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    m.triangles = std::move(next);
  }
  for (auto& v : m.vertices)
    v = centre + radius * v;
  orient_outward(m);
  return m;
}

TriangleMesh torus(double major, double minor, int nu, int nv, const Eigen::Vector3d& centre) {
  FRAMESIM_CHECK(minor > 0.0 && minor < major && nu >= 3 && nv >= 3,
                 "torus needs 0 < minor < major and at least 3 segments each way");
  TriangleMesh m;
  m.vertices.reserve(static_cast<std::size_t>(nu) * static_cast<std::size_t>(nv));
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2.0 * std::numbers::pi * i / nu;
      const double v = 2.0 * std::numbers::pi * j / nv;
      m.vertices.push_back(centre + Eigen::Vector3d((major + minor * std::cos(v)) * std::cos(u),
                                                    (major + minor * std::cos(v)) * std::sin(u), minor * std::sin(v)));
    }
  const auto id = [&](int i, int j) { return static_cast<std::int32_t>(((i + nu) % nu) * nv + (j + nv) % nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.triangles.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      m.triangles.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  orient_outward(m);
  return m;
}

TriangleMesh box_surface(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int n) {
  FRAMESIM_CHECK((hi.array() > lo.array()).all() && n >= 1, "box_surface needs lo < hi and n >= 1");
  TriangleMesh mesh;
  mesh.vertices.reserve(6 * static_cast<std::size_t>(n + 1) * static_cast<std::size_t>(n + 1));
  mesh.triangles.reserve(12 * static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  for (int axis = 0; axis < 3; ++axis)
    for (const int side : {0, 1}) {
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      const auto base = static_cast<std::int32_t>(mesh.vertices.size());
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          Eigen::Vector3d p;
          p[axis] = side ? hi[axis] : lo[axis];
          p[u] = lo[u] + (hi[u] - lo[u]) * i / n;
          p[w] = lo[w] + (hi[w] - lo[w]) * j / n;
          mesh.vertices.push_back(p);
        }
      // (u, w, axis) is right-handed, so (a, b, d) faces +axis: keep it on the high side, reverse it on the low.
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          const std::int32_t a = base + j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
          if (side) {
            mesh.triangles.push_back({a, b, d});
            mesh.triangles.push_back({a, d, c});
          } else {
            mesh.triangles.push_back({a, d, b});
            mesh.triangles.push_back({a, c, d});
          }
        }
    }
  return mesh;
}

} // namespace framesim::geometry

#pragma once
/// Triangle meshes generated in code for the mesh tests: icosphere, torus, cube and its broken variants.
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <utility>

#include "framesim/image/mesh_topology.hpp"
#include "framesim/image/triangle_mesh.hpp"

namespace framesim::image::testing {

/// Icosahedron subdivided `levels` times and projected on the sphere (20·4^levels triangles, outward).
inline TriangleMesh icosphere(double radius, int levels, const Eigen::Vector3d& centre = Eigen::Vector3d::Zero()) {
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
      const auto it = mid.find(key);
      if (it != mid.end())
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
  if (signed_volume(m) < 0.0)
    for (auto& t : m.triangles)
      std::swap(t[1], t[2]);
  return m;
}

/// Torus around the z axis: major radius R, minor radius r, nu × nv quads split in two (outward).
inline TriangleMesh torus(double major, double minor, int nu, int nv,
                          const Eigen::Vector3d& centre = Eigen::Vector3d::Zero()) {
  TriangleMesh m;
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
  if (signed_volume(m) < 0.0)
    for (auto& t : m.triangles)
      std::swap(t[1], t[2]);
  return m;
}

/// Axis-aligned box [lo, hi] with 8 shared vertices and 12 outward triangles; face f (−x, +x, −y, +y, −z, +z) is
/// triangles 2f and 2f + 1.
inline TriangleMesh cube(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  TriangleMesh m;
  for (int k = 0; k < 8; ++k)
    m.vertices.emplace_back((k & 1) != 0 ? hi.x() : lo.x(), (k & 2) != 0 ? hi.y() : lo.y(),
                            (k & 4) != 0 ? hi.z() : lo.z());
  const std::array<std::array<std::int32_t, 4>, 6> faces = {{
      {0, 4, 6, 2}, // −x
      {1, 3, 7, 5}, // +x
      {0, 1, 5, 4}, // −y
      {2, 6, 7, 3}, // +y
      {0, 2, 3, 1}, // −z
      {4, 5, 7, 6}, // +z
  }};
  for (const auto& f : faces) {
    m.triangles.push_back({f[0], f[1], f[2]});
    m.triangles.push_back({f[0], f[2], f[3]});
  }
  return m;
}

/// The cube with every triangle's corners copied (36 vertices, as a naive STL stores it).
inline TriangleMesh triangle_soup(const TriangleMesh& mesh) {
  TriangleMesh m;
  for (const auto& t : mesh.triangles) {
    const auto base = static_cast<std::int32_t>(m.vertices.size());
    for (std::int32_t v : t)
      m.vertices.push_back(mesh.vertices[static_cast<std::size_t>(v)]);
    m.triangles.push_back({base, base + 1, base + 2});
  }
  return m;
}

/// The union of two meshes' vertex and triangle lists (no intersection resolved).
inline TriangleMesh concatenate(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh m = a;
  const auto base = static_cast<std::int32_t>(a.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (const auto& t : b.triangles)
    m.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
  return m;
}

} // namespace framesim::image::testing

#pragma once
/// Triangle meshes for the mesh tests: the library's icosphere and torus, a cube with a known face order and its
/// broken variants.
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

#include "framesim/geometry/mesh_primitives.hpp"
#include "framesim/geometry/mesh_topology.hpp"
#include "framesim/geometry/triangle_mesh.hpp"

namespace framesim::geometry::testing {

using geometry::icosphere; // library primitives (image/mesh_primitives.hpp), named here for the tests
using geometry::torus;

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

} // namespace framesim::geometry::testing

#include "framesim/geometry/mesh_topology.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <unordered_map>
#include <utility>

#include "framesim/core/error.hpp"

namespace framesim::geometry {
namespace {

void check_indices(const TriangleMesh& mesh) {
  const auto n = static_cast<std::int64_t>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (std::int32_t v : mesh.triangles[t])
      FRAMESIM_CHECK(v >= 0 && v < n, "triangle {} has vertex index {} (mesh has {} vertices)", t, v, n);
}

const Eigen::Vector3d& vertex(const TriangleMesh& mesh, std::int32_t i) {
  return mesh.vertices[static_cast<std::size_t>(i)];
}

bool repeats_index(const std::array<std::int32_t, 3>& t) {
  return t[0] == t[1] || t[1] == t[2] || t[2] == t[0];
}

/// Hash of an integer grid cell (three 64-bit cell coordinates packed by multiplication with large primes).
struct CellHash {
  std::size_t operator()(const std::array<std::int64_t, 3>& c) const {
    const auto h = static_cast<std::uint64_t>(c[0]) * 73856093ULL ^ static_cast<std::uint64_t>(c[1]) * 19349663ULL ^
                   static_cast<std::uint64_t>(c[2]) * 83492791ULL;
    return static_cast<std::size_t>(h);
  }
};

} // namespace

MeshTopology analyse_topology(const TriangleMesh& mesh) {
  check_indices(mesh);
  MeshTopology topology;
  // Directed half-edges (from, to), sorted by their undirected key: each run of equal keys is one edge.
  struct HalfEdge {
    std::int32_t lo = 0;
    std::int32_t hi = 0;
    bool forward = true; // traversed lo -> hi
  };
  std::vector<HalfEdge> half_edges;
  half_edges.reserve(3 * mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d& a = vertex(mesh, t[0]);
    const Eigen::Vector3d& b = vertex(mesh, t[1]);
    const Eigen::Vector3d& c = vertex(mesh, t[2]);
    if (repeats_index(t)) {
      ++topology.degenerate_triangles;
      continue;
    }
    const double longest = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    if ((b - a).cross(c - a).norm() <= 1e-12 * longest)
      ++topology.degenerate_triangles;
    for (int k = 0; k < 3; ++k) {
      const std::int32_t from = t[static_cast<std::size_t>(k)];
      const std::int32_t to = t[static_cast<std::size_t>((k + 1) % 3)];
      half_edges.push_back({std::min(from, to), std::max(from, to), from < to});
    }
  }
  std::sort(half_edges.begin(), half_edges.end(),
            [](const HalfEdge& x, const HalfEdge& y) { return x.lo != y.lo ? x.lo < y.lo : x.hi < y.hi; });
  for (std::size_t i = 0; i < half_edges.size();) {
    std::size_t j = i + 1;
    while (j < half_edges.size() && half_edges[j].lo == half_edges[i].lo && half_edges[j].hi == half_edges[i].hi)
      ++j;
    const std::size_t uses = j - i;
    if (uses == 1)
      ++topology.boundary_edges;
    else if (uses > 2)
      ++topology.non_manifold_edges;
    else if (half_edges[i].forward == half_edges[i + 1].forward)
      ++topology.misoriented_edges;
    i = j;
  }
  return topology;
}

TriangleMesh weld_vertices(const TriangleMesh& mesh, double tolerance) {
  FRAMESIM_CHECK(std::isfinite(tolerance) && tolerance >= 0.0, "weld tolerance {} must be finite and >= 0", tolerance);
  check_indices(mesh);
  TriangleMesh out;
  std::vector<std::int32_t> remap(mesh.vertices.size(), -1);
  if (tolerance == 0.0) {
    // Exact duplicates: hash the bit patterns (so +0 and -0 differ, which is harmless).
    struct BitsHash {
      std::size_t operator()(const std::array<std::uint64_t, 3>& b) const {
        return static_cast<std::size_t>(b[0] * 0x9E3779B97F4A7C15ULL ^ (b[1] + 0x7F4A7C15ULL) * 0xBF58476D1CE4E5B9ULL ^
                                        b[2] * 0x94D049BB133111EBULL);
      }
    };
    std::unordered_map<std::array<std::uint64_t, 3>, std::int32_t, BitsHash> seen;
    seen.reserve(mesh.vertices.size());
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      std::array<std::uint64_t, 3> bits = {};
      std::memcpy(bits.data(), mesh.vertices[i].data(), sizeof(bits));
      const auto [it, inserted] = seen.try_emplace(bits, static_cast<std::int32_t>(out.vertices.size()));
      if (inserted)
        out.vertices.push_back(mesh.vertices[i]);
      remap[i] = it->second;
    }
  } else {
    std::unordered_map<std::array<std::int64_t, 3>, std::vector<std::int32_t>, CellHash> cells;
    cells.reserve(mesh.vertices.size());
    const double tol2 = tolerance * tolerance;
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      const Eigen::Vector3d& p = mesh.vertices[i];
      std::array<std::int64_t, 3> cell = {};
      for (int k = 0; k < 3; ++k)
        cell[static_cast<std::size_t>(k)] = static_cast<std::int64_t>(std::floor(p[k] / tolerance));
      std::int32_t found = -1;
      for (std::int64_t dz = -1; dz <= 1 && found < 0; ++dz)
        for (std::int64_t dy = -1; dy <= 1 && found < 0; ++dy)
          for (std::int64_t dx = -1; dx <= 1 && found < 0; ++dx) {
            const auto it = cells.find({cell[0] + dx, cell[1] + dy, cell[2] + dz});
            if (it == cells.end())
              continue;
            for (std::int32_t candidate : it->second)
              if ((out.vertices[static_cast<std::size_t>(candidate)] - p).squaredNorm() <= tol2) {
                found = candidate;
                break;
              }
          }
      if (found < 0) {
        found = static_cast<std::int32_t>(out.vertices.size());
        out.vertices.push_back(p);
        cells[cell].push_back(found);
      }
      remap[i] = found;
    }
  }
  out.triangles.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    const std::array<std::int32_t, 3> w = {remap[static_cast<std::size_t>(t[0])], remap[static_cast<std::size_t>(t[1])],
                                           remap[static_cast<std::size_t>(t[2])]};
    if (!repeats_index(w))
      out.triangles.push_back(w);
  }
  return out;
}

double signed_volume(const TriangleMesh& mesh) {
  check_indices(mesh);
  if (mesh.vertices.empty())
    return 0.0;
  const Eigen::Vector3d o = mesh.bounds().center();
  double six_v = 0.0;
  for (const auto& t : mesh.triangles)
    six_v += (vertex(mesh, t[0]) - o).dot((vertex(mesh, t[1]) - o).cross(vertex(mesh, t[2]) - o));
  return six_v / 6.0;
}

std::vector<Eigen::Vector3d> vertex_normals(const TriangleMesh& mesh) {
  check_indices(mesh);
  std::vector<Eigen::Vector3d> normals(mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d n = (vertex(mesh, t[1]) - vertex(mesh, t[0])).cross(vertex(mesh, t[2]) - vertex(mesh, t[0]));
    for (std::int32_t v : t)
      normals[static_cast<std::size_t>(v)] += n;
  }
  for (Eigen::Vector3d& n : normals) {
    const double length = n.norm();
    n = length > 0.0 ? Eigen::Vector3d(n / length) : Eigen::Vector3d::Zero();
  }
  return normals;
}

} // namespace framesim::geometry

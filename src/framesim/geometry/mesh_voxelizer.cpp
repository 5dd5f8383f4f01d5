#include "framesim/geometry/mesh_voxelizer.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "framesim/core/error.hpp"
#include "framesim/geometry/winding_number.hpp"

namespace framesim::geometry {
namespace {

/// Index range [lo, hi) of the voxels along axis k whose centres may lie in [a, b] (conservative by one).
std::array<int, 2> centre_range(const VoxelGrid& grid, double a, double b, int k) {
  const double h = grid.spacing[k];
  const double lo = std::floor((a - grid.origin[k]) / h - 0.5);
  const double hi = std::ceil((b - grid.origin[k]) / h - 0.5) + 1.0;
  const auto n = static_cast<double>(grid.dims[k]);
  return {static_cast<int>(std::clamp(lo, 0.0, n)), static_cast<int>(std::clamp(hi, 0.0, n))};
}

using Point2 = std::array<double, 2>;

bool less(const Point2& x, const Point2& y) {
  return x[0] != y[0] ? x[0] < y[0] : x[1] < y[1];
}

/// Edge function of q w.r.t. the directed edge a -> b (positive when q is on the left), evaluated in a canonical
/// (lexicographic) vertex order so that two triangles sharing the edge compute bit-identical values. `raw`
/// receives the value, the result is its sign with exact zeros resolved by perturbing q by (ε, ε²): 0 only for
/// an edge that projects to a point.
int edge_sign(const Point2& a, const Point2& b, const Point2& q, double& raw) {
  const bool swapped = less(b, a);
  const Point2& p0 = swapped ? b : a;
  const Point2& p1 = swapped ? a : b;
  const double du = p1[0] - p0[0];
  const double dv = p1[1] - p0[1];
  double e = du * (q[1] - p0[1]) - dv * (q[0] - p0[0]);
  int sign = 0;
  if (e > 0.0)
    sign = 1;
  else if (e < 0.0)
    sign = -1;
  else if (dv != 0.0)
    sign = dv > 0.0 ? -1 : 1; // d/dε of du·ε² − dv·ε
  else if (du != 0.0)
    sign = 1; // du > 0 in canonical order
  if (swapped) {
    e = -e;
    sign = -sign;
  }
  raw = e;
  return sign;
}

struct Hit {
  int row = 0;        ///< index along the first projected axis
  double depth = 0.0; ///< ray coordinate of the crossing
  int entering = 0;   ///< +1 entering (normal against the ray), −1 leaving
};

/// Adds 1 to votes[v] for each voxel whose centre the rays along `axis` find inside.
void vote_along_axis(const TriangleMesh& mesh, const VoxelGrid& grid, int axis, bool use_sign, int orientation,
                     std::vector<std::uint8_t>& votes) {
  const int u = (axis + 1) % 3;
  const int v = (axis + 2) % 3;
  const int nv = grid.dims[v];
  // Bin the triangles by the rows of centres (along v) their projected boxes cover.
  std::vector<std::vector<std::int32_t>> bins(static_cast<std::size_t>(nv));
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    double lo = INFINITY;
    double hi = -INFINITY;
    for (std::int32_t i : mesh.triangles[t]) {
      lo = std::min(lo, mesh.vertices[static_cast<std::size_t>(i)][v]);
      hi = std::max(hi, mesh.vertices[static_cast<std::size_t>(i)][v]);
    }
    const auto range = centre_range(grid, lo, hi, v);
    for (int j = range[0]; j < range[1]; ++j)
      bins[static_cast<std::size_t>(j)].push_back(static_cast<std::int32_t>(t));
  }
  tbb::parallel_for(tbb::blocked_range<int>(0, nv), [&](const tbb::blocked_range<int>& slabs) {
    std::vector<Hit> hits;
    for (int j = slabs.begin(); j != slabs.end(); ++j) {
      hits.clear();
      const double qv = grid.origin[v] + (j + 0.5) * grid.spacing[v];
      for (std::int32_t t : bins[static_cast<std::size_t>(j)]) {
        const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
        std::array<Point2, 3> p = {};
        std::array<double, 3> depth = {};
        double lo = INFINITY;
        double hi = -INFINITY;
        for (std::size_t k = 0; k < 3; ++k) {
          const Eigen::Vector3d& x = mesh.vertices[static_cast<std::size_t>(tri[k])];
          p[k] = {x[u], x[v]};
          depth[k] = x[axis];
          lo = std::min(lo, x[u]);
          hi = std::max(hi, x[u]);
        }
        const double area = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
        if (area == 0.0)
          continue; // parallel to the rays: never strictly contains a perturbed ray
        const auto range = centre_range(grid, lo, hi, u);
        for (int i = range[0]; i < range[1]; ++i) {
          const Point2 q = {grid.origin[u] + (i + 0.5) * grid.spacing[u], qv};
          std::array<double, 3> e = {};
          const int s0 = edge_sign(p[1], p[2], q, e[0]); // opposite vertex 0
          const int s1 = edge_sign(p[2], p[0], q, e[1]);
          const int s2 = edge_sign(p[0], p[1], q, e[2]);
          if (s0 == 0 || s0 != s1 || s1 != s2)
            continue;
          const double sum = e[0] + e[1] + e[2];
          const double d = sum != 0.0 ? (e[0] * depth[0] + e[1] * depth[1] + e[2] * depth[2]) / sum
                                      : (depth[0] + depth[1] + depth[2]) / 3.0;
          // Counter-clockwise in (u, v) means the normal has a positive `axis` component: the ray leaves.
          hits.push_back({i, d, -s0});
        }
      }
      std::sort(hits.begin(), hits.end(),
                [](const Hit& x, const Hit& y) { return x.row != y.row ? x.row < y.row : x.depth < y.depth; });
      Eigen::Vector3i ijk = Eigen::Vector3i::Zero();
      ijk[v] = j;
      for (std::size_t first = 0; first < hits.size();) {
        std::size_t last = first;
        while (last < hits.size() && hits[last].row == hits[first].row)
          ++last;
        ijk[u] = hits[first].row;
        int winding = 0;
        int crossings = 0;
        std::size_t next = first;
        for (int k = 0; k < grid.dims[axis]; ++k) {
          const double c = grid.origin[axis] + (k + 0.5) * grid.spacing[axis];
          while (next < last && hits[next].depth < c) {
            winding += hits[next].entering;
            ++crossings;
            ++next;
          }
          const bool inside = use_sign ? winding * orientation >= 1 : crossings % 2 == 1;
          if (inside) {
            ijk[axis] = k;
            ++votes[static_cast<std::size_t>(grid.index(ijk))];
          } else if (next == last) {
            break; // past the last crossing and outside: so is the rest of the row
          }
        }
        first = last;
      }
    }
  });
}

std::vector<std::uint8_t> by_winding_number(const TriangleMesh& mesh, const VoxelGrid& grid, double accuracy) {
  std::vector<std::uint8_t> inside(static_cast<std::size_t>(grid.voxel_count()), 0);
  const Eigen::AlignedBox3d box = mesh.bounds();
  std::array<std::array<int, 2>, 3> range = {};
  for (int k = 0; k < 3; ++k)
    range[static_cast<std::size_t>(k)] = centre_range(grid, box.min()[k], box.max()[k], k);
  const WindingNumberTree tree(mesh, accuracy);
  const int rows_y = range[1][1] - range[1][0];
  const int rows = rows_y * (range[2][1] - range[2][0]);
  tbb::parallel_for(tbb::blocked_range<int>(0, rows), [&](const tbb::blocked_range<int>& r) {
    for (int row = r.begin(); row != r.end(); ++row) {
      const int y = range[1][0] + row % rows_y;
      const int z = range[2][0] + row / rows_y;
      for (int x = range[0][0]; x < range[0][1]; ++x) {
        const Eigen::Vector3i ijk(x, y, z);
        const Eigen::Vector3d c = grid.centre(ijk);
        if (box.contains(c) && tree(c) >= 0.5)
          inside[static_cast<std::size_t>(grid.index(ijk))] = 1;
      }
    }
  });
  return inside;
}

std::string topology_problems(const MeshTopology& t) {
  std::string s;
  const auto add = [&s](std::int64_t n, const char* what) {
    if (n == 0)
      return;
    s += fmt::format("{}{} {}{}", s.empty() ? "" : ", ", n, what, n == 1 ? "" : "s");
  };
  add(t.boundary_edges, "boundary edge");
  add(t.non_manifold_edges, "non-manifold edge");
  return s;
}

} // namespace

std::string MeshVoxelizeReport::summary() const {
  if (method == MeshVoxelizeMethod::WINDING_NUMBER) {
    const std::string problems = topology_problems(topology);
    return fmt::format("{}: generalised winding number", problems.empty()
                                                             ? std::string("closed mesh, winding number requested")
                                                             : "mesh has " + problems);
  }
  const std::string problems = topology_problems(topology);
  if (!problems.empty())
    return fmt::format("mesh has {} but parity was requested: ray parity along x, y, z (unreliable)", problems);
  if (signed_crossings)
    return "closed oriented mesh: signed ray crossings (winding number) along x, y, z, 2 of 3 votes";
  return fmt::format("closed mesh with {} misoriented edges: ray parity along x, y, z, 2 of 3 votes",
                     topology.misoriented_edges);
}

std::vector<std::uint8_t> voxelize_mesh(const TriangleMesh& mesh, const VoxelGrid& grid,
                                        const MeshVoxelizeOptions& options, MeshVoxelizeReport* report) {
  FRAMESIM_CHECK((grid.spacing.array() > 0.0).all() && grid.spacing.allFinite(), "bad grid spacing ({}, {}, {})",
                 grid.spacing.x(), grid.spacing.y(), grid.spacing.z());
  FRAMESIM_CHECK((grid.dims.array() >= 0).all(), "bad grid dims ({}, {}, {})", grid.dims.x(), grid.dims.y(),
                 grid.dims.z());
  FRAMESIM_CHECK(options.relative_weld_tolerance >= 0.0, "relative weld tolerance {} must be >= 0",
                 options.relative_weld_tolerance);
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
    FRAMESIM_CHECK(mesh.vertices[i].allFinite(), "mesh vertex {} is not finite", i);

  MeshVoxelizeReport local;
  MeshVoxelizeReport& r = report != nullptr ? *report : local;
  r = MeshVoxelizeReport{};
  const double diagonal = mesh.vertices.empty() ? 0.0 : mesh.bounds().diagonal().norm();
  const TriangleMesh welded = weld_vertices(mesh, options.relative_weld_tolerance * diagonal);
  r.merged_vertices = static_cast<std::int64_t>(mesh.vertices.size() - welded.vertices.size());
  r.dropped_triangles = static_cast<std::int64_t>(mesh.triangles.size() - welded.triangles.size());
  r.topology = analyse_topology(welded);
  r.method = options.method;
  if (r.method == MeshVoxelizeMethod::AUTO)
    r.method = r.topology.closed() ? MeshVoxelizeMethod::PARITY : MeshVoxelizeMethod::WINDING_NUMBER;

  std::vector<std::uint8_t> inside;
  if (r.method == MeshVoxelizeMethod::WINDING_NUMBER) {
    inside = by_winding_number(welded, grid, options.winding_accuracy);
  } else {
    r.signed_crossings = r.topology.oriented();
    const int orientation = signed_volume(welded) < 0.0 ? -1 : 1;
    inside.assign(static_cast<std::size_t>(grid.voxel_count()), 0);
    for (int axis = 0; axis < 3; ++axis)
      vote_along_axis(welded, grid, axis, r.signed_crossings, orientation, inside);
    for (std::uint8_t& x : inside)
      x = x >= 2 ? 1 : 0;
  }
  r.inside_voxels = std::count(inside.begin(), inside.end(), std::uint8_t{1});
  return inside;
}

} // namespace framesim::geometry

#pragma once
/// Topology and integral quantities of a triangle mesh: edge manifoldness, welding of duplicated vertices,
/// enclosed volume, area and vertex normals (used by geometry/mesh_voxelizer.hpp to choose
/// between ray parity and the generalised winding number).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "framesim/geometry/triangle_mesh.hpp"

namespace framesim::geometry {

/// Edge statistics of a triangle mesh. Edges are identified by their sorted vertex-index pair, so a mesh whose
/// faces do not share vertex indices (e.g. one copy of each vertex per face, as many STL files) looks open
/// until weld_vertices() has merged the copies.
struct MeshTopology {
  std::int64_t boundary_edges = 0;       ///< edges used by exactly one triangle
  std::int64_t non_manifold_edges = 0;   ///< edges used by more than two triangles
  std::int64_t degenerate_triangles = 0; ///< triangles with a repeated vertex index or (numerically) zero area
  /// Manifold edges (two triangles) traversed in the same direction by both triangles: the neighbours disagree
  /// on orientation, so the signed crossing count of a ray is not the winding number (plain parity still is).
  std::int64_t misoriented_edges = 0;

  /// True when every edge is shared by exactly two triangles (no boundary, no non-manifold edge): the mesh
  /// bounds a volume and ray parity is well defined. Degenerate or misoriented triangles do not open a mesh.
  [[nodiscard]] bool closed() const { return boundary_edges == 0 && non_manifold_edges == 0; }
  /// True when closed() and neighbouring triangles agree on orientation.
  [[nodiscard]] bool oriented() const { return closed() && misoriented_edges == 0; }
};

/// Counts boundary, non-manifold and misoriented edges and degenerate triangles of `mesh`. Triangles with a
/// repeated vertex index contribute no edges. A triangle is degenerate when an index repeats or when
/// |(b − a) × (c − a)| <= 1e-12·(longest edge)², i.e. its area vanishes relative to its size.
/// Precondition (FRAMESIM_CHECK): every triangle index is a valid vertex index. Cost O(#triangles log).
[[nodiscard]] MeshTopology analyse_topology(const TriangleMesh& mesh);

/// Merges vertices closer than `tolerance` (metres, Euclidean; 0 merges only bit-identical positions) and drops
/// the triangles that then repeat a vertex index. Vertices are visited in order and each joins the first earlier
/// kept vertex within `tolerance` (uniform grid hashing with cell size `tolerance`, so the result is
/// deterministic; chains are not merged transitively beyond one tolerance). Kept vertices keep their position
/// and order; unused vertices are kept too. Zero-area triangles with three distinct vertices are kept (dropping
/// them could open a closed mesh).
/// Precondition (FRAMESIM_CHECK): tolerance >= 0 and finite, indices valid.
[[nodiscard]] TriangleMesh weld_vertices(const TriangleMesh& mesh, double tolerance);

/// Signed enclosed volume (cubic metres) by the divergence theorem, Σ_t (a − o)·((b − o) × (c − o)) / 6 with
/// o the bounding-box centre (for round-off). Positive for a closed mesh oriented counter-clockwise seen from
/// outside; meaningless for an open mesh.
[[nodiscard]] double signed_volume(const TriangleMesh& mesh);

/// Area-weighted unit vertex normals (#vertices): the normalised sum of (b − a) × (c − a) over the incident
/// triangles. A vertex with no incident triangle of non-zero area gets the zero vector.
[[nodiscard]] std::vector<Eigen::Vector3d> vertex_normals(const TriangleMesh& mesh);

} // namespace framesim::geometry

#pragma once
/// Voxelisation of a triangle surface mesh: which voxel centres lie inside it (the same
/// centre rule as the analytic shapes of material/rasterize_shapes.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include "framesim/geometry/mesh_topology.hpp"
#include "framesim/geometry/triangle_mesh.hpp"
#include "framesim/geometry/voxel_grid.hpp"

namespace framesim::geometry {

/// How voxelize_mesh() decides inside / outside.
enum class MeshVoxelizeMethod : std::uint8_t {
  AUTO,          ///< PARITY when the welded mesh is closed, otherwise WINDING_NUMBER
  PARITY,        ///< ray crossings along the three axes, 2-of-3 vote (needs a closed mesh)
  WINDING_NUMBER ///< generalised winding number >= ½ (holes, non-manifold edges, soups)
};

/// Options of voxelize_mesh().
struct MeshVoxelizeOptions {
  MeshVoxelizeMethod method = MeshVoxelizeMethod::AUTO;
  /// Vertices closer than this fraction of the bounding-box diagonal are merged before the topology is analysed
  /// (STL files store one copy of each vertex per triangle). 0 merges bit-identical positions only.
  double relative_weld_tolerance = 1e-9;
  /// β of the fast winding number tree (WindingNumberTree); larger is slower and more accurate (3: worst error of
  /// w about 0.01 just off the surface of a test torus, 2: about 0.02).
  double winding_accuracy = 3.0;
};

/// What voxelize_mesh() did, for the caller's log.
struct MeshVoxelizeReport {
  MeshVoxelizeMethod method = MeshVoxelizeMethod::AUTO; ///< the method used: PARITY or WINDING_NUMBER
  MeshTopology topology = {};                           ///< of the welded mesh
  std::int64_t merged_vertices = 0;                     ///< vertices removed by welding
  std::int64_t dropped_triangles = 0;                   ///< triangles removed by welding (repeated index)
  bool signed_crossings = false;  ///< PARITY counted crossings with orientation (exact winding number)
  std::int64_t inside_voxels = 0; ///< voxels whose centre is inside
  /// One line such as "mesh has 12 boundary edges: generalised winding number" or
  /// "closed mesh (1280 triangles): ray crossings along x, y, z".
  [[nodiscard]] std::string summary() const;
};

/// Returns grid.voxel_count() flags (x fastest): 1 where the voxel CENTRE lies inside `mesh` (metres), else 0.
///
/// The mesh is first welded (weld_vertices with the relative tolerance) and analysed (analyse_topology).
/// - PARITY (AUTO on a closed mesh): for each axis, rays along the rows of voxel centres are intersected with the
///   triangles binned by their projection (a row tests only the triangles whose projected box covers it). A point
///   on a projected edge or vertex is assigned to exactly one triangle by evaluating edge functions in a canonical
///   vertex order with a symbolic perturbation (ε, ε²) of the ray (Edelsbrunner & Mücke's simulation of
///   simplicity), so shared edges are never counted twice or missed. When the mesh is consistently oriented
///   (MeshTopology::oriented()), crossings are counted with their sign, which gives the exact integer winding
///   number: nested shells and overlapping (self-intersecting) closed components are handled like the
///   generalised winding number (inside when >= 1). Otherwise plain parity. A centre is inside when at least two
///   of the three axes say so, which outvotes a ray grazing the surface.
/// - WINDING_NUMBER (AUTO on a mesh with boundary or non-manifold edges): inside when the generalised winding
///   number (WindingNumberTree) is >= ½, evaluated in parallel at the centres within the mesh's bounding box;
///   centres outside it are outside.
/// Centres within round-off of the surface may go either way. Cost: PARITY O(#voxels + #triangles·covered rows),
/// WINDING_NUMBER O(#centres in the box · log #triangles).
///
/// @param report  optional; receives what was done (see MeshVoxelizeReport)
/// Precondition (FRAMESIM_CHECK): valid triangle indices, finite vertices, positive spacing.
[[nodiscard]] std::vector<std::uint8_t> voxelize_mesh(const TriangleMesh& mesh, const VoxelGrid& grid,
                                                      const MeshVoxelizeOptions& options = {},
                                                      MeshVoxelizeReport* report = nullptr);

} // namespace framesim::geometry

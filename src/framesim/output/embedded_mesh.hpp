#pragma once
/// A surface mesh carried by the model (an embedded output mesh, e.g. a skin at full resolution): influences evaluated
/// once at its rest vertices, deformed positions and normals per state.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "framesim/geometry/triangle_mesh.hpp"
#include "framesim/kinematics/dqs_map.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::output {

class EmbeddedMesh {
public:
  /// Evaluates the model's influences at every vertex of `rest` (metres, in the scene's frame), in parallel:
  /// the frames' shape functions (vertices up to one voxel outside the voxelised material take those of the
  /// nearest inside voxel, extrapolated to first order), or the FEM element containing the vertex. Throws
  /// InputError naming `where`, the vertex index and position for a vertex farther from the material, and for a
  /// mesh without vertices or triangles.
  EmbeddedMesh(const simulation::Simulation& simulation, geometry::TriangleMesh rest, std::string name,
               std::string where);

  [[nodiscard]] const std::string& name() const { return m_name; }
  [[nodiscard]] const geometry::TriangleMesh& rest() const { return m_rest; }
  /// Deformed vertex positions for the stacked frame DOFs `q` (#vertices, metres): the simulation's displacement
  /// (Simulation::displacements_at: its fine field with the relaxed stiffness), else the frames' field.
  [[nodiscard]] std::vector<Eigen::Vector3d> positions(const Eigen::VectorXd& q) const;
  /// The deformed mesh for `q`: rest triangles on positions(q).
  [[nodiscard]] geometry::TriangleMesh deformed(const Eigen::VectorXd& q) const;
  /// Number of vertices that lie outside every inside voxel (their influences were extrapolated).
  [[nodiscard]] std::int64_t outside_vertices() const { return m_outside; }

private:
  const simulation::Simulation* m_sim; ///< must outlive the mesh
  std::string m_name;
  geometry::TriangleMesh m_rest;
  kinematics::SkinningMap m_map;
  std::int64_t m_outside = 0;
};

} // namespace framesim::output

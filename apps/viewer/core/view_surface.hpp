#pragma once
/// The surface the viewer draws and what its colour maps show: vertex positions for a state q, smooth normals,
/// per-vertex fields (Young's modulus, von Mises stress, one frame's weight, Voronoi cell).
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "framesim/constitutive/constitutive_law.hpp"
#include "framesim/kinematics/dqs_map.hpp"
#include "framesim/kinematics/point_influences.hpp"
#include "framesim/simulation/simulation.hpp"

namespace framesim::viewer {

/// What the surface is coloured by.
enum class ColourField {
  NONE,           ///< one material colour
  YOUNGS_MODULUS, ///< E of the vertex's voxel, pascals (shown on a log scale)
  VON_MISES,      ///< von Mises stress of the Cauchy stress at the vertex's voxel centre, pascals
  FRAME_WEIGHT,   ///< w_k at the vertex for the selected frame k, in [0, 1]
  VORONOI,        ///< the frame whose Voronoi cell (shape-function metric) holds the vertex's voxel (categorical)
};
[[nodiscard]] std::string_view to_string(ColourField field);
/// Whether `field` is a label (a categorical palette, no legend range).
[[nodiscard]] bool is_categorical(ColourField field);

/// A triangle surface carried by the frames: the scene's first output mesh (an embedded mesh at full resolution),
/// else the boundary of the inside voxels (each boundary quad split in two). Every vertex is tied to one inside
/// voxel (the face's voxel for the voxel boundary; the voxel holding the vertex, or the nearest inside voxel
/// within one voxel, for a mesh), which gives it a material, a stress and a Voronoi cell.
class ViewSurface {
public:
  /// Evaluates the influences at every vertex (InputError from the simulation for a mesh vertex far outside the
  /// material). `simulation` must outlive the surface. FEM models show the voxel boundary.
  explicit ViewSurface(const simulation::Simulation& simulation);

  /// "voxel boundary" or "mesh '<name>'".
  [[nodiscard]] const std::string& source() const { return m_source; }
  [[nodiscard]] const std::vector<Eigen::Vector3d>& rest_positions() const { return m_rest; }
  [[nodiscard]] const std::vector<std::array<std::int32_t, 3>>& triangles() const { return m_triangles; }
  [[nodiscard]] std::size_t vertex_count() const { return m_rest.size(); }
  /// Deformed vertex positions for the stacked frame DOFs `q`, metres (#vertices).
  [[nodiscard]] std::vector<Eigen::Vector3d> positions(const Eigen::VectorXd& q) const;
  /// Per-vertex values of `field` at `q` (#vertices); `frame` selects the frame of FRAME_WEIGHT. Vertices
  /// without a voxel get NaN for the voxel fields. NONE gives zeros.
  [[nodiscard]] std::vector<double> field(ColourField field, const Eigen::VectorXd& q, int frame) const;
  /// Number of frames (FRAME_WEIGHT accepts 0 .. frame_count() − 1).
  [[nodiscard]] int frame_count() const { return m_frame_count; }

private:
  const simulation::Simulation* m_sim;
  std::string m_source;
  std::vector<Eigen::Vector3d> m_rest;
  std::vector<std::array<std::int32_t, 3>> m_triangles;
  std::vector<kinematics::PointInfluences> m_influences; ///< per vertex
  kinematics::SkinningMap m_vertex_map;                  ///< POINT map of the vertices
  std::vector<std::int64_t> m_vertex_voxel;              ///< per vertex, its voxel (−1: none)
  std::vector<std::int32_t> m_vertex_slot;               ///< per vertex, index into the distinct voxels (−1: none)
  kinematics::SkinningMap m_voxel_map;                   ///< DEFORMATION_GRADIENT map at the distinct voxels' centres
  std::vector<constitutive::ConstitutiveLaw> m_voxel_laws;
  int m_frame_count = 0;
};

} // namespace framesim::viewer

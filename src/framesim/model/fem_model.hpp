#pragma once
/// The reference FEM as a model: the 20-node hexahedra on the voxels, their nodes as NODE "frames".
#include "framesim/fem/hex_mesh.hpp"
#include "framesim/model/model.hpp"

namespace framesim::model {

/// The mesh of fem::build_hex_mesh (s³ elements per inside voxel, s = /model/subdivision): its nodes are the DOF
/// carriers (kinematics::FrameType::NODE, x(p) = Σ_a N_a(p) x_a), its Gauss points (n³ per element, n =
/// /model/gauss_points) both the samples and the mass points, so that Σ masses N_a N_b is the consistent mass
/// matrix. Influences are the 20 nodes of the element holding the point.
class FemModel final : public Model {
public:
  /// Throws InputError for a dynamic analysis with a lumped mass (the 20-node hexahedron has none) and for
  /// /model values fem::build_hex_mesh or fem::gauss_samples reject.
  FemModel(const scenefile::Scene& scene, const Precomputation& pre);

  /// Every Gauss point is a point: no moment integration.
  void configure_elastic(energy::ElasticEnergyOptions& options) const override;
  [[nodiscard]] kinematics::PointInfluences point_influences(const Eigen::Vector3d& point,
                                                             const std::string& where) const override;
  /// point_influences at the voxel's centre.
  [[nodiscard]] kinematics::PointInfluences voxel_influences(std::int64_t voxel) const override;
  /// Gauss points of the element faces (fem::boundary_face_points: consistent nodal loads).
  [[nodiscard]] FaceLoadPoints face_load_points(int axis, int sign, const Eigen::AlignedBox3d& box) const override;
  /// Every node of the voxels whose centre lies in the region: the FEM analogue of a frame sourced on it.
  [[nodiscard]] std::vector<std::int32_t> region_frames(const scenefile::BoundaryConditionSpec& bc) const override;
  /// The nodes of the voxels the user frame `name` is sourced on (its region, or the voxel holding its point);
  /// automatic frames do not exist in a FEM model.
  [[nodiscard]] std::vector<std::int32_t> named_frames(const std::string& name,
                                                       const std::string& where) const override;
  [[nodiscard]] bool has_frame_axes() const override { return false; }
  [[nodiscard]] const fem::HexMesh* hex_mesh() const override { return &m_mesh; }
  [[nodiscard]] const fem::HexMesh& mesh() const { return m_mesh; }

private:
  fem::HexMesh m_mesh;
};

} // namespace framesim::model

#pragma once
/// The frame model: a few affine or quadratic frames carried to every point by material-aware shape functions.
#include <memory>

#include "framesim/model/model.hpp"
#include "framesim/shape_functions/shape_function_evaluator.hpp"

namespace framesim::model {

/// Frames of scene.simulation.model.frame_type at the precomputation's frame positions. Influences anywhere come
/// from the shape-function evaluator (points up to one voxel outside the object take the nearest inside
/// voxels'), at voxel centres from the per-voxel shape functions. The samples are the scene's integration
/// samples (/samples, voxels or elastons), built in a task while the mass points are computed; the mass points
/// are the inside voxel centres.
class FrameModel final : public Model {
public:
  /// Throws InputError as quadrature::build_samples does; precondition (checked): `pre` has frames.
  FrameModel(const scenefile::Scene& scene, const Precomputation& pre);

  void configure_elastic(energy::ElasticEnergyOptions& options) const override;
  [[nodiscard]] kinematics::PointInfluences point_influences(const Eigen::Vector3d& point,
                                                             const std::string& where) const override;
  [[nodiscard]] kinematics::PointInfluences voxel_influences(std::int64_t voxel) const override;
  /// One point per boundary voxel face, at its centre, with the face's area.
  [[nodiscard]] FaceLoadPoints face_load_points(int axis, int sign, const Eigen::AlignedBox3d& box) const override;
  /// The frame sourced on the region (its seed voxels have weight 1, so they move exactly rigidly).
  [[nodiscard]] std::vector<std::int32_t> region_frames(const scenefile::BoundaryConditionSpec& bc) const override;
  /// The frame of that name (user frames and "auto_<n>").
  [[nodiscard]] std::vector<std::int32_t> named_frames(const std::string& name,
                                                       const std::string& where) const override;
  [[nodiscard]] bool has_frame_axes() const override { return true; }
  [[nodiscard]] const shape_functions::ShapeFunctions* voxel_shape_functions() const override {
    return &m_pre->shape_functions;
  }

private:
  /// Index of the frame named `name`; InputError naming `where` and listing the frames otherwise.
  [[nodiscard]] std::int32_t frame_index(const std::string& name, const std::string& where) const;

  std::unique_ptr<shape_functions::ShapeFunctionEvaluator> m_evaluator;
};

} // namespace framesim::model

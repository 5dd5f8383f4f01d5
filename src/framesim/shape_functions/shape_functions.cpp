#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::shape_functions {

std::vector<Influence> ShapeFunctions::at(std::int64_t voxel) const {
  std::vector<Influence> out;
  for (int s = 0; s < influences; ++s) {
    const std::size_t i = slot(voxel, s);
    if (frames[i] < 0)
      break;
    Influence influence;
    influence.frame = frames[i];
    influence.weight = weights[i];
    influence.gradient = gradients[i];
    if (has_hessians)
      influence.hessian = hessians[i];
    out.push_back(influence);
  }
  return out;
}

ShapeFunctions allocate_shape_functions(const geometry::VoxelGrid& grid, ShapeFunctionKind kind, int influences,
                                        bool hessians, std::vector<Eigen::Vector3d> frame_positions, bool derivatives) {
  ShapeFunctions sf;
  sf.grid = grid;
  sf.kind = kind;
  sf.influences = influences;
  sf.has_hessians = hessians;
  sf.frame_positions = std::move(frame_positions);
  const std::size_t n = static_cast<std::size_t>(grid.voxel_count()) * static_cast<std::size_t>(influences);
  sf.frames.assign(n, -1);
  sf.weights.assign(n, 0.0);
  if (derivatives)
    allocate_derivatives(sf);
  return sf;
}

void allocate_derivatives(ShapeFunctions& sf) {
  const std::size_t n = sf.frames.size();
  sf.gradients.assign(n, Eigen::Vector3d::Zero());
  if (sf.has_hessians)
    sf.hessians.assign(n, Eigen::Matrix3d::Zero());
}

} // namespace framesim::shape_functions

#include "framesim/shape_functions/normalization.hpp"

#include "framesim/core/error.hpp"

namespace framesim::shape_functions {

void normalize_weights(ShapeFunctions& sf, std::int64_t voxel) {
  double sum = 0.0;
  const int count = sf.count(voxel);
  for (int s = 0; s < count; ++s)
    sum += sf.weights[sf.slot(voxel, s)];
  if (count == 0 || sum <= 0.0)
    return;
  for (int s = 0; s < count; ++s)
    sf.weights[sf.slot(voxel, s)] /= sum;
}

void normalize_influences(std::span<Influence> influences) {
  double S = 0.0;
  Eigen::Vector3d dS = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ddS = Eigen::Matrix3d::Zero();
  for (const Influence& f : influences) {
    S += f.weight;
    dS += f.gradient;
    ddS += f.hessian;
  }
  FRAMESIM_CHECK(S > 0.0, "cannot normalise weights that sum to {}", S);
  for (Influence& f : influences) {
    const double w = f.weight / S;
    const Eigen::Vector3d g = (f.gradient - w * dS) / S;
    const Eigen::Matrix3d H = (f.hessian - w * ddS - dS * g.transpose() - g * dS.transpose()) / S;
    f.weight = w;
    f.gradient = g;
    f.hessian = H;
  }
}

void enforce_derivative_partition(std::span<Influence> influences, bool hessians) {
  Eigen::Vector3d dS = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ddS = Eigen::Matrix3d::Zero();
  for (const Influence& f : influences) {
    dS += f.gradient;
    ddS += f.hessian;
  }
  for (Influence& f : influences) {
    f.gradient -= f.weight * dS;
    if (hessians)
      f.hessian -= f.weight * ddS;
  }
}

} // namespace framesim::shape_functions

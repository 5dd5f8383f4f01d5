#pragma once
/// Evaluation of voxel shape functions at any point of space (embedded meshes, integration points, probes).
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "framesim/material/material_image.hpp"
#include "framesim/shape_functions/shape_functions.hpp"

namespace framesim::shape_functions {

/// Where an evaluated point lies relative to the object.
enum class PointLocation {
  INSIDE,       ///< in an inside voxel
  NEAR_SURFACE, ///< in an outside voxel (or outside the grid) but among the 8 voxel centres around it some are inside
  FAR_OUTSIDE,  ///< no inside voxel centre around it: it takes the weights of the nearest inside voxel
};

struct PointShapeFunctions {
  std::vector<Influence> influences; ///< at most k, sorted by decreasing weight; Σw = 1, Σ∇w = 0
  PointLocation location = PointLocation::INSIDE;
  std::int64_t nearest_inside_voxel = -1; ///< the inside voxel whose centre is nearest (grid-geodesic estimate)
};

/// Evaluates shape functions at arbitrary points.
///
/// VORONOI, HARMONIC and IMAGE weights (sampled per voxel): trilinear interpolation between the 8 voxel centres around
/// the point, using only inside centres (their interpolation coefficients renormalised), of w and of the fitted ∇w,
/// ∇²w; so at a voxel centre the result equals the voxel's values, inside it is continuous, and points up to one voxel
/// outside the object extrapolate smoothly from the surface voxels. Points farther out take the weights of the nearest
/// inside voxel with zero derivatives (they follow the material nearest to them rigidly-affinely); points outside the
/// grid are first clamped to it. SHEPARD / HAT: the analytic kernels, valid everywhere.
/// The result keeps the k largest weights and is renormalised (Σw = 1, Σ∇w = 0).
class ShapeFunctionEvaluator {
public:
  /// Precomputes the nearest-inside-voxel map of the grid (one propagation). Both arguments must outlive this.
  ShapeFunctionEvaluator(const ShapeFunctions& shape_functions, const material::MaterialImage& material);

  /// Shape functions at `point` (metres).
  [[nodiscard]] PointShapeFunctions evaluate(const Eigen::Vector3d& point) const;

private:
  const ShapeFunctions& m_sf;
  const material::MaterialImage& m_material;
  std::vector<std::int32_t> m_nearest_inside; // per voxel, the nearest inside voxel index
};

} // namespace framesim::shape_functions

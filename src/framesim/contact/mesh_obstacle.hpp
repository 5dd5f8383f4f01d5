#pragma once
/// Triangle-mesh obstacles: the signed distance of a closed triangle mesh sampled on a regular grid and
/// interpolated with C¹ tricubic (Catmull–Rom) splines, so that contact barriers see continuous gradients.
#include <vector>

#include <Eigen/Core>

#include "framesim/contact/obstacle.hpp"
#include "framesim/geometry/triangle_mesh.hpp"

namespace framesim::contact {

/// A rigid obstacle bounded by a closed triangle mesh, evaluated through a signed distance grid.
///
/// Nodes lie on a regular grid of spacing `cell` covering the mesh bounds padded by `padding` on every side (the
/// grid is centred on the mesh bounds). A node's value is the exact unsigned distance to the nearest triangle,
/// negative where the generalised winding number (geometry::WindingNumberTree, Jacobson et al. 2013) is >= ½.
///
/// Inside the grid the SDF is the tensor-product Catmull–Rom interpolant of the node values (C¹, exact at the
/// nodes, reproduces quadratics; on the outermost cells the missing node is extrapolated linearly), with the
/// interpolant's own analytic gradient and Hessian (the Hessian jumps across cell faces). Outside the grid box B,
/// with y_B the closest point of B, value(y) = |y − y_B| + value(y_B), a 1-Lipschitz-like extension that grows
/// away from the grid; its gradient is its exact derivative (y − y_B)/|y − y_B| plus the interpolant's gradient
/// restricted to the axes where y is inside B's slab, and its Hessian likewise the exact one.
class MeshObstacle final : public Obstacle {
public:
  /// Builds the grid from `mesh` (metres, closed and outward oriented for a meaningful sign), with spacing `cell`
  /// (metres, > 0) and `padding` (metres, >= 3·cell so that the interpolation stencils around the surface stay
  /// inside the grid; negative: the default 4·cell). Cost: O(#nodes · log #triangles), in parallel (oneTBB).
  /// Throws framesim::InputError for a mesh without triangles, bad vertex indices or non-finite vertices,
  /// cell <= 0, padding in [0, 3·cell), or a grid of more than 2^27 nodes.
  MeshObstacle(const geometry::TriangleMesh& mesh, double cell, double padding = -1.0);

  [[nodiscard]] ObstacleKind kind() const override { return ObstacleKind::MESH; }
  [[nodiscard]] SignedDistance rest_distance(const Eigen::Vector3d& x) const override;
  /// The input mesh (`extent` is ignored).
  [[nodiscard]] geometry::TriangleMesh rest_surface(double extent) const override;

  /// Grid spacing, metres.
  [[nodiscard]] double cell() const { return m_cell; }
  /// Number of nodes along x, y and z.
  [[nodiscard]] Eigen::Vector3i node_counts() const { return m_counts; }
  /// Position (metres) of node (0, 0, 0); node (i, j, k) is at origin() + cell()·(i, j, k).
  [[nodiscard]] const Eigen::Vector3d& origin() const { return m_origin; }
  /// Signed distance (metres) stored at node (i, j, k). Precondition (FRAMESIM_CHECK): 0 <= index < node_counts().
  [[nodiscard]] double node_value(const Eigen::Vector3i& index) const;

private:
  /// The interpolant and its derivatives at grid point y (metres), y inside the grid box.
  [[nodiscard]] SignedDistance interpolate(const Eigen::Vector3d& y) const;

  geometry::TriangleMesh m_mesh = {};
  std::vector<double> m_values = {}; ///< node values, x fastest: (i, j, k) at i + n_x (j + n_y k)
  Eigen::Vector3d m_origin = Eigen::Vector3d::Zero();
  Eigen::Vector3i m_counts = Eigen::Vector3i::Zero();
  double m_cell = 0.0;
};

} // namespace framesim::contact

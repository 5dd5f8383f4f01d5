#pragma once
/// The unsigned distance between a point and a triangle, with its exact first and second derivatives (the
/// point–triangle distance of IPC, Li et al. 2020 §4 and its supplement: region classification, then the smooth
/// distance of that region).
#include <Eigen/Core>

namespace framesim::contact {

/// Which feature of the triangle (a, b, c) is closest to the point: the Voronoi regions of the triangle (Ericson,
/// "Real-Time Collision Detection" §5.1.5). A degenerate triangle reports the region of its closest segment.
enum class PointTriangleRegion { FACE, EDGE_AB, EDGE_BC, EDGE_CA, VERTEX_A, VERTEX_B, VERTEX_C };

/// d(p, a, b, c) with its derivatives with respect to the 12 coordinates [p, a, b, c] (3 each, in that order).
struct PointTriangleDistance {
  /// d, metres, >= 0.
  double value = 0.0;
  /// ∂d/∂[p, a, b, c], dimensionless.
  Eigen::Matrix<double, 12, 1> gradient = Eigen::Matrix<double, 12, 1>::Zero();
  /// ∂²d/∂[p, a, b, c]², 1/m, symmetric.
  Eigen::Matrix<double, 12, 12> hessian = Eigen::Matrix<double, 12, 12>::Zero();
  /// The region whose distance was differentiated.
  PointTriangleRegion region = PointTriangleRegion::FACE;
};

/// Unsigned distance between point `p` and triangle (`a`, `b`, `c`) (metres), its gradient (12) and, when
/// `with_hessian`, its Hessian (12×12; left zero otherwise).
///
/// The region is classified first (face interior → point–plane, edge → point–line, vertex → point–point); the
/// squared distance D of that region is a smooth rational function of the 12 coordinates, differentiated exactly
/// with second-order forward-mode dual numbers, and d = √D is taken last: ∇d = ∇D / 2d,
/// ∇²d = ∇²D / 2d − ∇D ∇Dᵀ / 4d³. The result is exact within each region; d is C¹ across region boundaries (its
/// Hessian jumps there), and not differentiable at d = 0, where gradient and Hessian are returned as zero.
/// A degenerate triangle (|(b − a) × (c − a)| <= 1e-12 |b − a| |c − a|, zero area up to round-off) falls back to
/// the closest of its three segments (each a point–line or point–point distance).
[[nodiscard]] PointTriangleDistance point_triangle_distance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                                            const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                                            bool with_hessian = true);

/// The value of point_triangle_distance() only (metres), same region formulas, no derivatives: the fast path of
/// broad phases and continuous collision detection. `region`, when given, receives the region.
[[nodiscard]] double point_triangle_distance_value(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                                   const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                                   PointTriangleRegion* region = nullptr);

} // namespace framesim::contact

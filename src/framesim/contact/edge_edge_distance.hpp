#pragma once
/// Distance between two segments with exact first and second derivatives: the narrow phase of edge–edge contact.
#include <Eigen/Core>

namespace framesim::contact {

/// Where the closest points of segments A = (a0, a1) and B = (b0, b1) lie: both inside (line–line), one
/// endpoint against the other segment's inside (point–line), or two endpoints (point–point).
enum class EdgeEdgeRegion {
  INTERIOR, ///< closest points inside both segments
  A0_B,     ///< a0 against the inside of B
  A1_B,     ///< a1 against the inside of B
  B0_A,     ///< b0 against the inside of A
  B1_A,     ///< b1 against the inside of A
  A0_B0,
  A0_B1,
  A1_B0,
  A1_B1
};

/// d(a0, a1, b0, b1) with its derivatives with respect to the 12 coordinates [a0, a1, b0, b1] (3 each).
struct EdgeEdgeDistance {
  double value = 0.0;                                                            ///< metres, >= 0
  Eigen::Matrix<double, 12, 1> gradient = Eigen::Matrix<double, 12, 1>::Zero();  ///< dimensionless
  Eigen::Matrix<double, 12, 12> hessian = Eigen::Matrix<double, 12, 12>::Zero(); ///< 1/m, symmetric
  EdgeEdgeRegion region = EdgeEdgeRegion::INTERIOR;
};

/// Unsigned distance between segments (a0, a1) and (b0, b1), metres, with its gradient and (when `with_hessian`)
/// Hessian. The region comes from the closest-point parameters (s, t) ∈ [0, 1]² of the two segments (Ericson,
/// Real-Time Collision Detection §5.1.9); its squared distance — ((b0 − a0) · n)² / |n|² with n = (a1 − a0) ×
/// (b1 − b0) inside both, the point–line or point–point formula otherwise — is differentiated exactly by the
/// second-order dual numbers of the point–triangle distance, and d = √D is taken last. Exact within each region;
/// d is C¹ across region boundaries. Segments closer to parallel than |n|² <= 1e-12 |a1 − a0|² |b1 − b0|² never take
/// the line–line formula (their closest points are found at an endpoint), so the derivatives stay finite; near that
/// limit they grow like 1/|n|, which a barrier on d must mollify (IPC's ε×). A zero-length segment is its point.
/// At d = 0 the gradient and Hessian are returned as zero.
[[nodiscard]] EdgeEdgeDistance edge_edge_distance(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1,
                                                  const Eigen::Vector3d& b0, const Eigen::Vector3d& b1,
                                                  bool with_hessian = true);

/// The value of edge_edge_distance() only (metres), the same region formulas; `region`, when given, receives the
/// region.
[[nodiscard]] double edge_edge_distance_value(const Eigen::Vector3d& a0, const Eigen::Vector3d& a1,
                                              const Eigen::Vector3d& b0, const Eigen::Vector3d& b1,
                                              EdgeEdgeRegion* region = nullptr);

} // namespace framesim::contact

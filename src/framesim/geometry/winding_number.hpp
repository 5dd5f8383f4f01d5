#pragma once
/// Generalised winding number of points with respect to a triangle mesh (Jacobson, Kavan & Sorkine-Hornung 2013,
/// "Robust inside-outside segmentation using generalized winding numbers"): w(p) = Σ_t Ω_t(p) / 4π with Ω_t the
/// signed solid angle of triangle t seen from p (van Oosterom & Strackee 1983). w is 1 inside and 0 outside a
/// closed outward-oriented mesh, an integer count of nested or overlapping layers for self-intersecting closed
/// meshes, and degrades smoothly (≈ ½ across a hole) for open meshes and triangle soups, so "w >= ½" is a robust
/// inside test.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "framesim/geometry/triangle_mesh.hpp"

namespace framesim::geometry {

/// Signed solid angle (steradians, in [−2π, 2π]) of triangle (a, b, c) seen from `p`: positive when `p` is on the
/// side the counter-clockwise normal points away from, 0 when p lies in the triangle's plane. van Oosterom &
/// Strackee: tan(Ω/2) = a·(b×c) / (|a||b||c| + (a·b)|c| + (b·c)|a| + (c·a)|b|) with a, b, c relative to p.
[[nodiscard]] double solid_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                 const Eigen::Vector3d& p);

/// Exact generalised winding number of `p` (metres) w.r.t. `mesh`: Σ solid_angle / 4π over all triangles.
/// Cost O(#triangles). Precondition: valid triangle indices.
[[nodiscard]] double winding_number(const TriangleMesh& mesh, const Eigen::Vector3d& p);

/// Fast approximate generalised winding numbers (Barill, Dickson, Schmidt, Levin & Jacobson 2018, "Fast winding
/// numbers for soups and clouds", eq. 9 truncated after the second-order term): a bounding-volume hierarchy over
/// the triangles whose clusters far from the query point p (distance > `accuracy`·cluster radius) contribute
/// their dipole expansion about the area-weighted centroid c, with r = c − p, d = |r|,
///   4π·w_cluster ≈ r·N / d³ + tr(C) / d³ − 3 rᵀC r / d⁵,   N = Σ_t A_t n_t,   C = Σ_t A_t (c_t − c) n_tᵀ,
/// instead of their exact solid angles. Near clusters are summed exactly, so the error is small where w changes
/// fast (at the surface) and the "w >= ½" decision is unaffected in practice; the truncation error falls like
/// (1/accuracy)³ relative to the cluster's contribution.
/// Cost: O(#triangles log #triangles) to build, about O(log #triangles) per query away from the surface.
class WindingNumberTree {
public:
  /// Builds the hierarchy over a copy of `mesh`'s geometry. `accuracy` (β in Barill et al., > 1; 2 is their
  /// default) trades speed for accuracy. Precondition (FRAMESIM_CHECK): valid indices, accuracy > 1.
  explicit WindingNumberTree(const TriangleMesh& mesh, double accuracy = 2.0);

  /// Approximate winding number of `p` (metres).
  [[nodiscard]] double operator()(const Eigen::Vector3d& p) const;

  /// Approximate winding numbers of `points` (#points, metres), in parallel (oneTBB).
  [[nodiscard]] std::vector<double> evaluate(std::span<const Eigen::Vector3d> points) const;

private:
  struct Node {
    Eigen::Vector3d centre = Eigen::Vector3d::Zero(); ///< area-weighted centroid of the cluster
    Eigen::Vector3d normal = Eigen::Vector3d::Zero(); ///< N = Σ area·unit normal = ½ Σ (b − a) × (c − a)
    Eigen::Matrix3d moment = Eigen::Matrix3d::Zero(); ///< C = Σ A_t (c_t − centre) n_tᵀ
    double radius = 0.0;                              ///< max distance from centre to a cluster vertex
    std::int32_t begin = 0;                           ///< first triangle (in m_corners) of the cluster
    std::int32_t end = 0;                             ///< one past the last triangle
    std::int32_t left = -1;                           ///< child nodes, -1 for a leaf
    std::int32_t right = -1;
  };
  std::int32_t build(std::int32_t begin, std::int32_t end, std::vector<Eigen::Vector3d>& centroids);

  std::vector<std::array<Eigen::Vector3d, 3>> m_corners = {}; ///< triangle corners, in tree order
  std::vector<Node> m_nodes = {};
  double m_accuracy = 2.0;
};

} // namespace framesim::geometry

#pragma once
/// The 20-node serendipity hexahedron (quadratic brick) on the reference cube [-1,1]³.
#include <array>

#include <Eigen/Core>

namespace framesim::fem {

/// Number of nodes of the element.
inline constexpr int HEX20_NODES = 20;

/// Natural coordinates ξ_a of the 20 nodes, in CalculiX / Abaqus C3D20 order: corners 0–7
/// (-1,-1,-1), (1,-1,-1), (1,1,-1), (-1,1,-1), (-1,-1,1), (1,-1,1), (1,1,1), (-1,1,1), then the mid-edge nodes
/// 8–19 on the edges 0-1, 1-2, 2-3, 3-0, 4-5, 5-6, 6-7, 7-4, 0-4, 1-5, 2-6, 3-7. Every corner coordinate is ±1;
/// a mid-edge node has exactly one coordinate 0.
const std::array<Eigen::Vector3d, HEX20_NODES>& hex20_node_coordinates();

/// Shape functions N_a(ξ) (dimensionless) at natural coordinates `xi`; entry a belongs to node a of
/// hex20_node_coordinates(). Corners: N = ⅛(1+ξξ_a)(1+ηη_a)(1+ζζ_a)(ξξ_a+ηη_a+ζζ_a−2); mid-edge nodes with
/// ξ_a = 0: N = ¼(1−ξ²)(1+ηη_a)(1+ζζ_a), and likewise for η_a = 0 or ζ_a = 0 (Zienkiewicz, Taylor & Zhu, The Finite
/// Element Method, 7th ed., §6.5). N_a(ξ_b) = δ_ab, Σ N_a = 1, and Σ N_a f(ξ_a) = f(ξ) for every f in the
/// serendipity space span{1, ξ, η, ζ, ξ², η², ζ², ξη, ηζ, ζξ, ξηζ, ξ²η, ξ²ζ, η²ξ, η²ζ, ζ²ξ, ζ²η, ξ²ηζ, ξη²ζ, ξηζ²}.
/// Valid for any ξ (the polynomials extend outside the cube).
Eigen::Matrix<double, HEX20_NODES, 1> hex20_shape_functions(const Eigen::Vector3d& xi);

/// Derivatives ∂N_a/∂ξ_j (dimensionless) at natural coordinates `xi`: row a, column j ∈ {ξ, η, ζ}. Each column
/// sums to zero. The physical gradient is ∇N_a = J⁻ᵀ (∂N_a/∂ξ)ᵀ with J = Σ_a x_a (∂N_a/∂ξ).
Eigen::Matrix<double, HEX20_NODES, 3> hex20_shape_gradients(const Eigen::Vector3d& xi);

/// The element's stiffness matrix under the linear law, for an axis-aligned brick of edge lengths `size` (metres),
/// E = 1 Pa and Poisson ratio ν, by the n×n×n Gauss rule (n = `gauss_points`, 1..4; n >= 3 is exact for the
/// undistorted brick, whose integrand has degree 4 per axis): 60×60, DOF 3a + i is component i of node a, block
/// (a, b) = Σ_g w_g det J (λ g_a g_bᵀ + μ g_b g_aᵀ + μ (g_a · g_b) I) with g_a = ∇N_a, the Hessian of
/// λ (tr ε)²/2 + μ ε:ε. It scales with E; with n >= 3 its null space is the six rigid motions.
Eigen::Matrix<double, 3 * HEX20_NODES, 3 * HEX20_NODES> hex20_unit_stiffness(const Eigen::Vector3d& size, double nu,
                                                                             int gauss_points = 3);

} // namespace framesim::fem

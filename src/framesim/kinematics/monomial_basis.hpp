#pragma once
/// The monomials m(u) a frame's matrix Q multiplies, and their derivatives, one traits struct per frame type.
///
/// These are compile-time policies for the per-sample kernels (fixed-size Eigen types); the global map picks
/// one at run time from FrameType. Each struct provides, for the offset u = p − c (metres):
///   MONOMIALS          M, the number of monomials;
///   monomials(u)       m(u), M-vector (units m, m²);
///   jacobian(u)        ∂m/∂u, M×3, entry (j, a) = ∂m_j/∂u_a;
///   jacobian_derivative(k)  ∂(∂m/∂u)/∂u_k, M×3, entry (j, a) = ∂²m_j/∂u_a∂u_k (constant: m is at most quadratic).
#include <Eigen/Core>

#include "framesim/kinematics/frame_type.hpp"

namespace framesim::kinematics {

/// AFFINE frames: m(u) = u.
struct AffineBasis {
  static constexpr FrameType TYPE = FrameType::AFFINE;
  static constexpr int MONOMIALS = 3;
  using Vector = Eigen::Matrix<double, MONOMIALS, 1>;
  using Jacobian = Eigen::Matrix<double, MONOMIALS, 3>;

  static Vector monomials(const Eigen::Vector3d& u) { return u; }
  static Jacobian jacobian(const Eigen::Vector3d& /*u*/) { return Jacobian::Identity(); }
  static Jacobian jacobian_derivative(int /*k*/) { return Jacobian::Zero(); }
};

/// QUADRATIC frames: m(u) = [x, y, z, x², y², z², xy, yz, xz] with u = (x, y, z) (prior-art §1.1).
struct QuadraticBasis {
  static constexpr FrameType TYPE = FrameType::QUADRATIC;
  static constexpr int MONOMIALS = 9;
  using Vector = Eigen::Matrix<double, MONOMIALS, 1>;
  using Jacobian = Eigen::Matrix<double, MONOMIALS, 3>;

  static Vector monomials(const Eigen::Vector3d& u) {
    const double x = u.x(), y = u.y(), z = u.z();
    Vector m;
    m << x, y, z, x * x, y * y, z * z, x * y, y * z, x * z;
    return m;
  }
  static Jacobian jacobian(const Eigen::Vector3d& u) {
    const double x = u.x(), y = u.y(), z = u.z();
    Jacobian J;
    J << 1, 0, 0,    //
        0, 1, 0,     //
        0, 0, 1,     //
        2 * x, 0, 0, // x²
        0, 2 * y, 0, // y²
        0, 0, 2 * z, // z²
        y, x, 0,     // xy
        0, z, y,     // yz
        z, 0, x;     // xz
    return J;
  }
  static Jacobian jacobian_derivative(int k) {
    Jacobian D = Jacobian::Zero();
    D(3 + k, k) = 2.0; // ∂²(u_k²)/∂u_k²
    // Mixed monomials: xy (row 6) pairs axes 0,1; yz (row 7) pairs 1,2; xz (row 8) pairs 0,2.
    constexpr int PAIRS[3][3] = {{0, 1, 6}, {1, 2, 7}, {0, 2, 8}};
    for (const auto& pair : PAIRS) {
      if (pair[0] == k)
        D(pair[2], pair[1]) = 1.0;
      else if (pair[1] == k)
        D(pair[2], pair[0]) = 1.0;
    }
    return D;
  }
};

/// NODE frames (finite-element nodes): no monomials, x = Σ w_i t_i.
struct NodeBasis {
  static constexpr FrameType TYPE = FrameType::NODE;
  static constexpr int MONOMIALS = 0;
  using Vector = Eigen::Matrix<double, MONOMIALS, 1>;
  using Jacobian = Eigen::Matrix<double, MONOMIALS, 3>;

  static Vector monomials(const Eigen::Vector3d& /*u*/) { return Vector(); }
  static Jacobian jacobian(const Eigen::Vector3d& /*u*/) { return Jacobian(); }
  static Jacobian jacobian_derivative(int /*k*/) { return Jacobian(); }
};

/// Calls `f(Basis{})` with the traits struct of `type` (the one run-time → compile-time switch).
template <class Function>
decltype(auto) with_basis(FrameType type, Function&& f) {
  switch (type) {
  case FrameType::QUADRATIC:
    return f(QuadraticBasis{});
  case FrameType::NODE:
    return f(NodeBasis{});
  case FrameType::AFFINE:
  default:
    return f(AffineBasis{});
  }
}

} // namespace framesim::kinematics

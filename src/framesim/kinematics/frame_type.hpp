#pragma once
/// The kind of control frame, a run-time parameter of the kinematics (docs/design/004-locking-study.md).
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "framesim/core/error.hpp"

namespace framesim::kinematics {

/// How a frame moves the points it influences. Every type maps a point through a 3×(1+M) frame matrix
/// D_i = [t_i | Q_i] acting on the monomials m(p − c_i) of the offset from the frame's rest position c_i:
///
///     x(p) = Σ_i w_i(p) [t_i + Q_i m(p − c_i)]
///
/// AFFINE:    M = 3, m(u) = u, Q_i = A_i (3×3);                      q_i = [t (3), vec(A) (9)],  12 DOFs.
/// QUADRATIC: M = 9, m(u) = [x, y, z, x², y², z², xy, yz, xz] of u;  q_i = [t (3), vec(Q) (27)], 30 DOFs.
/// NODE:      M = 0, no Q: x(p) = Σ_i w_i(p) t_i;                     q_i = [t (3)],               3 DOFs.
///
/// NODE "frames" are the nodes of the reference finite-element mesh (fem/): w_i = N_i are the element shape
/// functions, which reproduce linear fields (Σ N_i c_i = p), so the rest state t_i = c_i gives x = p and F = I.
/// Meshless weights do not, which is why scene files cannot select NODE for frames.
///
/// vec() is row-major (core/tensor_layout.hpp), so q_i = [t, Q row 0, Q row 1, Q row 2]. The rest state is
/// t_i = c_i, Q_i = [I | 0] (Faure et al. 2011 §4; prior-art-sofa-flexible.md §1.1). Both types are linear in
/// q, so their Jacobians are constant. A future RIGID type (q_i = translation + rotation) keeps the same
/// frame-matrix form, with D_i a non-linear function of q_i.
enum class FrameType { AFFINE, QUADRATIC, NODE };

/// Largest number of DOFs of one frame over all frame types (bounds the fixed-capacity Jacobian blocks).
inline constexpr int MAX_FRAME_DOFS = 30;

/// Number M of monomials a frame's matrix Q multiplies: 3 (AFFINE), 9 (QUADRATIC) or 0 (NODE).
constexpr int monomial_count(FrameType type) {
  switch (type) {
  case FrameType::AFFINE:
    return 3;
  case FrameType::QUADRATIC:
    return 9;
  case FrameType::NODE:
    return 0;
  }
  return 3;
}

/// Number of DOFs of one frame, 3·(1 + M): 12 (AFFINE), 30 (QUADRATIC) or 3 (NODE).
constexpr int dof_count(FrameType type) {
  return 3 * (1 + monomial_count(type));
}

/// Lower-case name: "affine", "quadratic" (as written in scene files) or "node".
constexpr std::string_view frame_type_name(FrameType type) {
  switch (type) {
  case FrameType::AFFINE:
    return "affine";
  case FrameType::QUADRATIC:
    return "quadratic";
  case FrameType::NODE:
    return "node";
  }
  return "unknown";
}

/// Parses a frame type name; throws framesim::InputError naming `where` (file and JSON pointer) and the
/// allowed values when `name` is unknown.
inline FrameType frame_type_from_name(std::string_view name, const std::string& where) {
  for (const FrameType type : {FrameType::AFFINE, FrameType::QUADRATIC})
    if (name == frame_type_name(type))
      return type;
  throw InputError(fmt::format("{}: unknown frame type \"{}\" (allowed: \"affine\", \"quadratic\")", where, name));
}

} // namespace framesim::kinematics

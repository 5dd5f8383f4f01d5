#pragma once
/// The constitutive laws framesim knows, and their names in scene files.
#include <span>
#include <string_view>

namespace framesim::constitutive {

/// Which hyperelastic energy density ψ(F) a material uses (docs/design/003-constitutive-parameters.md).
enum class LawKind {
  LINEAR,              ///< small-strain Hooke, ε = sym(F) − I; "linear"
  COROTATIONAL,        ///< Hooke in the rotated frame, R from the rotation-variant SVD; "corotational"
  ST_VENANT_KIRCHHOFF, ///< Hooke on the Green strain ½(FᵀF − I); "st_venant_kirchhoff"
  STABLE_NEO_HOOKEAN,  ///< Smith, de Goes & Kim 2018; "stable_neo_hookean"
  MOONEY_RIVLIN,       ///< compressible two-term Mooney–Rivlin, defined for det F > 0 only; "mooney_rivlin"
};

/// Every LawKind, in declaration order (for "did you mean" lists and typed test sweeps).
std::span<const LawKind> all_law_kinds();

/// The scene-file name of `kind` ("linear", "corotational", ...).
std::string_view to_string(LawKind kind);

} // namespace framesim::constitutive

#pragma once
/// Where each constitutive law is defined: the tests that evaluate laws at inverted F skip the laws that are not.
#include "framesim/constitutive/law_kind.hpp"

namespace framesim::testing {

/// Whether `kind` is defined for inverted F (det F <= 0). Only MOONEY_RIVLIN is not: its isochoric invariants
/// use J^(-2/3), so it returns ψ = +∞ there (see framesim/constitutive/mooney_rivlin.hpp).
inline bool defined_when_inverted(constitutive::LawKind kind) {
  return kind != constitutive::LawKind::MOONEY_RIVLIN;
}

} // namespace framesim::testing

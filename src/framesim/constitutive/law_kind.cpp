// Names of the constitutive laws as they appear in scene files.
#include "framesim/constitutive/law_kind.hpp"

#include <array>

namespace framesim::constitutive {

namespace {
constexpr std::array<LawKind, 5> ALL_KINDS{LawKind::LINEAR, LawKind::COROTATIONAL, LawKind::ST_VENANT_KIRCHHOFF,
                                           LawKind::STABLE_NEO_HOOKEAN, LawKind::MOONEY_RIVLIN};
} // namespace

std::span<const LawKind> all_law_kinds() {
  return ALL_KINDS;
}

std::string_view to_string(LawKind kind) {
  switch (kind) {
  case LawKind::LINEAR:
    return "linear";
  case LawKind::COROTATIONAL:
    return "corotational";
  case LawKind::ST_VENANT_KIRCHHOFF:
    return "st_venant_kirchhoff";
  case LawKind::STABLE_NEO_HOOKEAN:
    return "stable_neo_hookean";
  case LawKind::MOONEY_RIVLIN:
    return "mooney_rivlin";
  }
  return "unknown";
}

} // namespace framesim::constitutive

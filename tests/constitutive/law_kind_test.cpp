#include <set>
#include <span>
#include <string_view>

#include <gtest/gtest.h>

#include "constitutive/law_test_support.hpp"
#include "framesim/constitutive/constitutive_law.hpp"
#include "framesim/constitutive/corotational.hpp"
#include "framesim/constitutive/law_kind.hpp"
#include "framesim/core/parse_name.hpp"

namespace framesim::constitutive {
namespace {

// The scene reader looks a law up by its to_string() name among all_law_kinds() (core/parse_name.hpp); these
// check that every kind is listed once, has a name of its own, is found by that name, and that nothing else is.
TEST(LawKindNames, EveryKindHasItsOwnNameAndIsFoundByIt) {
  const std::span<const LawKind> kinds = all_law_kinds();
  EXPECT_EQ(kinds.size(), 5u);
  std::set<std::string_view> names;
  for (const LawKind kind : kinds) {
    EXPECT_NE(to_string(kind), "unknown");
    EXPECT_TRUE(names.insert(to_string(kind)).second) << to_string(kind);
    LawKind parsed = kind == LawKind::LINEAR ? LawKind::MOONEY_RIVLIN : LawKind::LINEAR;
    ASSERT_TRUE(parse_name<LawKind>(to_string(kind), kinds, parsed)) << to_string(kind);
    EXPECT_EQ(parsed, kind);
  }
  EXPECT_EQ(to_string(LawKind::COROTATIONAL), "corotational");
  EXPECT_EQ(to_string(LawKind::STABLE_NEO_HOOKEAN), "stable_neo_hookean");
}

TEST(LawKindNames, UnknownNameIsRejectedAndLeavesTheOutputAlone) {
  LawKind out = LawKind::MOONEY_RIVLIN;
  EXPECT_FALSE(parse_name<LawKind>("neo_hookean", all_law_kinds(), out));
  EXPECT_FALSE(parse_name<LawKind>("Corotational", all_law_kinds(), out));
  EXPECT_FALSE(parse_name<LawKind>("", all_law_kinds(), out));
  EXPECT_EQ(out, LawKind::MOONEY_RIVLIN);
}

TEST(LawConstitutiveLaw, ValueTypeDispatchesToTheKernel) {
  const ConstitutiveLaw law = ConstitutiveLaw::from_youngs_modulus(LawKind::COROTATIONAL, 1e5, 0.3);
  std::mt19937_64 rng(testing::test_seeds().front());
  const Eigen::Matrix3d F = testing::random_deformation(rng);
  EXPECT_EQ(law.energy_density(F), Corotational::energy_density(F, law.lame));
  EXPECT_EQ(law.first_piola(F), Corotational::first_piola(F, law.lame));
  EXPECT_EQ(law.first_piola_derivative(F, true), Corotational::first_piola_derivative(F, law.lame, true));
  EXPECT_EQ(law.evaluate(F).dPdF, Corotational::evaluate(F, law.lame).dPdF);
}

} // namespace
} // namespace framesim::constitutive

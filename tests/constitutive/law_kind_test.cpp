#include <gtest/gtest.h>

#include "constitutive/law_test_support.hpp"
#include "framesim/constitutive/constitutive_law.hpp"
#include "framesim/constitutive/corotational.hpp"
#include "framesim/constitutive/law_kind.hpp"

namespace framesim::constitutive {
namespace {

TEST(LawKindNames, RoundTrip) {
  for (const LawKind kind : all_law_kinds()) {
    LawKind parsed = LawKind::LINEAR;
    ASSERT_TRUE(parse_law_kind(to_string(kind), parsed)) << to_string(kind);
    EXPECT_EQ(parsed, kind);
  }
  EXPECT_EQ(to_string(LawKind::COROTATIONAL), "corotational");
  EXPECT_EQ(to_string(LawKind::STABLE_NEO_HOOKEAN), "stable_neo_hookean");
}

TEST(LawKindNames, UnknownNameIsRejectedAndLeavesTheOutputAlone) {
  LawKind out = LawKind::MOONEY_RIVLIN;
  EXPECT_FALSE(parse_law_kind("neo_hookean", out));
  EXPECT_FALSE(parse_law_kind("Corotational", out));
  EXPECT_FALSE(parse_law_kind("", out));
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

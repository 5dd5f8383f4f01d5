#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "framesim/constitutive/constitutive_law.hpp"
#include "framesim/constitutive/lame_parameters.hpp"
#include "framesim/core/error.hpp"

namespace framesim::constitutive {
namespace {

TEST(ConstitutiveLame, KnownValues) {
  // ν = 0.25: μ = E/2.5, λ = E·0.25/(1.25·0.5) = E/2.5.
  const LameParameters a = lame_parameters(1e6, 0.25);
  EXPECT_DOUBLE_EQ(a.mu, 4e5);
  EXPECT_DOUBLE_EQ(a.lambda, 4e5);
  const LameParameters b = lame_parameters(2e5, 0.0);
  EXPECT_DOUBLE_EQ(b.mu, 1e5);
  EXPECT_EQ(b.lambda, 0.0);
}

TEST(ConstitutiveLame, RoundTripsThroughYoungsModulusAndPoissonRatio) {
  for (const double nu : {0.0, 0.1, 0.3, 0.45, 0.499}) {
    const LameParameters l = lame_parameters(3.5e7, nu);
    EXPECT_NEAR(l.mu * (3.0 * l.lambda + 2.0 * l.mu) / (l.lambda + l.mu), 3.5e7, 1e-6) << "nu " << nu;
    EXPECT_NEAR(l.lambda / (2.0 * (l.lambda + l.mu)), nu, 1e-14) << "nu " << nu;
  }
}

void expect_input_error(double E, double nu, const std::string& named) {
  try {
    lame_parameters(E, nu);
    ADD_FAILURE() << "no InputError for E = " << E << ", nu = " << nu;
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(named), std::string::npos) << error.what();
  }
}

TEST(ConstitutiveLame, RejectsBadYoungsModulusNamingIt) {
  expect_input_error(0.0, 0.3, "E = 0 Pa");
  expect_input_error(-1e5, 0.3, "E = -100000 Pa");
  expect_input_error(std::numeric_limits<double>::infinity(), 0.3, "E = inf");
  expect_input_error(std::numeric_limits<double>::quiet_NaN(), 0.3, "E = nan");
}

TEST(ConstitutiveLame, RejectsBadPoissonRatioNamingIt) {
  expect_input_error(1e5, 0.5, "nu = 0.5");
  expect_input_error(1e5, 0.7, "nu = 0.7");
  expect_input_error(1e5, -0.1, "nu = -0.1");
  expect_input_error(1e5, std::numeric_limits<double>::quiet_NaN(), "nu = nan");
  EXPECT_THROW(ConstitutiveLaw::from_youngs_modulus(LawKind::COROTATIONAL, 1e5, 0.5), InputError);
}

} // namespace
} // namespace framesim::constitutive

#include <gtest/gtest.h>

#include "framesim/core/error.hpp"

TEST(Check, ThrowsInternalErrorNamingExpressionAndValues) {
  const int value = 7;
  try {
    FRAMESIM_CHECK(value < 3, "value was {}", value);
    FAIL() << "FRAMESIM_CHECK did not throw";
  } catch (const framesim::InternalError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("value < 3"), std::string::npos) << what;
    EXPECT_NE(what.find("value was 7"), std::string::npos) << what;
  }
}

TEST(Check, PassesSilentlyWhenTrue) {
  EXPECT_NO_THROW(FRAMESIM_CHECK(1 + 1 == 2, "arithmetic"));
}

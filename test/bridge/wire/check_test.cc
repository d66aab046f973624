#include "bridge/wire/check.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

namespace hexsim {
namespace {

// GIVEN a false condition WHEN checked THEN the process aborts naming file, line and
// the condition, in every build type (this test runs in the optimised build too).
TEST(CheckDeathTest, FailedCheckAbortsWithFileLineAndCondition) {
  const int two = 2;
  EXPECT_DEATH(HEXSIM_CHECK(two == 3), "check_test.cc:[0-9]+: check failed: two == 3");
  EXPECT_DEATH(HEXSIM_CHECK_MSG(two < 0, "size mismatch"),
               "check failed: two < 0: size mismatch");
}

TEST(CheckTest, PassingCheckDoesNothing) {
  int evaluated = 0;
  HEXSIM_CHECK(++evaluated == 1);
  EXPECT_EQ(evaluated, 1);  // the condition is evaluated exactly once
}

TEST(RequireTest, ThrowsInputErrorWithTheMessageOnlyWhenFalse) {
  int built = 0;
  auto message = [&] {
    ++built;
    return std::string("file.yaml:3: key 'a': bad");
  };
  EXPECT_NO_THROW(HEXSIM_REQUIRE(true, message()));
  EXPECT_EQ(built, 0);
  try {
    HEXSIM_REQUIRE(false, message());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "file.yaml:3: key 'a': bad");
  }
  EXPECT_EQ(built, 1);
}

TEST(RequireTest, InputErrorIsAnInvalidArgument) {
  EXPECT_THROW(throw InputError("x"), std::invalid_argument);
}

// The field helpers: one message shape, "FIELD must be RULE, got VALUE", for every
// parameter struct's validation.
std::string MessageOf(void (*check)()) {
  try {
    check();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RequireFieldTest, PositiveRejectsZeroNegativeNanAndInfinityNamingFieldAndValue) {
  EXPECT_NO_THROW(RequireFinitePositive(1e-300, "P.x"));
  EXPECT_EQ(MessageOf([] { RequireFinitePositive(0.0, "CortexParams.dropout_mean_s"); }),
            "CortexParams.dropout_mean_s must be finite and > 0, got 0");
  EXPECT_EQ(MessageOf([] { RequireFinitePositive(-2.5, "P.x"); }), "P.x must be finite and > 0, got -2.5");
  EXPECT_EQ(MessageOf([] { RequireFinitePositive(std::nan(""), "P.x"); }), "P.x must be finite and > 0, got nan");
  EXPECT_EQ(MessageOf([] { RequireFinitePositive(HUGE_VAL, "P.x"); }), "P.x must be finite and > 0, got inf");
}

TEST(RequireFieldTest, NonNegativeFiniteAndWithin) {
  EXPECT_NO_THROW(RequireFiniteNonNegative(0.0, "P.x"));
  EXPECT_EQ(MessageOf([] { RequireFiniteNonNegative(-1.0, "P.x"); }), "P.x must be finite and >= 0, got -1");
  EXPECT_NO_THROW(RequireFinite(-1e300, "P.x"));
  EXPECT_EQ(MessageOf([] { RequireFinite(-HUGE_VAL, "P.x"); }), "P.x must be finite, got -inf");
  EXPECT_NO_THROW(RequireWithin(1.0, 0.0, 1.0, "P.p"));
  EXPECT_EQ(MessageOf([] { RequireWithin(1.5, 0.0, 1.0, "P.p"); }), "P.p must be within [0, 1], got 1.5");
  EXPECT_EQ(MessageOf([] { RequireWithin(std::nan(""), 0.0, 1.0, "P.p"); }), "P.p must be within [0, 1], got nan");
}

TEST(RequireFieldTest, EachNamesTheFailingEntry) {
  const std::array<double, 3> values = {1.0, 2.0, -3.0};
  EXPECT_NO_THROW(RequireEach(values, "P.v", RequireFinite));
  try {
    RequireEach(values, "P.v", RequireFinitePositive);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "P.v[2] must be finite and > 0, got -3");
  }
}

TEST(RequireFieldTest, ThrowFieldErrorStatesTheRule) {
  EXPECT_EQ(MessageOf([] { ThrowFieldError("LandingParams.sink_m", "at least 0.1", 0.05); }),
            "LandingParams.sink_m must be at least 0.1, got 0.05");
}

}  // namespace
}  // namespace hexsim

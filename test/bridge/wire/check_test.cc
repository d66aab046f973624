#include "bridge/wire/check.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace hexsim

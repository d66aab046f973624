// Tests of `hexsim test` (sim/app/test_command.cc): its options, their checks, and the
// path of the running executable that the suite starts its runs with.
#include "sim/app/test_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "sim/app/runner.h"
#include "test/sim/app/parse_args.h"

namespace hexsim::app {
namespace {

using ::testing::HasSubstr;
using testing::ParseSubcommand;

const std::string kRegression = HEXSIM_SOURCE_DIR "/scenarios/regression";
const std::string kHover = HEXSIM_SOURCE_DIR "/scenarios/regression/hover.yaml";

TEST(TestCommandTest, ParsesPathsAndDefaults) {
  SuiteOptions o;
  ASSERT_EQ(ParseSubcommand(SetupTest, {"test", kRegression, kHover}, &o).exit_code, 0);
  EXPECT_EQ(o.paths, (std::vector<std::string>{kRegression, kHover}));
  EXPECT_EQ(o.out_dir, "runs/test");
  EXPECT_EQ(o.junit_path, "");
  EXPECT_FALSE(o.update_golden);
  EXPECT_EQ(o.jobs, 1);
  EXPECT_EQ(o.fsw_path, "");
  // The suite runs each scenario with this very executable.
  EXPECT_EQ(o.hexsim_path, SelfExecutablePath());
  EXPECT_FALSE(o.hexsim_path.empty());
}

TEST(TestCommandTest, ParsesEveryOption) {
  SuiteOptions o;
  const std::string fsw = SelfExecutablePath();  // any existing file
  const auto r = ParseSubcommand(SetupTest,
                                 {"test", kRegression, "--out", "o", "--junit", "j.xml", "--update-golden",
                                  "-j", "4", "--fsw", fsw},
                                 &o);
  ASSERT_EQ(r.exit_code, 0) << r.message;
  EXPECT_EQ(o.out_dir, "o");
  EXPECT_EQ(o.junit_path, "j.xml");
  EXPECT_TRUE(o.update_golden);
  EXPECT_EQ(o.jobs, 4);
  EXPECT_EQ(o.fsw_path, fsw);
  SuiteOptions p;
  ASSERT_EQ(ParseSubcommand(SetupTest, {"test", kHover, "--jobs", "64"}, &p).exit_code, 0);
  EXPECT_EQ(p.jobs, 64);
}

TEST(TestCommandTest, ChecksNameTheOption) {
  struct Case {
    std::vector<std::string> args;
    const char* message;
  };
  const Case cases[] = {
      {{"test"}, "paths is required"},
      {{"test", "/no/such/folder"}, "/no/such/folder"},
      {{"test", kRegression, "--jobs", "0"}, "--jobs"},
      {{"test", kRegression, "--jobs", "65"}, "--jobs"},
      {{"test", kRegression, "--fsw", "/no/such/hexfsw"}, "--fsw"},
      {{"test", kRegression, "--no-such-flag"}, "--no-such-flag"},
  };
  for (const Case& c : cases) {
    SuiteOptions o;
    const auto r = ParseSubcommand(SetupTest, c.args, &o);
    EXPECT_NE(r.exit_code, 0) << c.message;
    EXPECT_THAT(r.message, HasSubstr(c.message));
  }
}

}  // namespace
}  // namespace hexsim::app

// Tests of `hexsim run` (sim/app/run_command.cc): its options and their checks, and
// bad scenario input ending with exit code 2 and a message before any flight.
#include "sim/app/run_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sim/app/runner.h"
#include "test/sim/app/parse_args.h"
#include "test/scratch_dir.h"

namespace hexsim::app {
namespace {

using ::testing::HasSubstr;
using testing::ParseSubcommand;

const std::string kHover = HEXSIM_SOURCE_DIR "/scenarios/regression/hover.yaml";

TEST(RunCommandTest, ParsesScenarioOutAndDefaults) {
  RunOptions o;
  ASSERT_EQ(ParseSubcommand(SetupRun, {"run", kHover, "--out", "runs/x"}, &o).exit_code, 0);
  EXPECT_EQ(o.scenario_path, kHover);
  EXPECT_EQ(o.out_dir, "runs/x");
  EXPECT_EQ(o.seed, -1);  // the scenario's own seed
  EXPECT_DOUBLE_EQ(o.timeout_s, 10.0);
  EXPECT_FALSE(o.realtime);
  EXPECT_FALSE(o.video);
  EXPECT_FALSE(o.report);
  EXPECT_FALSE(o.quiet);
  EXPECT_TRUE(o.set.empty());
  EXPECT_EQ(o.fsw_path, "");
  EXPECT_EQ(o.video_flags.fps, 0.0);
}

TEST(RunCommandTest, ParsesEveryOption) {
  RunOptions o;
  const std::string fsw_config = HEXSIM_SOURCE_DIR "/fsw/config/default.yaml";
  const std::string model = HEXSIM_SOURCE_DIR "/models/mocap_room.xml";
  const auto r = ParseSubcommand(
      SetupRun,
      {"run", kHover, "--out", "d", "--realtime", "--seed", "17", "--set", "duration_s=2", "--set",
       "rc.arm_s=0.25", "--fsw-config", fsw_config, "--model", model, "--timeout", "2.5", "--video", "--fps",
       "15", "--size", "320x240", "--view", "top", "--report", "--quiet"},
      &o);
  ASSERT_EQ(r.exit_code, 0) << r.message;
  EXPECT_TRUE(o.realtime);
  EXPECT_EQ(o.seed, 17);
  EXPECT_EQ(o.set, (std::vector<std::string>{"duration_s=2", "rc.arm_s=0.25"}));  // in order
  EXPECT_EQ(o.fsw_config_path, fsw_config);
  EXPECT_EQ(o.model_path, model);
  EXPECT_DOUBLE_EQ(o.timeout_s, 2.5);
  EXPECT_TRUE(o.video);
  EXPECT_DOUBLE_EQ(o.video_flags.fps, 15.0);
  EXPECT_EQ(o.video_flags.size, "320x240");
  EXPECT_EQ(o.video_flags.view, "top");
  EXPECT_TRUE(o.report);
  EXPECT_TRUE(o.quiet);
}

TEST(RunCommandTest, ChecksNameTheOption) {
  struct Case {
    std::vector<std::string> args;
    const char* message;
  };
  const Case cases[] = {
      {{"run", kHover}, "--out is required"},
      {{"run", "--out", "d"}, "scenario is required"},
      {{"run", "/no/such/scenario.yaml", "--out", "d"}, "/no/such/scenario.yaml"},
      {{"run", kHover, "--out", "d", "--seed", "-1"}, "--seed"},
      {{"run", kHover, "--out", "d", "--timeout", "0"}, "--timeout"},
      {{"run", kHover, "--out", "d", "--fps", "500"}, "--fps"},
      {{"run", kHover, "--out", "d", "--fsw", "/no/such/hexfsw"}, "--fsw"},
      {{"run", kHover, "--out", "d", "--fsw-config", "/no/such/fsw.yaml"}, "--fsw-config"},
      {{"run", kHover, "--out", "d", "--model", "/no/such/room.xml"}, "--model"},
      {{"run", kHover, "--out", "d", "--no-such-flag"}, "--no-such-flag"},
  };
  for (const Case& c : cases) {
    RunOptions o;
    const auto r = ParseSubcommand(SetupRun, c.args, &o);
    EXPECT_NE(r.exit_code, 0) << c.message;
    EXPECT_THAT(r.message, HasSubstr(c.message));
  }
}

TEST(RunCommandTest, ABadOverrideIsBadInputNamingTheKey) {
  RunOptions o;
  o.scenario_path = kHover;
  o.out_dir = scratch::Path("run_command_test", "run");
  o.set = {"rc.no_such_key=1"};
  ::testing::internal::CaptureStderr();
  const int code = RunRun(o);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, kRunBadInput);
  EXPECT_THAT(err, HasSubstr("hexsim run: "));
  EXPECT_THAT(err, HasSubstr("rc.no_such_key")) << err;
}

TEST(RunCommandTest, AMalformedScenarioIsBadInputNamingTheFile) {
  const std::string path = scratch::Path("run_command_test", "bad.yaml");
  std::ofstream(path) << "name: bad\nduration_s: [1, 2\n";
  RunOptions o;
  o.scenario_path = path;
  o.out_dir = path + ".out";
  ::testing::internal::CaptureStderr();
  const int code = RunRun(o);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, kRunBadInput);
  EXPECT_THAT(err, HasSubstr(path)) << err;
}

TEST(RunCommandTest, AFlightSoftwareConfigWithAMistakeIsBadInputBeforeAnyFlight) {
  // GIVEN --fsw-config files with a syntax error and with a misspelt key
  const std::string syntax = scratch::Path("run_command_test", "syntax.fsw.yaml");
  std::ofstream(syntax) << "estimator:\n  q_pos: [1, 2\n";
  const std::string key = scratch::Path("run_command_test", "key.fsw.yaml");
  std::ofstream(key) << "estimatr:\n  x: 1\n";
  for (const auto& [path, message] : {std::pair{syntax, syntax + ":3: YAML syntax error"},
                                      std::pair{key, key + ":1: key 'estimatr': unknown key"}}) {
    RunOptions o;
    o.scenario_path = kHover;
    o.fsw_config_path = path;
    o.out_dir = path + ".out";
    // WHEN a run starts with one
    ::testing::internal::CaptureStderr();
    const int code = RunRun(o);
    const std::string err = ::testing::internal::GetCapturedStderr();
    // THEN it is exit code 2 naming the file, line and problem, and nothing flew
    EXPECT_EQ(code, kRunBadInput) << err;
    EXPECT_THAT(err, HasSubstr("hexsim run: " + message)) << err;
    EXPECT_FALSE(std::filesystem::exists(o.out_dir + "/estimate.csv"));
  }
}

}  // namespace
}  // namespace hexsim::app

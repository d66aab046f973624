// Tests of `hexsim bench` (sim/app/bench_command.cc): its options and their checks, and
// a bad scenario ending with exit code 2 and a message naming it before any flight.
#include "sim/app/bench_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "test/sim/app/parse_args.h"
#include "test/scratch_dir.h"

namespace hexsim::app {
namespace {

using ::testing::HasSubstr;
using testing::ParseSubcommand;

TEST(BenchCommandTest, ParsesOptionsAndDefaults) {
  BenchOptions d;
  ASSERT_EQ(ParseSubcommand(SetupBench, {"bench"}, &d).exit_code, 0);
  EXPECT_EQ(d.scenario_path, "");  // the bench hover
  EXPECT_DOUBLE_EQ(d.duration_s, 60.0);
  EXPECT_EQ(d.out_dir, "runs/bench");
  EXPECT_FALSE(d.video);
  const std::string hover = HEXSIM_SOURCE_DIR "/scenarios/bench/hover.yaml";
  BenchOptions o;
  const auto r =
      ParseSubcommand(SetupBench, {"bench", "--scenario", hover, "--duration", "1.5", "--out", "b", "--video"}, &o);
  ASSERT_EQ(r.exit_code, 0) << r.message;
  EXPECT_EQ(o.scenario_path, hover);
  EXPECT_DOUBLE_EQ(o.duration_s, 1.5);
  EXPECT_EQ(o.out_dir, "b");
  EXPECT_TRUE(o.video);
}

TEST(BenchCommandTest, ChecksNameTheOption) {
  struct Case {
    std::vector<std::string> args;
    const char* message;
  };
  const Case cases[] = {
      {{"bench", "--duration", "0"}, "--duration"},
      {{"bench", "--duration", "-5"}, "--duration"},
      {{"bench", "--scenario", "/no/such/bench.yaml"}, "--scenario"},
      {{"bench", "--no-such-flag"}, "--no-such-flag"},
  };
  for (const Case& c : cases) {
    BenchOptions o;
    const auto r = ParseSubcommand(SetupBench, c.args, &o);
    EXPECT_NE(r.exit_code, 0) << c.message;
    EXPECT_THAT(r.message, HasSubstr(c.message));
  }
}

TEST(BenchCommandTest, ABadScenarioIsExitCode2NamingTheFile) {
  const std::string path =
      scratch::Path("bench_command_test", "bad.yaml");
  std::ofstream(path) << "name: bench\nno_such_key: 1\n";
  BenchOptions o;
  o.scenario_path = path;
  o.duration_s = 1.0;
  o.out_dir = path + ".out";
  ::testing::internal::CaptureStderr();
  const int code = RunBench(o);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 2);
  EXPECT_THAT(err, HasSubstr("hexsim bench: " + path));
  EXPECT_THAT(err, HasSubstr("no_such_key"));
  EXPECT_FALSE(std::filesystem::exists(o.out_dir));  // nothing flown
}

}  // namespace
}  // namespace hexsim::app

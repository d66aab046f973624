// Tests of `hexsim report` (sim/app/report_command.cc): exactly one of RUN_DIR and
// --compare A B, the command line it gives the report tool, and the tool's exit code
// passed on.
#include "sim/app/report_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "test/sim/app/parse_args.h"
#include "test/scratch_dir.h"

namespace hexsim::app {
namespace {

using ::testing::HasSubstr;
using testing::ParseSubcommand;

std::string TempPath(const std::string& name) {
  return scratch::Path("report_command_test", name);
}

std::string Dir(const std::string& name) {
  const std::string dir = TempPath(name);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A stand-in report tool, run as `/bin/sh SCRIPT ARGS...`: it writes its arguments,
// one a line, to `args_path` and exits with `exit_code`.
std::string FakeReportScript(const std::string& args_path, int exit_code) {
  const std::string path = TempPath("fake_report.sh");
  std::ofstream(path) << "for a in \"$@\"; do echo \"$a\"; done > '" << args_path << "'\nexit " << exit_code
                      << "\n";
  return path;
}

TEST(ReportCommandTest, ParsesARunDirectoryOrAComparison) {
  const std::string a = Dir("a"), b = Dir("b");
  ReportOptions one;
  ASSERT_EQ(ParseSubcommand(SetupReport, {"report", a, "--out", "r.html"}, &one).exit_code, 0);
  EXPECT_EQ(one.run_dir, a);
  EXPECT_TRUE(one.compare.empty());
  EXPECT_EQ(one.out, "r.html");
  EXPECT_EQ(one.python, "/usr/bin/python3");
  EXPECT_EQ(one.script, "");
  ReportOptions two;
  const auto r = ParseSubcommand(SetupReport, {"report", "--compare", a, b, "--python", "/bin/sh"}, &two);
  ASSERT_EQ(r.exit_code, 0) << r.message;
  EXPECT_EQ(two.run_dir, "");
  EXPECT_EQ(two.compare, (std::vector<std::string>{a, b}));
  EXPECT_EQ(two.python, "/bin/sh");
}

TEST(ReportCommandTest, NeedsExactlyOneOfRunDirAndCompare) {
  const std::string a = Dir("a"), b = Dir("b");
  struct Case {
    std::vector<std::string> args;
    const char* message;
  };
  const Case cases[] = {
      {{"report"}, "give either RUN_DIR or --compare RUN_A RUN_B"},
      {{"report", a, "--compare", a, b}, "give either RUN_DIR or --compare RUN_A RUN_B"},
      {{"report", "--compare", a}, "--compare"},
      {{"report", "--compare", a, "/no/such/run"}, "/no/such/run"},
      {{"report", "/no/such/run"}, "/no/such/run"},
      {{"report", a, "--no-such-flag"}, "--no-such-flag"},
  };
  for (const Case& c : cases) {
    ReportOptions o;
    const auto r = ParseSubcommand(SetupReport, c.args, &o);
    EXPECT_NE(r.exit_code, 0) << c.message;
    EXPECT_THAT(r.message, HasSubstr(c.message));
  }
}

TEST(ReportCommandTest, GivesTheToolTheRunDirectoryAndOutAndReturnsItsExitCode) {
  const std::string args_path = TempPath("args_run.txt");
  ReportOptions o;
  o.run_dir = "RUN";
  o.out = "OUT.html";
  o.python = "/bin/sh";
  o.script = FakeReportScript(args_path, 7);
  EXPECT_EQ(RunReport(o), 7);
  EXPECT_EQ(ReadFile(args_path), "RUN\n--out\nOUT.html\n");
}

TEST(ReportCommandTest, GivesTheToolBothRunsOfAComparison) {
  const std::string args_path = TempPath("args_compare.txt");
  ReportOptions o;
  o.compare = {"A", "B"};
  o.python = "/bin/sh";
  o.script = FakeReportScript(args_path, 0);
  EXPECT_EQ(RunReport(o), 0);
  EXPECT_EQ(ReadFile(args_path), "--compare\nA\nB\n");
}

TEST(ReportCommandTest, AnInterpreterThatCannotRunIsExitCode2NamingIt) {
  ReportOptions o;
  o.run_dir = Dir("a");
  o.python = "/no/such/python3";
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(RunReport(o), 2);
  EXPECT_THAT(::testing::internal::GetCapturedStderr(), HasSubstr("cannot run '/no/such/python3'"));
}

TEST(ReportCommandTest, TheDefaultScriptIsTheSourceTreesFlightReport) {
  const std::string script = DefaultReportScript();
  EXPECT_THAT(script, ::testing::EndsWith("/tools/flight_report.py"));
  EXPECT_TRUE(std::filesystem::exists(script)) << script;
}

}  // namespace
}  // namespace hexsim::app

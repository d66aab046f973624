// Tests of `hexsim fc-emulator`: option parsing (exactly one of --pty / --device),
// a clear error naming a missing device, and a short real-time run on a pty.
#include "sim/app/fc_emulator_command.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace hexsim::app {
namespace {

// Parses `args` (after the program name) into options; returns the CLI11 exit code.
int Parse(std::vector<std::string> args, FcEmulatorOptions* o) {
  CLI::App app{"test"};
  app.require_subcommand(1);
  SetupFcEmulator(app, o);
  std::vector<const char*> argv = {"hexsim"};
  for (const std::string& a : args) argv.push_back(a.c_str());
  try {
    app.parse(static_cast<int>(argv.size()), const_cast<char**>(argv.data()));
  } catch (const CLI::ParseError& e) {
    return e.get_exit_code();
  }
  return 0;
}

TEST(FcEmulatorCommandTest, ParsesPtyAndOptions) {
  FcEmulatorOptions o;
  ASSERT_EQ(Parse({"fc-emulator", "--pty", "--duration", "2.5", "--throttle", "180", "--seed", "9"}, &o), 0);
  EXPECT_TRUE(o.pty);
  EXPECT_DOUBLE_EQ(o.duration_s, 2.5);
  EXPECT_DOUBLE_EQ(o.throttle_unit, 180.0);
  EXPECT_EQ(o.seed, 9u);
}

TEST(FcEmulatorCommandTest, NeedsExactlyOneOfPtyAndDevice) {
  FcEmulatorOptions a, b, c;
  EXPECT_NE(Parse({"fc-emulator"}, &a), 0);
  EXPECT_NE(Parse({"fc-emulator", "--pty", "--device", "/dev/ttyUSB0"}, &b), 0);
  EXPECT_NE(Parse({"fc-emulator", "--pty", "--throttle", "300"}, &c), 0);
}

TEST(FcEmulatorCommandTest, MissingDeviceIsAClearErrorWithExitCode2) {
  FcEmulatorOptions o;
  o.device_path = "/dev/hexsim-no-such-tty";
  o.duration_s = 0.1;
  testing::internal::CaptureStderr();
  const int code = RunFcEmulator(o);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find("/dev/hexsim-no-such-tty"), std::string::npos) << err;
}

TEST(FcEmulatorCommandTest, RunsInRealTimeOnAPtyAndPrintsItsPath) {
  FcEmulatorOptions o;
  o.pty = true;
  o.duration_s = 0.3;
  o.noise_free = true;
  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  const int code = RunFcEmulator(o);
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 0) << err;
  EXPECT_EQ(out.rfind("pty: /dev/pts/", 0), 0u) << out;
  EXPECT_NE(err.find("t=0.3 s"), std::string::npos) << err;  // final status line
}

}  // namespace
}  // namespace hexsim::app

// Tests of `hexsim fc-emulator`: option parsing and checks (exactly one of --pty /
// --device, each range check naming its option), clear errors naming a missing device
// or a bad baud rate, and a short real-time run on a pty.
#include "sim/app/fc_emulator_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "test/sim/app/parse_args.h"

namespace hexsim::app {
namespace {

using ::testing::HasSubstr;
using testing::ParseSubcommand;

// Parses `args` (after the program name) into options; returns the CLI11 exit code.
int Parse(const std::vector<std::string>& args, FcEmulatorOptions* o) {
  return ParseSubcommand(SetupFcEmulator, args, o).exit_code;
}

TEST(FcEmulatorCommandTest, ParsesPtyAndOptions) {
  FcEmulatorOptions o;
  ASSERT_EQ(Parse({"fc-emulator", "--pty", "--duration", "2.5", "--throttle", "180", "--seed", "9"}, &o), 0);
  EXPECT_TRUE(o.pty);
  EXPECT_DOUBLE_EQ(o.duration_s, 2.5);
  EXPECT_DOUBLE_EQ(o.throttle_unit, 180.0);
  EXPECT_EQ(o.seed, 9u);
}

TEST(FcEmulatorCommandTest, DefaultsAreThoseOfTheStockBoardAndItsRcScript) {
  FcEmulatorOptions o;
  ASSERT_EQ(Parse({"fc-emulator", "--device", "/dev/ttyS0"}, &o), 0);
  EXPECT_FALSE(o.pty);
  EXPECT_EQ(o.device_path, "/dev/ttyS0");
  EXPECT_EQ(o.baud, 57600);
  EXPECT_EQ(o.seed, 1u);
  EXPECT_DOUBLE_EQ(o.duration_s, 0.0);  // until SIGINT/SIGTERM
  EXPECT_DOUBLE_EQ(o.arm_time_s, 1.0);
  EXPECT_DOUBLE_EQ(o.throttle_unit, 200.0);
  EXPECT_FALSE(o.external_switch_off);
  EXPECT_FALSE(o.noise_free);
  EXPECT_EQ(o.mocap_url, "");  // no pose stream
  EXPECT_DOUBLE_EQ(o.mocap_rate_hz, 200.0);
  EXPECT_DOUBLE_EQ(o.answer_deadline_s, 0.05);
}

TEST(FcEmulatorCommandTest, ChecksNameTheOption) {
  struct Case {
    std::vector<std::string> args;
    const char* message;
  };
  const Case cases[] = {
      {{"fc-emulator"}, "fc-emulator needs --pty or --device PATH"},
      {{"fc-emulator", "--pty", "--device", "/dev/ttyS0"}, "excludes"},
      {{"fc-emulator", "--pty", "--duration", "-1"}, "--duration"},
      {{"fc-emulator", "--pty", "--arm-time", "-0.5"}, "--arm-time"},
      {{"fc-emulator", "--pty", "--throttle", "256"}, "--throttle"},
      {{"fc-emulator", "--pty", "--status-interval", "-1"}, "--status-interval"},
      {{"fc-emulator", "--pty", "--mocap-rate", "1001"}, "--mocap-rate"},
      {{"fc-emulator", "--pty", "--answer-deadline", "0"}, "--answer-deadline"},
      {{"fc-emulator", "--pty", "--model", "/no/such/room.xml"}, "--model"},
      {{"fc-emulator", "--pty", "--no-such-flag"}, "--no-such-flag"},
  };
  for (const Case& c : cases) {
    FcEmulatorOptions o;
    const auto r = ParseSubcommand(SetupFcEmulator, c.args, &o);
    EXPECT_NE(r.exit_code, 0) << c.message;
    EXPECT_THAT(r.message, HasSubstr(c.message));
  }
}

TEST(FcEmulatorCommandTest, MissingDeviceIsAClearErrorWithExitCode2) {
  FcEmulatorOptions o;
  o.device_path = "/dev/hexsim-no-such-tty";
  o.duration_s = 0.1;
  ::testing::internal::CaptureStderr();
  const int code = RunFcEmulator(o);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 2);
  EXPECT_NE(err.find("/dev/hexsim-no-such-tty"), std::string::npos) << err;
}

TEST(FcEmulatorCommandTest, ANonStandardBaudIsExitCode2NamingIt) {
  FcEmulatorOptions o;
  o.pty = true;
  o.baud = 12345;
  o.duration_s = 0.1;
  ::testing::internal::CaptureStderr();
  const int code = RunFcEmulator(o);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 2);
  EXPECT_THAT(err, HasSubstr("baud 12345 is not a standard serial rate"));
}

TEST(FcEmulatorCommandTest, RunsInRealTimeOnAPtyAndPrintsItsPath) {
  FcEmulatorOptions o;
  o.pty = true;
  o.duration_s = 0.3;
  o.noise_free = true;
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int code = RunFcEmulator(o);
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 0) << err;
  EXPECT_EQ(out.rfind("pty: /dev/pts/", 0), 0u) << out;
  EXPECT_NE(err.find("t=0.3 s"), std::string::npos) << err;  // final status line
}

}  // namespace
}  // namespace hexsim::app

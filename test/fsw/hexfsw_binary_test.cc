// Tests of the built hexfsw executable (fsw/main.cc): it links no simulator code, and
// bad input or a missing device gives a clear message and the documented exit code.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sim/app/child_process.h"
#include "test/scratch_dir.h"

namespace hexsim::fsw {
namespace {

using ::testing::HasSubstr;

const std::string kHexfsw = std::string(HEXSIM_BIN_DIR) + "/hexfsw";
const std::string kDefaultConfig = std::string(HEXSIM_SOURCE_DIR) + "/fsw/config/default.yaml";

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Runs `argv` to completion, for at most `timeout_ms` of wall clock (then it is
// killed), with its output in files of a fresh directory; returns its exit code (128 +
// the signal when one ended it) and what it printed in `*out` and `*err` when given.
int RunToCompletion(const std::vector<std::string>& argv, int timeout_ms, std::string* out = nullptr,
                    std::string* err = nullptr) {
  const std::string dir = scratch::NewDir("hexfsw_binary_test");
  app::ChildExit exit;
  {
    app::ChildProcess child(argv, dir + "/stdout", dir + "/stderr");
    if (!child.Wait(timeout_ms * 1e-3, &exit)) {
      ADD_FAILURE() << argv[0] << " still runs after " << timeout_ms << " ms";
      exit = child.Terminate(SIGKILL, 1.0);
    }
  }
  if (out) *out = ReadFile(dir + "/stdout");
  if (err) *err = ReadFile(dir + "/stderr");
  return exit.exited ? exit.code : 128 + exit.signal;
}

// Runs a shell command and returns its stdout.
std::string Shell(const std::string& command) {
  std::string out;
  const int code = RunToCompletion({"/bin/sh", "-c", command}, 60000, &out);
  EXPECT_EQ(code, 0) << command;
  return out;
}

TEST(HexfswBinaryTest, LinksNoSimulatorLibraryOrSymbol) {
  ASSERT_EQ(access(kHexfsw.c_str(), X_OK), 0) << kHexfsw;
  // The shared libraries it needs: none of MuJoCo, OSMesa, GL.
  const std::string needed = Shell("readelf -d '" + kHexfsw + "' | grep NEEDED");
  EXPECT_THAT(needed, HasSubstr("libyaml-cpp"));  // the check sees the real list
  for (const char* forbidden : {"mujoco", "OSMesa", "libGL", "glfw", "hexsim_core"}) {
    EXPECT_EQ(needed.find(forbidden), std::string::npos) << forbidden << " in\n" << needed;
  }
  // No symbol of the simulator core (namespace hexsim::sim), of MuJoCo or of OSMesa.
  const std::string symbols = Shell("nm -C '" + kHexfsw + "'");
  EXPECT_THAT(symbols, HasSubstr("hexsim::fsw::Estimator"));  // the check sees real symbols
  for (const char* forbidden : {"hexsim::sim::", "hexsim::flightctrl::", "hexsim::groundstation::",
                                "hexsim::render::", " mj_", " mjr_", " mjv_", "OSMesa"}) {
    EXPECT_EQ(symbols.find(forbidden), std::string::npos) << forbidden;
  }
}

TEST(HexfswBinaryTest, HelpExitsZero) {
  std::string out;
  EXPECT_EQ(RunToCompletion({kHexfsw, "--help"}, 10000, &out), 0);
  EXPECT_THAT(out, HasSubstr("--serial"));
  EXPECT_THAT(out, HasSubstr("--clock"));
}

TEST(HexfswBinaryTest, ConfigErrorsExitTwoNamingKeyAndLine) {
  const std::string dir = scratch::NewDir("hexfsw_binary_test");
  struct Case {
    const char* yaml;
    const char* message;
  };
  const Case cases[] = {
      {"vehicle:\n  mass_kg: 2.0\n  masss_kg: 2.0\n", ".yaml:3: key 'vehicle.masss_kg': unknown key"},
      {"serial:\n  debug_interval_10ms: fast\n", ".yaml:2: key 'serial.debug_interval_10ms': expected an integer"},
      {"failsafe:\n\n  d_frame_silence_s: 3\n", ".yaml:3: key 'failsafe.d_frame_silence_s': value 3.0 is outside"},
  };
  int i = 0;
  for (const Case& c : cases) {
    const std::string stem = dir + "/bad" + std::to_string(i++);
    const std::string path = stem + ".yaml";
    std::ofstream(path) << c.yaml;
    std::string err;
    const int code = RunToCompletion({kHexfsw, "--serial", "/dev/null", "--gs", "tcp://127.0.0.1:0",
                                      "--config", path, "--log", dir + "/log"},
                                     10000, nullptr, &err);
    EXPECT_EQ(code, 2) << c.yaml;
    EXPECT_THAT(err, HasSubstr(stem + c.message));
  }
  // A bad --set override is bad input too.
  std::string err;
  EXPECT_EQ(RunToCompletion({kHexfsw, "--serial", "/dev/null", "--gs", "tcp://127.0.0.1:0", "--config",
                             kDefaultConfig, "--log", dir + "/log", "--set", "camera.mode=sometimes"},
                            10000, nullptr, &err),
            2);
  EXPECT_THAT(err, HasSubstr("--set camera.mode=sometimes: key 'camera.mode': expected one of {push, trigger}"));
}

TEST(HexfswBinaryTest, BadFlagsExitTwo) {
  const std::string dir = scratch::NewDir("hexfsw_binary_test");
  const std::vector<std::string> base = {kHexfsw, "--serial", "/dev/null", "--config", kDefaultConfig,
                                         "--log", dir};
  std::string err;
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> argv = base;
    argv.insert(argv.end(), extra.begin(), extra.end());
    err.clear();
    return RunToCompletion(argv, 10000, nullptr, &err);
  };
  EXPECT_EQ(with({"--gs", "tcp://127.0.0.1:0", "--baud", "12345"}), 2);
  EXPECT_THAT(err, HasSubstr("not a standard baud rate: 12345"));
  EXPECT_EQ(with({"--gs", "tcp://127.0.0.1:0", "--clock", "wallclock"}), 2);
  EXPECT_THAT(err, HasSubstr("wallclock"));
  EXPECT_EQ(with({"--gs", "serial://nowhere"}), 2);
  EXPECT_THAT(err, HasSubstr("serial://nowhere"));
  EXPECT_EQ(with({}), 2);  // --gs is required
  EXPECT_THAT(err, HasSubstr("--gs"));
}

TEST(HexfswBinaryTest, MissingDeviceOrClockFileExitsThree) {
  const std::string dir = scratch::NewDir("hexfsw_binary_test");
  std::string out, err;
  EXPECT_EQ(RunToCompletion({kHexfsw, "--serial", "/dev/ttyHEXFSW_MISSING", "--gs", "tcp://127.0.0.1:0",
                             "--config", kDefaultConfig, "--log", dir},
                            10000, &out, &err),
            3);
  EXPECT_THAT(err, HasSubstr("/dev/ttyHEXFSW_MISSING"));
  // The effective configuration and the Ground Station port came before the failure.
  EXPECT_THAT(out, HasSubstr("gs listening on tcp://127.0.0.1:"));
  EXPECT_THAT(out, HasSubstr("mass_kg: 2.0"));
  std::ifstream effective(dir + "/fsw.yaml");
  EXPECT_TRUE(effective.good());
  EXPECT_EQ(RunToCompletion({kHexfsw, "--serial", "/dev/null", "--gs", "tcp://127.0.0.1:0", "--config",
                             kDefaultConfig, "--log", dir, "--clock", "sim:" + dir + "/no_clock"},
                            10000, nullptr, &err),
            3);
  EXPECT_THAT(err, HasSubstr(dir + "/no_clock"));
}

}  // namespace
}  // namespace hexsim::fsw

// Flights through a MoCap outage that must end well (scenarios/failsafe/): the real
// hexsim and hexfsw executables fly each scenario; the test reads the mode changes
// from hexfsw's events.log and the end of the flight from truth.csv. An outage that
// the camera comes back from within failsafe.camera_lost_land_s resumes the plan and
// completes it (its own land segment); a longer one ends in a failsafe landing.
// (The circle's 6 s outage is in scenarios/faults/: dead reckoning from the turn does
// not yet hold the vehicle well enough for its landing.)
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "sim/app/child_process.h"
#include "sim/app/csv_table.h"
#include "test/sim/app/scratch_files.h"

namespace hexsim::app {
namespace {

using testing::ReadBytes;

const std::string kHexsim = HEXSIM_BIN_DIR "/hexsim";

// The modes of events.log's "flight: mode A -> B" lines: A of the first, then each B.
std::vector<std::string> ModesFromEvents(const std::string& events) {
  std::vector<std::string> modes;
  const std::regex change(R"( flight: mode (\w+) -> (\w+))");
  std::istringstream lines(events);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, change)) continue;
    if (modes.empty()) modes.push_back(m[1]);
    if (modes.back() != m[2]) modes.push_back(m[2]);
  }
  return modes;
}

std::string Joined(const std::vector<std::string>& parts) {
  std::string text;
  for (const std::string& p : parts) text += (text.empty() ? "" : " ") + p;
  return text;
}

struct Case {
  const char* scenario;  // scenarios/failsafe/NAME.yaml
  const char* modes;     // the mode sequence events.log must tell
  bool resumes;          // true: the plan completes; false: a failsafe landing
  double max_off_m;      // how far from the take-off point it may end
};

class FailsafeFlightTest : public ::testing::TestWithParam<Case> {};

TEST_P(FailsafeFlightTest, EndsInACompletedPlanOrALanding) {
  const Case& c = GetParam();
  const std::string dir = scratch::Dir("hexsim_failsafe_flight_test") + "/" + c.scenario;
  ChildExit exit;
  {
    ChildProcess run({kHexsim, "run", HEXSIM_SOURCE_DIR "/scenarios/failsafe/" + std::string(c.scenario) + ".yaml",
                      "--out", dir, "--quiet"},
                     dir + ".stdout", dir + ".stderr");
    ASSERT_TRUE(run.Wait(240.0, &exit)) << c.scenario << " still runs";
  }
  // THEN the run passed its expect bounds
  EXPECT_TRUE(exit.exited && exit.code == 0) << exit.Describe() << "\n" << ReadBytes(dir + ".stderr");
  // AND the modes came in the expected order, ending idle
  const std::string events = ReadBytes(dir + "/events.log");
  EXPECT_EQ(Joined(ModesFromEvents(events)), c.modes) << events;
  EXPECT_NE(events.find("holding on dead reckoning"), std::string::npos);
  if (c.resumes) {
    EXPECT_NE(events.find("rejoined the plan"), std::string::npos);
    EXPECT_NE(events.find("land -> idle: touchdown"), std::string::npos) << "the plan's landing";
    EXPECT_EQ(events.find("failsafe landing"), std::string::npos);
  } else {
    EXPECT_EQ(events.find("rejoining the plan"), std::string::npos);
    EXPECT_NE(events.find("failsafe landing"), std::string::npos);
    EXPECT_NE(events.find("failsafe -> idle: failsafe landing done"), std::string::npos);
  }
  // AND the vehicle stands upright on the floor with its motors idle, near the
  // take-off point (the plan ends there; a failsafe landing where dead reckoning
  // took the vehicle)
  const CsvTable truth = CsvTable::Read(dir + "/truth.csv");
  const size_t last = truth.rows() - 1;
  EXPECT_NEAR(truth.Column("d_m")[last], truth.Column("d_m")[0], 0.03) << "not on the floor";
  EXPECT_LT(std::hypot(truth.Column("phi_rad")[last], truth.Column("theta_rad")[last]), 0.05);
  for (int i = 1; i <= 6; ++i) EXPECT_LT(truth.Column("omega_" + std::to_string(i))[last], 15.0);
  const double off_m = std::hypot(truth.Column("n_m")[last] - truth.Column("n_m")[0],
                                  truth.Column("e_m")[last] - truth.Column("e_m")[0]);
  EXPECT_LT(off_m, c.max_off_m);
}

constexpr const char* kHoverResumed = "wait takeoff hover failsafe hover land idle";
constexpr const char* kHoverLanded = "wait takeoff hover failsafe idle";
constexpr const char* kCircleResumed = "wait takeoff hover track failsafe track hover land idle";
constexpr const char* kCircleLanded = "wait takeoff hover track failsafe idle";

INSTANTIATE_TEST_SUITE_P(
    Outages, FailsafeFlightTest,
    // The circle's 4 s outage lands about 4 m east: dead reckoning from the turn drifts
    // 2.4 m before the fixes return (scenarios/failsafe/circle_outage_4s.yaml). The 6 s
    // one, with the accelerometer biases learned, lands about 3.5 m from it.
    ::testing::Values(Case{"hover_outage_1_5s", kHoverResumed, true, 0.15},
                      Case{"hover_outage_2_5s", kHoverResumed, true, 0.15},
                      Case{"hover_outage_4s", kHoverLanded, false, 1.0},
                      Case{"hover_outage_6s", kHoverLanded, false, 1.0},
                      Case{"circle_outage_1_5s", kCircleResumed, true, 0.15},
                      Case{"circle_outage_2_5s", kCircleResumed, true, 0.15},
                      Case{"circle_outage_4s", kCircleLanded, false, 5.0},
                      Case{"circle_outage_6s", kCircleLanded, false, 4.5}),
    [](const ::testing::TestParamInfo<Case>& info) { return std::string(info.param.scenario); });

// hexfsw's exit code 6 (log rows lost) at the end of a run: hexsim gives no verdict on
// the incomplete logs (exit 3, saying why). The run directory is a 512 kB tmpfs, which
// hexfsw's logs fill (root needed: the test fails, saying so, when the mount is
// refused); hexsim's own logs are links to files beside it, so that they do not fail
// first (that would end the run with exit code 4, runner_test.cc).
TEST(HexsimVerdictTest, AFlightWhoseLogsFilledTheDiskIsExitCode3NotAVerdict) {
  const std::string dir = scratch::Dir("hexsim_failsafe_flight_test") + "/full_disk";
  std::filesystem::create_directories(dir);
  ASSERT_EQ(::mount("tmpfs", dir.c_str(), "tmpfs", 0, "size=512k"), 0)
      << "cannot mount a tmpfs at " << dir << ": " << std::strerror(errno) << " (the test needs root)";
  std::filesystem::create_directories(dir + "/run");
  for (const char* file : {"truth.csv", "mocap.csv", "sim_events.log"}) {
    std::filesystem::create_symlink(dir + "_" + file, dir + "/run/" + file);
  }
  ChildExit exit;
  {
    ChildProcess run({kHexsim, "run", HEXSIM_SOURCE_DIR "/scenarios/failsafe/hover_outage_1_5s.yaml",
                      "--out", dir + "/run", "--quiet"},
                     dir + ".stdout", dir + ".stderr");
    EXPECT_TRUE(run.Wait(240.0, &exit)) << "still runs";
  }
  const std::string events = ReadBytes(dir + "/run/events.log");
  const std::string sim_events = ReadBytes(dir + "_sim_events.log");
  ::umount2(dir.c_str(), MNT_DETACH);
  EXPECT_TRUE(exit.exited && exit.code == 3) << exit.Describe();
  EXPECT_NE(ReadBytes(dir + ".stderr").find("hexfsw lost log rows (exit code 6"), std::string::npos)
      << ReadBytes(dir + ".stderr");
  EXPECT_NE(events.find("No space left on device; its rows from t="), std::string::npos) << events;
  EXPECT_NE(sim_events.find("hexfsw ended: exit code 6"), std::string::npos) << sim_events;
}

}  // namespace
}  // namespace hexsim::app

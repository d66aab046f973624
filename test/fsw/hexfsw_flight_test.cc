// Closed-loop test of the real hexfsw binary in the simulated room: physics, the
// FlightCtrl emulator on a pty and the Ground Station emulator on loopback TCP, in
// lockstep on the sim clock. The vehicle takes off, hovers and lands.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>
#include <sstream>

#include "test/fsw/lockstep_rig.h"

namespace hexsim::fsw {
namespace {

using ::testing::HasSubstr;
using testing::kAnswerTimeoutMs;
using testing::LockstepRig;
using testing::ReadFile;

// The mode column of control.csv, in order, without repeats.
std::vector<std::string> ModeSequence(const std::string& control_csv) {
  std::vector<std::string> modes;
  std::istringstream lines(control_csv);
  std::string line;
  std::getline(lines, line);  // header
  while (std::getline(lines, line)) {
    const std::string mode = line.substr(line.rfind(',') + 1);
    if (modes.empty() || modes.back() != mode) modes.push_back(mode);
  }
  return modes;
}

TEST(HexfswFlightTest, TakesOffHoversAndLandsInTheSimulatedRoom) {
  // GIVEN the board armed at 1 s with the throttle stick above the computer's commands
  flightctrl::RcScript rc;
  rc.arm_time_s = 1.0;
  rc.throttle_unit = 220.0;
  LockstepRig rig(rc);
  rig.StartHexfsw({"flight.trajectory=[{type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5},"
                   " {type: hover, duration_s: 5.0}, {type: land}]"},
                  /*with_ground_station=*/true);
  ASSERT_NE(rig.ground_station(), nullptr) << rig.FswStderr();
  ASSERT_TRUE(rig.WaitFirstFrame()) << rig.FswStderr();
  const double z0_m = rig.Truth().p_world_m.z();
  // WHEN 22 s of flight run in lockstep
  double max_height_m = 0.0;
  double hover_error_sum_m = 0.0;
  int hover_samples = 0;
  for (double t = 0.1; t <= 22.0; t += 0.1) {
    ASSERT_TRUE(rig.RunUntil(t)) << rig.failure << "\n" << rig.FswStderr();
    const sim::TruthState truth = rig.Truth();
    const double height_m = truth.p_world_m.z() - z0_m;
    max_height_m = std::max(max_height_m, height_m);
    // The hover segment: 1.5 s arming + 3.75 s climb, then 5 s at 1 m.
    if (t > 6.5 && t < 10.0) {
      hover_error_sum_m += std::abs(height_m - 1.0) + truth.p_world_m.head<2>().norm();
      ++hover_samples;
    }
  }
  EXPECT_EQ(rig.StopHexfsw(), 0) << rig.FswStderr();
  // THEN it climbed to about 1 m, held the point, and came back down to the floor
  EXPECT_NEAR(max_height_m, 1.0, 0.25);
  ASSERT_GT(hover_samples, 0);
  EXPECT_LT(hover_error_sum_m / hover_samples, 0.25);
  EXPECT_TRUE(rig.Truth().on_ground);
  const std::vector<std::string> modes = ModeSequence(ReadFile(rig.dir() + "/log/control.csv"));
  EXPECT_EQ(modes, (std::vector<std::string>{"wait", "takeoff", "hover", "land", "idle"}));
  const std::string events = ReadFile(rig.dir() + "/log/events.log");
  EXPECT_NE(events.find("armed, takeoff"), std::string::npos);
  EXPECT_NE(events.find("land -> idle: touchdown: the floor carries"), std::string::npos);
  EXPECT_GT(testing::CountLines(ReadFile(rig.dir() + "/log/camera.csv")), 100u);
}

TEST(HexfswFlightTest, SameScenarioGivesBitIdenticalLogs) {
  // GIVEN the same board script, seeds and config twice
  auto fly = [](std::string* estimate, std::string* control, std::string* camera) {
    flightctrl::RcScript rc;
    rc.arm_time_s = 1.0;
    rc.throttle_unit = 220.0;
    LockstepRig rig(rc);
    rig.StartHexfsw({"flight.trajectory.1.duration_s=2.0"}, /*with_ground_station=*/true);
    ASSERT_NE(rig.ground_station(), nullptr);
    ASSERT_TRUE(rig.WaitFirstFrame());
    ASSERT_TRUE(rig.RunUntil(8.0)) << rig.failure;
    ASSERT_EQ(rig.StopHexfsw(), 0);
    *estimate = ReadFile(rig.dir() + "/log/estimate.csv");
    *control = ReadFile(rig.dir() + "/log/control.csv");
    *camera = ReadFile(rig.dir() + "/log/camera.csv");
  };
  std::string e1, c1, k1, e2, c2, k2;
  fly(&e1, &c1, &k1);
  fly(&e2, &c2, &k2);
  // THEN the flight software's logs are byte for byte the same (lockstep determinism)
  EXPECT_GT(testing::CountLines(e1), 200u);
  EXPECT_TRUE(e1 == e2) << "estimate.csv differs";
  EXPECT_TRUE(c1 == c2) << "control.csv differs";
  EXPECT_TRUE(k1 == k2) << "camera.csv differs";
}

}  // namespace
}  // namespace hexsim::fsw

// Tests the link rule of bridge/CMakeLists.txt: the FlightCtrl and Ground Station
// emulators take the simulator's truth as plain data (sim/truth_state.h) and link no
// MuJoCo. This executable links those two libraries only, uses both on truth, and
// inspects itself.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "bridge/flightctrl/flightctrl_emulator.h"
#include "bridge/groundstation/gs_emulator.h"
#include "sim/truth_state.h"

namespace hexsim {
namespace {

using ::testing::HasSubstr;

// Runs a shell command and returns its stdout; fails the test on a non-zero exit.
std::string Shell(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) {
    ADD_FAILURE() << "cannot run " << command;
    return out;
  }
  char buffer[4096];
  size_t n = 0;
  while ((n = fread(buffer, 1, sizeof buffer, pipe)) > 0) out.append(buffer, n);
  EXPECT_EQ(pclose(pipe), 0) << command;
  return out;
}

TEST(EmulatorsLinkTest, BothEmulatorsRunOnTruthWithoutMujoco) {
  // GIVEN truth of a vehicle 1 m up, turning left at 0.5 rad/s
  sim::TruthState truth;
  truth.t_s = 0.01;
  truth.p_world_m = Eigen::Vector3d(0.0, 0.0, 1.0);
  truth.w_flu_rad_s = Eigen::Vector3d(0.0, 0.0, 0.5);
  // WHEN both emulators take it
  flightctrl::FlightCtrlEmulator board(flightctrl::FlightCtrlParams{}, flightctrl::ImuParams{},
                                       flightctrl::RcScript{}, 1);
  board.Sense(truth.t_s, flightctrl::ImuTruthFromWorld(truth));
  groundstation::GroundStationEmulator ground_station;
  const auto sample = ground_station.OnCortexTruth(truth);
  // THEN they convert it to the report's frames
  ASSERT_TRUE(sample.has_value());
  EXPECT_EQ(sample->p_ned_m, Eigen::Vector3d(0.0, 0.0, -1.0));
  EXPECT_EQ(sample->w_frd_rad_s, Eigen::Vector3d(0.0, 0.0, -0.5));
  // AND the executable needs no MuJoCo library and holds no MuJoCo or physics symbol
  const std::string needed = Shell("readelf -d /proc/" + std::to_string(getpid()) + "/exe | grep NEEDED");
  EXPECT_THAT(needed, HasSubstr("libc.so"));  // the check sees the real list
  EXPECT_EQ(needed.find("mujoco"), std::string::npos) << needed;
  const std::string symbols = Shell("nm -C /proc/" + std::to_string(getpid()) + "/exe");
  EXPECT_THAT(symbols, HasSubstr("hexsim::groundstation::ToNed"));  // the check sees real symbols
  for (const char* forbidden : {" mj_", " mju_", "hexsim::sim::World"}) {
    EXPECT_EQ(symbols.find(forbidden), std::string::npos) << forbidden;
  }
}

}  // namespace
}  // namespace hexsim

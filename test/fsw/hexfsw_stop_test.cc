// How the real hexfsw ends mid-flight, flying the simulated vehicle in lockstep: SIGHUP
// and SIGQUIT end it as SIGTERM does (control handed back to the RC pilot, logs
// complete, a last events.log line naming the signal).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "sim/app/csv_table.h"
#include "test/fsw/lockstep_rig.h"

namespace hexsim::fsw {
namespace {

using ::testing::HasSubstr;
using testing::kAnswerTimeoutMs;
using testing::LockstepRig;
using testing::ReadFile;

// The board armed at 1 s with the throttle stick above the computer's commands.
flightctrl::RcScript Armed() {
  flightctrl::RcScript rc;
  rc.arm_time_s = 1.0;
  rc.throttle_unit = 220.0;
  return rc;
}

// The last line of `text` (without its newline).
std::string LastLine(const std::string& text) {
  const size_t end = text.find_last_not_of('\n');
  if (end == std::string::npos) return "";
  const size_t begin = text.rfind('\n', end);
  return text.substr(begin == std::string::npos ? 0 : begin + 1, end - (begin == std::string::npos ? 0 : begin + 1) + 1);
}

class StopSignalTest : public ::testing::TestWithParam<int> {};

TEST_P(StopSignalTest, EndsLikeSigtermWithControlReleasedAndLogsComplete) {
  const int signal_number = GetParam();
  // GIVEN hexfsw hovering the vehicle at 1 m (t = 8 s)
  LockstepRig rig(Armed());
  rig.StartHexfsw({"flight.trajectory.1.duration_s=3600"}, /*with_ground_station=*/true);
  ASSERT_NE(rig.ground_station(), nullptr) << rig.FswStderr();
  ASSERT_TRUE(rig.WaitFirstFrame()) << rig.FswStderr();
  ASSERT_TRUE(rig.RunUntil(8.0)) << rig.failure << "\n" << rig.FswStderr();
  ASSERT_EQ(rig.emulator().last_extern_control()->config & 1, 1);
  ASSERT_GT(rig.emulator().last_extern_control()->gas, 0);
  // WHEN it gets the signal (SIGHUP: the SSH session it was started from is gone)
  rig.SignalHexfsw(signal_number);
  // THEN it exits 0 ...
  EXPECT_EQ(rig.WaitHexfswExit(5 * kAnswerTimeoutMs), 0) << rig.FswStderr();
  // ... having handed control back to the RC pilot (ExternControl Config bit 0 clear)
  const uint64_t frames_before = rig.emulator().rx_counters().extern_control;
  rig.DeliverRemainingBytes(kAnswerTimeoutMs);
  EXPECT_EQ(rig.emulator().rx_counters().extern_control, frames_before + 1);
  ASSERT_TRUE(rig.emulator().last_extern_control().has_value());
  EXPECT_EQ(rig.emulator().last_extern_control()->config & 1, 0) << "control not released";
  // ... with a last events.log line naming the signal, after the final counters
  const std::string events = ReadFile(rig.log_dir() + "/events.log");
  const std::string name = std::string("(SIG") + sigabbrev_np(signal_number) + ")";
  EXPECT_THAT(LastLine(events), HasSubstr("hexfsw: stopped by signal"));
  EXPECT_THAT(LastLine(events), HasSubstr(name + ", control released"));
  EXPECT_THAT(events, HasSubstr("INFO stats: "));
  // ... and every frame's row in control.csv, the last one complete (flushed at the end)
  const std::string control = ReadFile(rig.log_dir() + "/control.csv");
  EXPECT_EQ(testing::CountLines(control), 1u + static_cast<size_t>(rig.debug_delivered));
  EXPECT_EQ(control.back(), '\n');
  EXPECT_FALSE(app::CsvTable::Read(rig.log_dir() + "/estimate.csv").truncated_last_line());
}

INSTANTIATE_TEST_SUITE_P(Signals, StopSignalTest, ::testing::Values(SIGHUP, SIGQUIT, SIGTERM, SIGINT),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string("SIG") + sigabbrev_np(info.param);
                         });

}  // namespace
}  // namespace hexsim::fsw

// How the real hexfsw ends mid-flight, flying the simulated vehicle in lockstep: SIGHUP
// and SIGQUIT end it as SIGTERM does (control handed back to the RC pilot, logs
// complete, a last events.log line naming the signal); after SIGKILL the logs hold
// every row up to the last flush; on a full file system (a small tmpfs as the log
// directory) the flight goes on, one events.log line says what was lost, and the exit
// code says logs were lost.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/mount.h>
#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "fsw/flight_software.h"
#include "fsw/logging.h"
#include "sim/app/csv_table.h"
#include "test/fsw/lockstep_rig.h"

namespace hexsim::fsw {
namespace {

using ::testing::HasSubstr;
using testing::kAnswerTimeoutMs;
using testing::LockstepRig;
using testing::ReadFile;

constexpr const char* kShortFlight =
    "flight.trajectory=[{type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5},"
    " {type: hover, duration_s: 3.0}, {type: land}]";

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

// Each CSV file's rows up to the last flush: complete, in time order without gaps.
void ExpectRowsUpTo(const std::string& path, double t_until_s, double max_gap_s) {
  SCOPED_TRACE(path);
  // The reader takes the file as a crash leaves it: complete rows, then at most one
  // line cut short, which it drops (and says so).
  const app::CsvTable table = app::CsvTable::Read(path);
  const std::vector<double>& t = table.Column("t_s");
  ASSERT_GT(t.size(), 10u);
  for (size_t i = 1; i < t.size(); ++i) {
    ASSERT_GE(t[i], t[i - 1]) << "row " << i;
    ASSERT_LE(t[i] - t[i - 1], max_gap_s) << "row " << i << " at t=" << t[i];
  }
  EXPECT_GE(t.back(), t_until_s);
  std::printf("%s: %zu complete rows, the last at t=%.3f s (flushed by t=%.3f s), last line cut short: %s\n",
              path.c_str(), t.size(), t.back(), t_until_s, table.truncated_last_line() ? "yes" : "no");
  // Every complete line has the header's number of cells (CsvTable checks the rows it
  // keeps; the text checks that no line but the last lacks its newline).
  const std::string text = ReadFile(path);
  const size_t lines = testing::CountLines(text);
  EXPECT_EQ(lines, 1u + t.size()) << "complete lines";
}

TEST(HexfswKilledTest, SigkillLeavesEveryRowUpToTheLastFlush) {
  // GIVEN hexfsw flying (takeoff, hover) with the CSV files flushed every 0.5 s
  LockstepRig rig(Armed());
  rig.StartHexfsw({"flight.trajectory.1.duration_s=3600", "log.flush_period_s=0.5"},
                  /*with_ground_station=*/true);
  ASSERT_NE(rig.ground_station(), nullptr) << rig.FswStderr();
  ASSERT_TRUE(rig.WaitFirstFrame()) << rig.FswStderr();
  ASSERT_TRUE(rig.RunUntil(7.3)) << rig.failure << "\n" << rig.FswStderr();
  const double t_kill_s = rig.time_s();
  // WHEN it is killed outright (no handler runs, no buffer is flushed)
  rig.SignalHexfsw(SIGKILL);
  EXPECT_EQ(rig.WaitHexfswExit(5 * kAnswerTimeoutMs), 128 + SIGKILL);
  // THEN every file holds its rows up to the last flush, at most one flush period (and
  // a frame) before the kill, all complete; events.log's lines all end in a newline
  const double t_flushed_s = t_kill_s - 0.5 - 0.05;
  ExpectRowsUpTo(rig.log_dir() + "/estimate.csv", t_flushed_s, 0.05);
  ExpectRowsUpTo(rig.log_dir() + "/control.csv", t_flushed_s, 0.05);
  ExpectRowsUpTo(rig.log_dir() + "/camera.csv", t_flushed_s - 0.2, 0.3);
  const std::string events = ReadFile(rig.log_dir() + "/events.log");
  EXPECT_EQ(events.back(), '\n');
  EXPECT_THAT(events, HasSubstr("armed, takeoff"));
}

// A tmpfs of `size` mounted at `dir` for the test's life (root needed: the test fails,
// saying so, when the mount is refused).
class SmallFileSystem {
 public:
  SmallFileSystem(const std::string& dir, const std::string& size) : dir_(dir) {
    ::mkdir(dir.c_str(), 0755);
    const std::string options = "size=" + size + ",mode=0755";
    mounted_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, options.c_str()) == 0;
    if (!mounted_) error_ = std::strerror(errno);
  }
  ~SmallFileSystem() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }
  const std::string& error() const { return error_; }

 private:
  std::string dir_;
  bool mounted_ = false;
  std::string error_;
};

TEST(HexfswFullDiskTest, FlightGoesOnOneEventLineAndExitCodeSaysLogsWereLost) {
  // GIVEN a 256 kB tmpfs as the log directory: the start-up files, events.log's 64 kB
  // reserve and a few seconds of rows fill it during the hover
  LockstepRig rig(Armed());
  const std::string log_dir = rig.dir() + "/small_fs";
  SmallFileSystem fs(log_dir, "256k");
  ASSERT_TRUE(fs.mounted()) << "cannot mount a tmpfs at " << log_dir << ": " << fs.error()
                            << " (the test needs root)";
  rig.SetLogDir(log_dir);
  rig.StartHexfsw({kShortFlight}, /*with_ground_station=*/true);
  ASSERT_NE(rig.ground_station(), nullptr) << rig.FswStderr();
  ASSERT_TRUE(rig.WaitFirstFrame()) << rig.FswStderr();
  // WHEN it flies the whole flight (takeoff, 3 s hover, land)
  const double z0_m = rig.Truth().p_world_m.z();
  double max_height_m = 0.0;
  for (double t = 0.5; t <= 20.0; t += 0.5) {
    ASSERT_TRUE(rig.RunUntil(t)) << rig.failure << "\n" << rig.FswStderr();
    max_height_m = std::max(max_height_m, rig.Truth().p_world_m.z() - z0_m);
  }
  const int code = rig.StopHexfsw();
  // THEN the flight went on to its landing
  EXPECT_NEAR(max_height_m, 1.0, 0.25);
  EXPECT_TRUE(rig.Truth().on_ground);
  const std::string events = ReadFile(log_dir + "/events.log");
  EXPECT_THAT(events, HasSubstr("land -> idle: touchdown"));
  // AND one line per file that failed says so, once, naming the error
  EXPECT_THAT(events, HasSubstr(" estimate.csv: No space left on device; its rows from t="));
  size_t failures = 0;
  for (size_t at = events.find("ERROR log: cannot "); at != std::string::npos;
       at = events.find("ERROR log: cannot ", at + 1)) {
    ++failures;
  }
  EXPECT_GE(failures, 1u);
  EXPECT_LE(failures, 4u) << events;  // at most the three CSV files and inputs.log, each once
  EXPECT_THAT(events, HasSubstr("ERROR log: rows lost since the write errors: estimate.csv "));
  std::istringstream lines(events);
  for (std::string line; std::getline(lines, line);) {
    if (line.find(" log: ") != std::string::npos) std::printf("events.log: %s\n", line.c_str());
  }
  // AND the exit code says logs were lost, stderr too
  EXPECT_EQ(code, kExitLogsLost) << rig.FswStderr();
  EXPECT_THAT(rig.FswStderr(), HasSubstr("log rows were lost"));
  // AND what was written is readable: complete rows, at most a last line cut short
  const app::CsvTable estimate = app::CsvTable::Read(log_dir + "/estimate.csv");
  EXPECT_GT(estimate.rows(), 50u);
}

}  // namespace
}  // namespace hexsim::fsw

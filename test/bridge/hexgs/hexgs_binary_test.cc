// Tests of the hexgs executable (bridge/hexgs/main.cc) as a child process: a replayed
// pose record relayed to a real TCP listener standing in for hexfsw, with its logs
// written or failing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <time.h>
#include <unistd.h>

#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "bridge/hexgs/mocap_pose.h"
#include "bridge/wire/socket.h"
#include "sim/app/child_process.h"
#include "test/scratch_dir.h"
#include "test/timeout_scale.h"

namespace hexsim::hexgs {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string kHexgs = std::string(HEXSIM_BIN_DIR) + "/hexgs";

double MonotonicS() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + ts.tv_nsec * 1e-9;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

size_t Count(const std::string& text, const std::string& part) {
  size_t n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

// `count` MoCap frames at 100 Hz of a tracked body hovering, rising 1 mm a frame.
std::vector<MocapPose> HoverPoses(int count) {
  std::vector<MocapPose> poses(count);
  for (int i = 0; i < count; ++i) {
    poses[i].sequence = i + 1;
    poses[i].t_source_s = 10.0 + 0.01 * i;
    poses[i].p_mocap_m = Eigen::Vector3d(1.5, 0.5, 0.5 + 0.001 * i);
    poses[i].q_mocap_body = Eigen::Quaterniond::Identity();
    poses[i].tracked = true;
  }
  return poses;
}

// The poses as a pose CSV for --replay.
std::string PoseRecord(const std::string& path, const std::vector<MocapPose>& poses) {
  PoseCsvWriter out(path);
  for (const MocapPose& pose : poses) out.Write(pose);
  return path;
}

struct Relayed {
  app::ChildExit exit;
  std::string stderr_text;
  size_t bytes_received = 0;
};

// Runs hexgs with `args` against a TCP listener on loopback standing in for hexfsw,
// receiving what it sends, until it ends. With `live_poses`, sends those poses at
// 100 Hz to the MoCap port hexgs prints once it has started, and stops it (SIGTERM)
// 0.5 s (times the sanitizer builds' timeout scale) after the last.
Relayed RunRelay(const std::string& dir, std::vector<std::string> args,
                 const std::vector<MocapPose>& live_poses = {}) {
  auto listener = wire::ListenLink("tcp://127.0.0.1:0");
  args.insert(args.begin(), {kHexgs, "--gs", listener->local_url(), "--retry-interval", "0.05"});
  Relayed r;
  uint8_t buffer[4096];
  const auto drain = [&] {
    listener->Service(MonotonicS());
    for (size_t n; (n = listener->Receive(buffer, sizeof buffer)) > 0;) r.bytes_received += n;
  };
  {
    app::ChildProcess child(args, dir + "/stdout", dir + "/stderr");
    const double timeout_s = 20.0 * HEXSIM_TIMEOUT_SCALE;
    if (!live_poses.empty()) {
      std::string mocap_url;
      if (child.WaitForOutput(std::regex("mocap listening on (udp://[0-9.:]+)"), timeout_s, &mocap_url,
                              &r.exit) != app::OutputWait::kMatched) {
        ADD_FAILURE() << "hexgs did not say its MoCap port";
        return r;
      }
      auto mocap = wire::ConnectLink(mocap_url);
      double next_s = MonotonicS();
      for (const MocapPose& pose : live_poses) {
        const std::string datagram = FormatPoseDatagram(pose);
        mocap->Send(reinterpret_cast<const uint8_t*>(datagram.data()), datagram.size());
        next_s += 0.01;
        while (MonotonicS() < next_s) {
          drain();
          listener->WaitReadable(1);
        }
      }
      for (const double until_s = MonotonicS() + 0.5 * HEXSIM_TIMEOUT_SCALE; MonotonicS() < until_s;) {
        drain();
        listener->WaitReadable(5);
      }
      r.exit = child.Terminate(SIGTERM, timeout_s);
    }
    const double deadline_s = MonotonicS() + timeout_s;
    bool ended = !live_poses.empty();
    while (!ended && MonotonicS() < deadline_s) {
      ended = child.Poll(&r.exit);
      drain();
      if (!ended) listener->WaitReadable(5);
    }
    if (!ended) r.exit = child.Terminate(SIGKILL, 1.0);
    drain();
  }
  r.stderr_text = ReadFile(dir + "/stderr");
  return r;
}

// The number after "sent=" in hexgs's final status line.
long SentInFinalStatus(const std::string& stderr_text) {
  std::smatch m;
  static const std::regex final_line("hexgs final: .* sent=([0-9]+) ");
  return std::regex_search(stderr_text, m, final_line) ? std::stol(m[1]) : -1;
}

TEST(HexgsBinaryTest, AMocapLogThatCannotBeWrittenIsReportedOnceWhileRelayingGoesOnAndExitFour) {
  // GIVEN a replayed record relayed once with mocap.csv on a good disk
  const std::string dir = scratch::NewDir("hexgs_binary_test");
  const std::string record = PoseRecord(dir + "/poses.csv", HoverPoses(150));
  fs::create_directories(dir + "/good_logs");
  const Relayed good = RunRelay(dir, {"--replay", record, "--log", dir + "/good_logs"});
  ASSERT_TRUE(good.exit.exited) << good.stderr_text;
  ASSERT_EQ(good.exit.code, 0) << good.stderr_text;
  const long sent = SentInFinalStatus(good.stderr_text);
  ASSERT_GT(sent, 5) << good.stderr_text;
  EXPECT_GT(good.bytes_received, 0u);
  EXPECT_GT(Count(ReadFile(dir + "/good_logs/mocap.csv"), "\n"), 100u);

  // WHEN it is relayed again with mocap.csv on a full disk
  fs::create_directories(dir + "/full_logs");
  fs::create_symlink("/dev/full", dir + "/full_logs/mocap.csv");
  const Relayed full = RunRelay(dir, {"--replay", record, "--log", dir + "/full_logs"});

  // THEN the failure is said once, naming the file and the system's reason,
  ASSERT_TRUE(full.exit.exited) << full.stderr_text;
  EXPECT_EQ(Count(full.stderr_text, "hexgs: cannot write " + dir +
                                        "/full_logs/mocap.csv: No space left on device; relaying goes on "
                                        "without this log\n"),
            1u)
      << full.stderr_text;
  // ... the vehicle gets as many packets and bytes as before,
  EXPECT_EQ(SentInFinalStatus(full.stderr_text), sent) << full.stderr_text;
  EXPECT_EQ(full.bytes_received, good.bytes_received);
  // ... and the exit code says a log was lost.
  EXPECT_EQ(full.exit.code, 4);
}

TEST(HexgsBinaryTest, ARecordThatCannotBeWrittenIsReportedOnceWhileLivePosesAreRelayed) {
  // GIVEN hexgs receiving a live pose stream with its --record file on a full disk
  const std::string dir = scratch::NewDir("hexgs_binary_test");
  fs::create_symlink("/dev/full", dir + "/record.csv");
  // WHEN 1 s of poses arrives
  const Relayed r = RunRelay(dir, {"--mocap", "udp://127.0.0.1:0", "--record", dir + "/record.csv"}, HoverPoses(100));
  // THEN the failure is said once, every pose is relayed, and the exit code is 4
  ASSERT_TRUE(r.exit.exited) << r.stderr_text;
  EXPECT_EQ(Count(r.stderr_text, "hexgs: cannot write " + dir +
                                     "/record.csv: No space left on device; relaying goes on without this log\n"),
            1u)
      << r.stderr_text;
  EXPECT_THAT(r.stderr_text, HasSubstr(" poses=100 ")) << r.stderr_text;
  EXPECT_GT(SentInFinalStatus(r.stderr_text), 5) << r.stderr_text;
  EXPECT_GT(r.bytes_received, 0u);
  EXPECT_EQ(r.exit.code, 4);
}

}  // namespace
}  // namespace hexsim::hexgs

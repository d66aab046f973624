// Tests of `hexsim gs-emulator` (sim/app/gs_emulator_command.cc): the fc-emulator
// options with the MoCap pose stream on by default and only to a udp:// URL, and a
// short real-time run whose pose datagrams arrive one per MoCap frame.
#include "sim/app/gs_emulator_command.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <string>
#include <vector>

#include "bridge/hexgs/mocap_pose.h"
#include "bridge/wire/socket.h"
#include "test/sim/app/parse_args.h"
#include "test/scratch_dir.h"

namespace hexsim::app {
namespace {

using ::testing::HasSubstr;
using testing::ParseSubcommand;

TEST(GsEmulatorCommandTest, TakesTheBoardOptionsAndStreamsToTheDefaultUrl) {
  GsEmulatorOptions o;
  const auto r = ParseSubcommand(SetupGsEmulator,
                                 {"gs-emulator", "--pty", "--duration", "3", "--mocap-rate", "100", "--seed", "4"}, &o);
  ASSERT_EQ(r.exit_code, 0) << r.message;
  EXPECT_TRUE(o.board.pty);
  EXPECT_DOUBLE_EQ(o.board.duration_s, 3.0);
  EXPECT_DOUBLE_EQ(o.board.mocap_rate_hz, 100.0);
  EXPECT_EQ(o.board.seed, 4u);
  EXPECT_EQ(o.board.mocap_url, "udp://127.0.0.1:5010");
  GsEmulatorOptions p;
  ASSERT_EQ(ParseSubcommand(SetupGsEmulator, {"gs-emulator", "--device", "/dev/ttyS0", "--mocap-url",
                                              "udp://192.168.1.5:6000"},
                            &p)
                .exit_code,
            0);
  EXPECT_EQ(p.board.device_path, "/dev/ttyS0");
  EXPECT_EQ(p.board.mocap_url, "udp://192.168.1.5:6000");
}

TEST(GsEmulatorCommandTest, ChecksNameTheOption) {
  struct Case {
    std::vector<std::string> args;
    const char* message;
  };
  const Case cases[] = {
      {{"gs-emulator"}, "fc-emulator needs --pty or --device PATH"},
      {{"gs-emulator", "--pty", "--mocap-url", "tcp://127.0.0.1:5010"}, "not a udp:// URL: tcp://127.0.0.1:5010"},
      {{"gs-emulator", "--pty", "--mocap-url", ""}, "not a udp:// URL"},
      {{"gs-emulator", "--pty", "--mocap-rate", "0"}, "--mocap-rate"},
      {{"gs-emulator", "--pty", "--no-such-flag"}, "--no-such-flag"},
  };
  for (const Case& c : cases) {
    GsEmulatorOptions o;
    const auto r = ParseSubcommand(SetupGsEmulator, c.args, &o);
    EXPECT_NE(r.exit_code, 0) << c.message;
    EXPECT_THAT(r.message, HasSubstr(c.message));
  }
}

// A 0.2 s run of the room on a pty, noise-free, at 100 MoCap frames per second to
// `mocap_url`, recording the stream to `record`.
GsEmulatorOptions RoomAtHundredHz(const std::string& mocap_url, const std::string& record) {
  GsEmulatorOptions o;
  o.board.pty = true;
  o.board.duration_s = 0.2;
  o.board.noise_free = true;
  o.board.mocap_url = mocap_url;
  o.board.mocap_rate_hz = 100.0;
  o.board.mocap_record_path = record;
  return o;
}

TEST(GsEmulatorCommandTest, SendsOnePoseDatagramPerMocapFrame) {
  // GIVEN a UDP listener and a 0.2 s run of the room at 100 MoCap frames per second
  auto listener = wire::ListenLink("udp://127.0.0.1:0");
  const std::string record = scratch::Path("gs_emulator_command_test", "mocap.csv");
  const GsEmulatorOptions o = RoomAtHundredHz(listener->local_url(), record);
  // WHEN it runs
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int code = RunGsEmulator(o);
  const std::string out = ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  ASSERT_EQ(code, 0) << err;
  EXPECT_THAT(out, HasSubstr("mocap: " + o.board.mocap_url));
  // THEN the frames t = 0, 0.01, ... arrive in order, tracked, with the vehicle on the floor
  std::vector<hexgs::MocapPose> poses;
  uint8_t buffer[hexgs::kMaxPoseDatagramSize];
  for (size_t n; (n = listener->Receive(buffer, sizeof buffer)) > 0;) {
    hexgs::MocapPose pose;
    std::string error;
    ASSERT_TRUE(hexgs::ParsePoseDatagram(reinterpret_cast<const char*>(buffer), n, &pose, &error)) << error;
    poses.push_back(pose);
  }
  ASSERT_GE(poses.size(), 20u);
  ASSERT_LE(poses.size(), 21u);
  for (size_t i = 0; i < poses.size(); ++i) {
    EXPECT_EQ(poses[i].sequence, i + 1);
    EXPECT_NEAR(poses[i].t_source_s, 0.01 * static_cast<double>(i), 1.5e-3) << i;
    EXPECT_TRUE(poses[i].tracked);
    EXPECT_LT(poses[i].p_mocap_m.norm(), 0.5) << i;  // at the room centre
  }
  EXPECT_THAT(err, HasSubstr("mocap=" + std::to_string(poses.size()) + " "));
  // ... and the record holds the same frames, one a row below its header.
  std::ifstream in(record);
  size_t rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_EQ(rows, poses.size() + 1);
}

TEST(GsEmulatorCommandTest, ARecordThatCannotBeWrittenIsSaidOnceAndExitCodeFourWhileTheStreamGoesOn) {
  // GIVEN a UDP listener and a 0.2 s run whose --mocap-record is on a full disk
  auto listener = wire::ListenLink("udp://127.0.0.1:0");
  const std::string record = scratch::Path("gs_emulator_command_test", "full.csv");
  ASSERT_EQ(::symlink("/dev/full", record.c_str()), 0);
  const GsEmulatorOptions o = RoomAtHundredHz(listener->local_url(), record);
  // WHEN it runs
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int code = RunGsEmulator(o);
  ::testing::internal::GetCapturedStdout();
  const std::string err = ::testing::internal::GetCapturedStderr();
  // THEN every frame still goes out, the failure is said once, and the exit code is 4
  size_t poses = 0;
  uint8_t buffer[hexgs::kMaxPoseDatagramSize];
  while (listener->Receive(buffer, sizeof buffer) > 0) ++poses;
  EXPECT_GE(poses, 20u);
  const std::string said = "hexsim fc-emulator: cannot write " + record +
                           ": No space left on device; the stream goes on without the record\n";
  EXPECT_NE(err.find(said), std::string::npos) << err;
  EXPECT_EQ(err.find(said), err.rfind(said)) << err;
  EXPECT_EQ(code, 4) << err;
}

}  // namespace
}  // namespace hexsim::app

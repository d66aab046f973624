// Integration tests of the real hexfsw binary against the FlightCtrl emulator over a
// real pty, in lockstep on the sim clock (docs/lockstep.md), with the real physics
// world: the start-up handshake completes and every D frame is answered by a `b`;
// an unknown label table is refused with a clear message (exit code 4); a pty master
// that disappears ("unplugged") ends hexfsw within a second with exit code 5.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <csignal>

#include "test/fsw/lockstep_rig.h"

namespace hexsim::fsw {
namespace {

using ::testing::HasSubstr;
using testing::CountLines;
using testing::kAnswerTimeoutMs;
using testing::LockstepRig;
using testing::ReadFile;
namespace mk = wire::mk;

TEST(HexfswHandshakeTest, CompletesHandshakeAndAnswersEveryDebugFrame) {
  // GIVEN hexfsw started on the emulated board's pty with the sim clock
  LockstepRig rig;
  rig.StartHexfsw();
  ASSERT_TRUE(rig.WaitForFswStdout("gs listening on tcp://127.0.0.1:", kAnswerTimeoutMs))
      << rig.FswStderr();
  ASSERT_TRUE(rig.WaitFirstFrame()) << rig.FswStderr();
  // WHEN 2 s of simulation run in lockstep
  ASSERT_TRUE(rig.RunUntil(2.0)) << rig.failure << "\n" << rig.FswStderr();
  // THEN the handshake went v, 18 x a, d, and every D frame was answered by one `b`
  const auto& rx = rig.emulator().rx_counters();
  EXPECT_EQ(rx.version_request, 1u);
  EXPECT_EQ(rx.label_request, mk::layout::kCheckedIndices.size());
  EXPECT_GE(rx.debug_request, 1u);
  EXPECT_EQ(rx.rejected(), 0u);
  EXPECT_GE(rig.debug_delivered, 80);  // about 45 Hz for about 2 s
  EXPECT_EQ(rx.extern_control, static_cast<uint64_t>(rig.debug_delivered));
  ASSERT_TRUE(rig.emulator().last_extern_control().has_value());
  EXPECT_EQ(rig.emulator().last_extern_control()->frame, (rig.debug_delivered - 1) % 255 + 1);
  EXPECT_EQ(rig.emulator().last_extern_control()->config & 1, 1);
  EXPECT_EQ(rig.emulator().last_extern_control()->gas, 0);  // waiting: no camera, not armed
  // AND SIGTERM ends it cleanly with complete logs
  EXPECT_EQ(rig.StopHexfsw(), 0) << rig.FswStderr();
  const std::string events = ReadFile(rig.dir() + "/log/events.log");
  EXPECT_THAT(events, HasSubstr("debug layout recognised"));
  EXPECT_THAT(events, HasSubstr("stopped by signal"));
  const std::string control = ReadFile(rig.dir() + "/log/control.csv");
  EXPECT_EQ(CountLines(control), 1u + static_cast<size_t>(rig.debug_delivered));
  EXPECT_THAT(control, HasSubstr(",wait\n"));
  EXPECT_THAT(ReadFile(rig.dir() + "/log/fsw.yaml"), HasSubstr("k_F_N_per_unit2: 0.00017"));
}

TEST(HexfswHandshakeTest, UnknownLabelTableIsRefusedWithAClearMessage) {
  // GIVEN a board whose label for index 16 is the stock firmware's "Analog16"
  LockstepRig rig;
  rig.CorruptLabel(mk::layout::kGyroNick, "Analog16");
  rig.StartHexfsw();
  ASSERT_TRUE(rig.WaitFirstFrame()) << rig.FswStderr();
  // WHEN the handshake runs, hexfsw stops answering after the labels
  EXPECT_FALSE(rig.RunUntil(1.0));
  // THEN it exits with code 4, naming the index, the expected and the actual label
  EXPECT_EQ(rig.WaitHexfswExit(kAnswerTimeoutMs), 4);
  EXPECT_THAT(rig.FswStderr(), HasSubstr("refusing to fly"));
  EXPECT_THAT(rig.FswStderr(), HasSubstr("16"));
  EXPECT_THAT(rig.FswStderr(), HasSubstr("GyroNick"));
  EXPECT_THAT(rig.FswStderr(), HasSubstr("Analog16"));
  // AND it never subscribed to D frames
  EXPECT_EQ(rig.emulator().rx_counters().debug_request, 0u);
  EXPECT_THAT(ReadFile(rig.dir() + "/log/events.log"), HasSubstr("refusing to fly"));
}

TEST(HexfswHandshakeTest, UnpluggedDeviceEndsHexfswWithinOneSecond) {
  LockstepRig rig;
  rig.StartHexfsw();
  ASSERT_TRUE(rig.WaitFirstFrame()) << rig.FswStderr();
  ASSERT_TRUE(rig.RunUntil(1.0)) << rig.failure << "\n" << rig.FswStderr();
  // WHEN the pty master disappears mid-run (the USB adapter is unplugged)
  rig.pty().CloseMaster();
  // THEN hexfsw exits with code 5 and its message within a second
  EXPECT_EQ(rig.WaitHexfswExit(1000), 5) << rig.FswStderr();
  EXPECT_THAT(rig.FswStderr(), HasSubstr("serial link lost"));
  const std::string events = ReadFile(rig.dir() + "/log/events.log");
  EXPECT_THAT(events, HasSubstr("serial link lost"));
  EXPECT_GE(CountLines(ReadFile(rig.dir() + "/log/control.csv")), 1u + static_cast<size_t>(rig.debug_delivered));
}

}  // namespace
}  // namespace hexsim::fsw

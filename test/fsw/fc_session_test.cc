// Tests of fsw/fc_session.cc: the start-up handshake, the refusal of unknown boards,
// D subscription renewal, the ExternControl frame counter and B confirm bookkeeping.
#include "fsw/fc_session.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "bridge/wire/mk_debug_layout.h"

namespace hexsim::fsw {
namespace {

namespace mk = wire::mk;
namespace layout = wire::mk::layout;
using ::testing::HasSubstr;

template <class T>
const T& Only(const std::vector<mk::Message>& burst) {
  EXPECT_EQ(burst.size(), 1u);
  return std::get<T>(burst.at(0));
}

// Runs the handshake with a board answering `label_of(index)`; returns the last event.
template <class LabelOf>
FcEvent Handshake(FcSession* session, LabelOf label_of, std::vector<mk::Message>* last_burst) {
  double t = 0.0;
  const auto first = session->Start(t);
  EXPECT_TRUE(std::holds_alternative<mk::VersionRequest>(first.at(0)));
  std::vector<mk::Message> burst;
  FcEvent event = session->OnMessage(mk::Version{}, t += 0.01, &burst);
  while (event == FcEvent::kNone && session->phase() == FcPhase::kLabels) {
    const uint8_t index = Only<mk::LabelRequest>(burst).index;
    burst.clear();
    event = session->OnMessage(label_of(index), t += 0.01, &burst);
  }
  *last_burst = burst;
  return event;
}

TEST(FcSessionTest, HandshakeReadsEveryCheckedLabelThenSubscribes) {
  // GIVEN a board with hexsim's debug layout
  FcSession session(SerialConfig{});
  std::vector<uint8_t> requested;
  std::vector<mk::Message> burst;
  // WHEN the handshake runs
  const FcEvent event = Handshake(&session, [&](uint8_t index) {
    requested.push_back(index);
    return layout::BoardLabel(index);
  }, &burst);
  // THEN every checked index was read, in order, and `d` with interval 2 answers the last A
  EXPECT_EQ(event, FcEvent::kHandshakeDone);
  EXPECT_EQ(session.phase(), FcPhase::kRunning);
  EXPECT_EQ(requested, std::vector<uint8_t>(layout::kCheckedIndices.begin(), layout::kCheckedIndices.end()));
  EXPECT_EQ(Only<mk::DebugRequest>(burst).interval_10ms, 2);
}

TEST(FcSessionTest, UnknownLabelIsRefusedNamingIndexExpectedAndActual) {
  FcSession session(SerialConfig{});
  std::vector<mk::Message> burst;
  const FcEvent event = Handshake(&session, [](uint8_t index) {
    return index == layout::kGyroNick ? mk::MakeLabel(index, "Analog16") : layout::BoardLabel(index);
  }, &burst);
  EXPECT_EQ(event, FcEvent::kRefused);
  EXPECT_EQ(session.phase(), FcPhase::kRefused);
  EXPECT_TRUE(burst.empty());  // no `d`: hexfsw never subscribes to a layout it does not know
  EXPECT_THAT(session.refusal(), HasSubstr("16"));
  EXPECT_THAT(session.refusal(), HasSubstr("GyroNick"));
  EXPECT_THAT(session.refusal(), HasSubstr("Analog16"));
}

TEST(FcSessionTest, UnknownProtocolVersionIsRefused) {
  FcSession session(SerialConfig{});
  session.Start(0.0);
  mk::Version version;
  version.proto_major = 10;
  std::vector<mk::Message> burst;
  EXPECT_EQ(session.OnMessage(version, 0.01, &burst), FcEvent::kRefused);
  EXPECT_THAT(session.refusal(), HasSubstr("protocol 10.0"));
  EXPECT_THAT(session.refusal(), HasSubstr("expected protocol 11"));
}

TEST(FcSessionTest, RetriesAndTimesOutInTheConfiguredClock) {
  SerialConfig serial;
  serial.request_retry_s = 0.5;
  serial.startup_timeout_s = 2.0;
  FcSession session(serial);
  session.Start(100.0);
  std::vector<mk::Message> burst;
  EXPECT_FALSE(session.RetryDue(100.4, &burst));
  EXPECT_TRUE(session.RetryDue(100.5, &burst));
  ASSERT_EQ(burst.size(), 1u);
  EXPECT_TRUE(std::holds_alternative<mk::VersionRequest>(burst[0]));
  EXPECT_EQ(session.counters().retries, 1u);
  EXPECT_FALSE(session.StartupTimedOut(101.9));
  EXPECT_TRUE(session.StartupTimedOut(102.1));
}

TEST(FcSessionTest, DebugAnswerEndsWithExternControlAndRenewsTheSubscription) {
  SerialConfig serial;
  serial.debug_renew_s = 1.0;
  FcSession session(serial);
  std::vector<mk::Message> burst;
  ASSERT_EQ(Handshake(&session, [](uint8_t i) { return layout::BoardLabel(i); }, &burst),
            FcEvent::kHandshakeDone);
  const double t0 = 0.01 * (1 + layout::kCheckedIndices.size());
  int renewals = 0;
  for (int k = 1; k <= 100; ++k) {
    const double t = t0 + k * 0.0205;
    burst.clear();
    ASSERT_EQ(session.OnMessage(mk::DebugOut{}, t, &burst), FcEvent::kDebug);
    mk::ExternControl control;
    control.gas = 100;
    session.AnswerDebug(t, control, &burst);
    // The `b` is always last and carries the incrementing, non-zero frame counter.
    const auto& b = std::get<mk::ExternControl>(burst.back());
    EXPECT_EQ(b.frame, k);
    EXPECT_EQ(b.gas, 100);
    if (burst.size() == 2) {
      EXPECT_EQ(std::get<mk::DebugRequest>(burst.front()).interval_10ms, 2);
      ++renewals;
    }
  }
  // 100 frames over 2.05 s: renewed at 1 s and 2 s.
  EXPECT_EQ(renewals, 2);
  EXPECT_EQ(session.counters().renewals, 2u);
  EXPECT_EQ(session.counters().debug_frames, 100u);
}

TEST(FcSessionTest, FrameCounterWrapsSkippingZeroAndConfirmsAreCounted) {
  SerialConfig serial;
  serial.confirm_timeout_frames = 3;
  FcSession session(serial);
  std::vector<mk::Message> burst;
  ASSERT_EQ(Handshake(&session, [](uint8_t i) { return layout::BoardLabel(i); }, &burst),
            FcEvent::kHandshakeDone);
  std::vector<uint8_t> frames;
  for (int k = 0; k < 300; ++k) {
    burst.clear();
    session.AnswerDebug(1.0, mk::ExternControl{}, &burst);
    const uint8_t frame = std::get<mk::ExternControl>(burst.back()).frame;
    frames.push_back(frame);
    // Confirm every frame except each tenth.
    if (k % 10 != 9) session.OnMessage(mk::Confirm{frame}, 1.0, &burst);
  }
  EXPECT_EQ(frames[254], 255);
  EXPECT_EQ(frames[255], 1);  // 0 would ask for no confirm
  EXPECT_EQ(session.counters().confirms, 270u);
  // The unconfirmed ones are counted missing once the next confirm arrives.
  EXPECT_EQ(session.counters().confirms_missing, 29u);
  session.OnMessage(mk::Confirm{77}, 1.0, &burst);
  EXPECT_EQ(session.counters().confirms_unexpected, 1u);
}

TEST(FcSessionTest, ConfirmsNeverSeenTimeOut) {
  SerialConfig serial;
  serial.confirm_timeout_frames = 5;
  FcSession session(serial);
  std::vector<mk::Message> burst;
  ASSERT_EQ(Handshake(&session, [](uint8_t i) { return layout::BoardLabel(i); }, &burst),
            FcEvent::kHandshakeDone);
  for (int k = 0; k < 20; ++k) session.AnswerDebug(1.0, mk::ExternControl{}, &burst);
  EXPECT_EQ(session.counters().confirms_missing, 15u);
  EXPECT_EQ(session.counters().confirms, 0u);
}

TEST(FcSessionTest, UnexpectedMessagesAreIgnoredAndCounted) {
  FcSession session(SerialConfig{});
  session.Start(0.0);
  std::vector<mk::Message> burst;
  EXPECT_EQ(session.OnMessage(mk::DebugOut{}, 0.01, &burst), FcEvent::kNone);
  EXPECT_EQ(session.OnMessage(layout::BoardLabel(3), 0.01, &burst), FcEvent::kNone);
  EXPECT_EQ(session.OnMessage(mk::MotorTestAck{}, 0.01, &burst), FcEvent::kNone);
  EXPECT_TRUE(burst.empty());
  EXPECT_EQ(session.counters().ignored, 3u);
  EXPECT_EQ(session.phase(), FcPhase::kVersion);
}

}  // namespace
}  // namespace hexsim::fsw

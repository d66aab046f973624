// Tests of the emulated board's protocol behaviour in simulation time, without
// physics: the board is driven through Control/Sense with the IMU at rest and level.
// Covers v/V, a/A, d/D (interval, lapse, content, line time), b/B (ExternControl
// semantics, timeout), t/T, corrupt and unknown frames, and the lockstep bookkeeping.
#include "bridge/flightctrl/flightctrl_emulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "bridge/wire/constants.h"
#include "bridge/wire/mk_debug_layout.h"
#include "sim/frames.h"
#include "sim/model_params.h"
#include "sim/world.h"

namespace hexsim::flightctrl {
namespace {

namespace mk = wire::mk;
namespace layout = wire::mk::layout;

constexpr double kDt_s = 0.001;
const double kByte_s = 10.0 / 57600.0;

// Drives one board in 1 ms steps at rest and records what it sends.
class Board {
 public:
  explicit Board(const FlightCtrlParams& p = {}, const RcScript& rc = NeverArmed(),
                 const ImuParams& imu = NoiseFreeImuParams())
      : emu(p, imu, rc, 1) {
    truth.f_frd_m_s2 = Eigen::Vector3d(0.0, 0.0, -9.81);
  truth.battery_V = 14.8;
    truth.battery_V = 14.8;
    emu.Sense(0.0, truth);
  }
  static RcScript NeverArmed() {
    RcScript s;
    s.arm_time_s = INFINITY;
    return s;
  }
  double t() const { return step * kDt_s; }
  // Writes a message from the PC at the current time.
  void Send(const mk::Message& m) {
    const mk::EncodedFrame f = mk::Encode(m, mk::kFcAddress);
    emu.OnRxBytes(f.data(), f.size, t());
  }
  void SendBytes(const std::string& s) {
    emu.OnRxBytes(reinterpret_cast<const uint8_t*>(s.data()), s.size(), t());
  }
  // Steps to `t_end` (one Control, one Sense per step), collecting due frames.
  void RunTo(double t_end) {
    while (t() < t_end - 1e-12) {
      emu.Control(t());
      ++step;
      emu.Sense(t(), truth);
      TxFrame f;
      while (emu.PopDueTx(t(), &f)) {
        sent.push_back(f);
        popped_at.push_back(t());
      }
    }
  }
  std::vector<TxFrame> Sent(char command) const {
    std::vector<TxFrame> out;
    for (const TxFrame& f : sent) {
      if (f.command == command) out.push_back(f);
    }
    return out;
  }
  template <typename T>
  static T As(const TxFrame& f) {
    mk::FrameDecoder dec;
    T msg;
    EXPECT_EQ(dec.Push(f.frame.data(), f.frame.size), f.frame.size);
    EXPECT_TRUE(dec.has_frame());
    EXPECT_TRUE(mk::DecodeAs(dec.frame(), &msg));
    return msg;
  }

  FlightCtrlEmulator emu;
  ImuTruth truth;
  long step = 0;
  std::vector<TxFrame> sent;
  std::vector<double> popped_at;
};

RcScript Armed(double throttle) {
  RcScript s;
  s.arm_time_s = 0.0;
  s.throttle_unit = throttle;
  return s;
}

mk::ExternControl Ext(uint8_t gas, int8_t nick, int8_t roll, int8_t yaw, uint8_t config, uint8_t frame = 0) {
  mk::ExternControl e;
  e.gas = gas;
  e.nick = nick;
  e.roll = roll;
  e.yaw = yaw;
  e.config = config;
  e.frame = frame;
  return e;
}

TEST(FlightCtrlEmulatorTest, VersionRequestIsAnsweredAfterBothLineTimes) {
  Board b;
  b.RunTo(0.1);
  b.Send(mk::VersionRequest{});  // "#bv@x\r", 6 bytes
  b.RunTo(0.2);
  const auto v = b.Sent('V');
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(b.Sent('V')[0].frame.size, 22u);
  EXPECT_NEAR(v[0].queued_s, 0.1 + 6 * kByte_s, 1e-12);
  EXPECT_NEAR(v[0].delivery_s, 0.1 + 28 * kByte_s, 1e-12);
  EXPECT_NEAR(b.popped_at[0], 0.105, 1e-12);  // first step at or after 4.86 ms
  EXPECT_TRUE(v[0].expects_answer);
  EXPECT_EQ(Board::As<mk::Version>(v[0]), FlightCtrlParams{}.version);
  EXPECT_EQ(b.emu.rx_counters().version_request, 1u);
}

TEST(FlightCtrlEmulatorTest, LabelTableMatchesTheDebugLayout) {
  Board b;
  for (uint8_t i = 0; i < 32; ++i) b.Send(mk::LabelRequest{i});
  b.RunTo(1.0);
  const auto a = b.Sent('A');
  ASSERT_EQ(a.size(), 32u);
  std::vector<mk::Label> labels;
  for (size_t i = 0; i < a.size(); ++i) {
    labels.push_back(Board::As<mk::Label>(a[i]));
    EXPECT_EQ(labels.back(), layout::BoardLabel(static_cast<uint8_t>(i)));
  }
  EXPECT_TRUE(layout::CheckLayout(labels).ok) << layout::CheckLayout(labels).error;
  EXPECT_EQ(labels[16].Trimmed(), "GyroNick");
  // Index out of range: counted, not answered.
  b.Send(mk::LabelRequest{32});
  b.RunTo(1.1);
  EXPECT_EQ(b.Sent('A').size(), 32u);
  EXPECT_EQ(b.emu.rx_counters().bad_label_index, 1u);
}

TEST(FlightCtrlEmulatorTest, LabelOverridesPlayABoardWithAnotherLayout) {
  // GIVEN a board whose firmware leaves index 16 unnamed, as the stock firmware does.
  FlightCtrlParams p;
  p.label_overrides[16] = "Analog16";
  Board b(p);
  for (uint8_t i = 0; i < 32; ++i) b.Send(mk::LabelRequest{i});
  b.RunTo(1.0);
  std::vector<mk::Label> labels;
  for (const TxFrame& f : b.Sent('A')) labels.push_back(Board::As<mk::Label>(f));
  ASSERT_EQ(labels.size(), 32u);
  EXPECT_EQ(labels[16].Trimmed(), "Analog16");
  // THEN the layout check an onboard computer runs names the index.
  const layout::LayoutCheck check = layout::CheckLayout(labels);
  EXPECT_FALSE(check.ok);
  EXPECT_NE(check.error.find("16"), std::string::npos) << check.error;
  // A bad override is bad input.
  p.label_overrides[40] = "x";
  EXPECT_THROW(FlightCtrlEmulator(p, ImuParams{}, RcScript{}, 1), std::invalid_argument);
}

// Frames sent on a firmware timer of `ticks` (SetDelay(ticks) from each send, ticks of
// 1.024 ms) follow each other after ticks + 1 to ticks + 2 ticks, on the next 1 ms step.
void ExpectFirmwareTimerGaps(const std::vector<TxFrame>& frames, int ticks) {
  for (size_t i = 1; i < frames.size(); ++i) {
    const double gap = frames[i].queued_s - frames[i - 1].queued_s;
    EXPECT_GE(gap, (ticks + 1) * 0.001024 - 1e-9) << i;
    EXPECT_LE(gap, (ticks + 2) * 0.001024 + 0.001 + 1e-9) << i;
  }
}

TEST(FlightCtrlEmulatorTest, DebugFramesComeAtTheRequestedIntervalWithLineTime) {
  Board b;
  b.RunTo(0.5);
  b.Send(mk::DebugRequest{2});  // 2 x 10.24 ms
  b.RunTo(1.5);
  const auto d = b.Sent('D');
  // First D at once (first step after the request's 10-byte line time, 1.74 ms), then
  // each one 21 to 22 firmware ticks of 1.024 ms after the previous one (SetDelay(20)
  // from the moment it went out), on the first 1 ms step after that.
  ASSERT_GE(d.size(), 44u);
  EXPECT_LE(d.size(), 47u);
  EXPECT_NEAR(d[0].queued_s, 0.502, 1e-9);
  for (size_t i = 0; i < d.size(); ++i) {
    EXPECT_EQ(d[i].frame.size, 94u);
    EXPECT_NEAR(d[i].delivery_s - d[i].queued_s, 94 * kByte_s, 1e-12);
  }
  ExpectFirmwareTimerGaps(d, 20);
  const double mean_gap = (d.back().queued_s - d.front().queued_s) / (d.size() - 1);
  EXPECT_NEAR(mean_gap, 21.5 * 0.001024, 0.0008);
  EXPECT_DOUBLE_EQ(b.emu.debug_interval_s(), 2 * mk::kIntervalUnitS);
}

TEST(FlightCtrlEmulatorTest, Data3dFramesFollowTheFirmwareTimerToo) {
  Board b;
  b.RunTo(0.5);
  b.Send(mk::Data3dRequest{5});  // 5 x 10.24 ms
  b.RunTo(2.5);
  const auto c = b.Sent('C');
  ASSERT_GE(c.size(), 36u);
  EXPECT_LE(c.size(), 39u);
  ExpectFirmwareTimerGaps(c, 50);
}

TEST(FlightCtrlEmulatorTest, DebugSubscriptionLapsesAfterFourSecondsUnlessRenewed) {
  Board b;
  b.Send(mk::DebugRequest{10});
  b.RunTo(6.0);
  auto d = b.Sent('D');
  ASSERT_FALSE(d.empty());
  EXPECT_LE(d.back().queued_s, 4.0 + 0.0001);
  EXPECT_GT(d.back().queued_s, 4.0 - 0.1025);
  EXPECT_EQ(b.emu.debug_interval_s(), 0.0);

  // Renewed every 3 s it keeps going.
  Board r;
  r.Send(mk::DebugRequest{10});
  r.RunTo(3.0);
  r.Send(mk::DebugRequest{10});
  r.RunTo(6.0);
  r.Send(mk::DebugRequest{10});
  r.RunTo(8.0);
  d = r.Sent('D');
  EXPECT_GT(d.back().queued_s, 8.0 - 0.0163 - 0.1024);  // popped once delivered
  // The renewal keeps the phase: no extra frame at the renewal.
  for (size_t i = 1; i < d.size(); ++i) EXPECT_GE(d[i].queued_s - d[i - 1].queued_s, 0.102 - 1e-9);
}

TEST(FlightCtrlEmulatorTest, IntervalZeroStopsDebugFrames) {
  Board b;
  b.Send(mk::DebugRequest{5});
  b.RunTo(1.0);
  b.Send(mk::DebugRequest{0});
  b.RunTo(2.0);
  const auto d = b.Sent('D');
  ASSERT_FALSE(d.empty());
  EXPECT_LT(d.back().queued_s, 1.001);
}

TEST(FlightCtrlEmulatorTest, DebugContentAtRestFollowsTheLayout) {
  Board b;
  b.Send(mk::DebugRequest{2});
  b.RunTo(0.2);
  const auto d = b.Sent('D');
  ASSERT_GE(d.size(), 3u);
  for (size_t i = 0; i < d.size(); ++i) {
    const mk::DebugOut o = Board::As<mk::DebugOut>(d[i]);
    EXPECT_EQ(o.analog[layout::kAccZ], -981);
    EXPECT_EQ(o.analog[layout::kAccNick], 0);
    EXPECT_EQ(o.analog[layout::kAccRoll], 0);
    EXPECT_EQ(o.analog[layout::kAngleNick], 0);
    EXPECT_EQ(o.analog[layout::kAngleRoll], 0);
    EXPECT_EQ(o.analog[layout::kGyroNick], 0);
    EXPECT_EQ(o.analog[layout::kGas], 0);
    EXPECT_EQ(o.analog[layout::kVoltage], 148);
    for (uint8_t m : layout::kMotorIndex) EXPECT_EQ(o.analog[m], 0);
    EXPECT_EQ(o.analog[layout::kImuSample], static_cast<int16_t>(i));
  }
}

TEST(FlightCtrlEmulatorTest, DebugVoltageIsTheSampledBatteryVoltage) {
  // GIVEN a board whose ADC sees 15.27 V, then 13.64 V
  Board b;
  b.truth.battery_V = 15.27;
  b.Send(mk::DebugRequest{2});
  b.RunTo(0.1);
  b.truth.battery_V = 13.64;
  b.RunTo(0.2);
  // THEN the D frames it sends carry them in 0.1 V
  const auto d = b.Sent('D');
  ASSERT_GE(d.size(), 6u);
  EXPECT_EQ(Board::As<mk::DebugOut>(d[1]).analog[layout::kVoltage], 153);  // d[0] left before the next sample
  EXPECT_EQ(Board::As<mk::DebugOut>(d.back()).analog[layout::kVoltage], 136);
}

TEST(FlightCtrlEmulatorTest, LowBatteryWarningAsTheFirmware) {
  // GIVEN a 4S pack (14.8 V at the board's first sample, so four cells counted;
  // UnterspannungsWarnung 33: 3.3 V per cell), at 16.0 V
  Board b;
  b.truth.battery_V = 16.0;
  b.RunTo(1.0);
  EXPECT_NEAR(b.emu.low_voltage_threshold_V(), 13.2, 1e-12);
  EXPECT_FALSE(b.emu.low_battery());
  EXPECT_FALSE(b.emu.beeping());
  // WHEN it sags to 13.1 V THEN within one 20 ms check the flag is set and it beeps
  b.truth.battery_V = 13.1;
  b.RunTo(1.03);
  EXPECT_TRUE(b.emu.low_battery());
  EXPECT_TRUE(b.emu.beeping());
  // WHEN it recovers THEN the flag holds until the 6 s of beeping are over
  b.truth.battery_V = 14.0;
  b.RunTo(6.9);
  EXPECT_TRUE(b.emu.low_battery());
  b.RunTo(7.1);
  EXPECT_FALSE(b.emu.beeping());
  EXPECT_FALSE(b.emu.low_battery());
}

TEST(FlightCtrlEmulatorTest, LowVoltageWarningOf50OrMoreIsThePackVoltage) {
  FlightCtrlParams p;
  p.low_voltage_warning_0p1V = 105;
  Board b(p);
  b.truth.battery_V = 12.6;
  b.RunTo(0.5);
  EXPECT_NEAR(b.emu.low_voltage_threshold_V(), 10.5, 1e-12);
  EXPECT_FALSE(b.emu.low_battery());
  b.truth.battery_V = 10.4;
  b.RunTo(0.6);
  EXPECT_TRUE(b.emu.low_battery());
}

TEST(FlightCtrlEmulatorTest, DebugContentScalesRatesAndForces) {
  Board b;
  b.truth.w_frd_rad_s = Eigen::Vector3d(0.1234, -0.5, 1.0);
  b.truth.f_frd_m_s2 = Eigen::Vector3d(0.31, -0.42, -9.7);
  b.RunTo(0.5);  // filters settle
  const mk::DebugOut o = b.emu.MakeDebugOut();
  EXPECT_EQ(o.analog[layout::kGyroRoll], 123);
  EXPECT_EQ(o.analog[layout::kGyroNick], -500);
  EXPECT_EQ(o.analog[layout::kYawGyro], 1000);
  EXPECT_EQ(o.analog[layout::kAccNick], 31);
  EXPECT_EQ(o.analog[layout::kAccRoll], -42);
  EXPECT_EQ(o.analog[layout::kAccZ], -970);
}

TEST(FlightCtrlEmulatorTest, ExternControlThrottleIsTheLowerOfRcAndGas) {
  for (double rc_throttle : {200.0, 80.0}) {
    Board b(FlightCtrlParams{}, Armed(rc_throttle));
    b.RunTo(0.1);
    b.Send(Ext(100, 10, -5, 3, 0x01));
    b.RunTo(0.2);
    ASSERT_TRUE(b.emu.external_control_active());
    EXPECT_DOUBLE_EQ(b.emu.stick_setpoint().gas_unit, std::min(rc_throttle, 100.0));
    EXPECT_DOUBLE_EQ(b.emu.stick_setpoint().nick_stick, 10.0 * FlightCtrlParams{}.stick_p);
    EXPECT_DOUBLE_EQ(b.emu.stick_setpoint().roll_stick, -5.0 * FlightCtrlParams{}.stick_p);
    EXPECT_DOUBLE_EQ(b.emu.stick_setpoint().yaw_stick, 3.0);
    EXPECT_DOUBLE_EQ(b.emu.inner_loop().gas_in_use_unit(), std::min(rc_throttle, 100.0));
  }
}

TEST(FlightCtrlEmulatorTest, ExternControlSticksAddToThePilotsSticks) {
  FlightCtrlParams p;
  p.stick_p = 2.0;
  RcScript rc = Armed(200.0);
  rc.events = {{0.0, RcChannel::kNick, 7.0, 0.0}, {0.0, RcChannel::kYaw, -4.0, 0.0}};
  Board b(p, rc);
  b.Send(Ext(150, 10, 0, 3, 0x01));
  b.RunTo(0.1);
  EXPECT_DOUBLE_EQ(b.emu.stick_setpoint().nick_stick, 7.0 + 2.0 * 10.0);
  EXPECT_DOUBLE_EQ(b.emu.stick_setpoint().yaw_stick, -4.0 + 3.0);
}

TEST(FlightCtrlEmulatorTest, ExternControlIgnoredWithoutConfigBitOrWithSettingAt128OrBelow) {
  struct Case {
    int external_control;
    uint8_t config;
    bool switch_on;
    bool active;
  };
  for (const Case c : {Case{248, 0x00, true, false}, Case{128, 0x01, true, false}, Case{100, 0x01, true, false},
                       Case{129, 0x01, true, true}, Case{200, 0x01, false, true}, Case{248, 0x01, false, false},
                       Case{248, 0x01, true, true}, Case{249, 0x01, true, false}}) {
    FlightCtrlParams p;
    p.external_control = c.external_control;
    RcScript rc = Armed(200.0);
    rc.external_switch_on = c.switch_on;
    Board b(p, rc);
    b.Send(Ext(90, 20, 20, 20, c.config));
    b.RunTo(0.1);
    EXPECT_EQ(b.emu.external_control_active(), c.active)
        << "ExternalControl " << c.external_control << " config " << int(c.config) << " switch " << c.switch_on;
    EXPECT_DOUBLE_EQ(b.emu.stick_setpoint().gas_unit, c.active ? 90.0 : 200.0);
    EXPECT_DOUBLE_EQ(b.emu.stick_setpoint().nick_stick, c.active ? 20.0 : 0.0);
  }
}

TEST(FlightCtrlEmulatorTest, ExternalControlDropsFiveSecondsAfterTheLastPcFrame) {
  Board b(FlightCtrlParams{}, Armed(200.0));
  b.RunTo(1.0);
  b.Send(Ext(100, 0, 0, 0, 0x01));  // takes effect at 1.0 + 22 byte times
  const double te = 1.0 + 22 * kByte_s;
  b.RunTo(te + 5.05);
  EXPECT_TRUE(b.emu.external_control_active());
  EXPECT_DOUBLE_EQ(b.emu.stick_setpoint().gas_unit, 100.0);
  b.RunTo(te + 5.15);
  EXPECT_FALSE(b.emu.external_control_active());
  // Back on the pilot's throttle alone, as the report warns.
  EXPECT_DOUBLE_EQ(b.emu.stick_setpoint().gas_unit, 200.0);
  // A new frame restores it.
  b.Send(Ext(110, 0, 0, 0, 0x01));
  b.RunTo(te + 5.2);
  EXPECT_TRUE(b.emu.external_control_active());
  EXPECT_DOUBLE_EQ(b.emu.stick_setpoint().gas_unit, 110.0);
}

TEST(FlightCtrlEmulatorTest, ExternControlTakesEffectOnlyAfterItsLineTime) {
  Board b(FlightCtrlParams{}, Armed(200.0));
  b.RunTo(1.0);
  b.Send(Ext(100, 0, 0, 0, 0x01));  // 22 bytes: 3.82 ms on the line
  b.RunTo(1.003);
  EXPECT_FALSE(b.emu.external_control_active());
  b.RunTo(1.004);
  EXPECT_TRUE(b.emu.external_control_active());
}

TEST(FlightCtrlEmulatorTest, ConfirmSentOnlyWhenFrameIsNonZero) {
  Board b;
  b.Send(Ext(100, 0, 0, 0, 0x01, 0));
  b.RunTo(0.1);
  EXPECT_TRUE(b.Sent('B').empty());
  b.Send(Ext(100, 0, 0, 0, 0x01, 1));
  b.RunTo(0.2);
  const auto c = b.Sent('B');
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(Board::As<mk::Confirm>(c[0]).frame, 1);
  EXPECT_EQ(c[0].frame.str(), "#bB=M==DH\r");  // DESIGN.md known-good frame
  EXPECT_FALSE(c[0].expects_answer);
}

TEST(FlightCtrlEmulatorTest, MotorTestOnlyWithMotorsOff) {
  Board off;
  mk::MotorTest t;
  for (int i = 0; i < 6; ++i) t.motor[i] = static_cast<uint8_t>(10 * (i + 1));
  off.Send(t);
  off.RunTo(0.1);
  ASSERT_EQ(off.Sent('T').size(), 1u);
  EXPECT_EQ(off.Sent('T')[0].frame.str(), "#bT@V\r");  // DESIGN.md known-good frame
  EXPECT_EQ(off.emu.motor_setpoints_unit()[5], 60.0);
  off.RunTo(0.7);  // the test values time out
  EXPECT_EQ(off.emu.motor_setpoints_unit()[5], 0.0);

  Board on(FlightCtrlParams{}, Armed(200.0));
  on.RunTo(0.1);
  on.Send(t);
  on.RunTo(0.2);
  EXPECT_TRUE(on.Sent('T').empty());
  EXPECT_EQ(on.emu.rx_counters().motor_test_refused, 1u);
  EXPECT_NE(on.emu.motor_setpoints_unit()[5], 60.0);
}

TEST(FlightCtrlEmulatorTest, MotorsOffUntilArmedThenIdleAtGasMin) {
  RcScript rc = Armed(0.0);
  rc.arm_time_s = 1.0;
  Board b(FlightCtrlParams{}, rc);
  b.RunTo(0.9);
  for (double m : b.emu.motor_setpoints_unit()) EXPECT_EQ(m, 0.0);
  EXPECT_FALSE(b.emu.armed());
  b.RunTo(1.1);
  EXPECT_TRUE(b.emu.armed());
  for (double m : b.emu.motor_setpoints_unit()) EXPECT_EQ(m, FlightCtrlParams{}.gas_min_unit);
}

// Encodes a frame with any command letter and payload.
std::string RawFrame(char address_char, char command, const std::vector<uint8_t>& payload) {
  const mk::EncodedFrame f =
      mk::EncodeFrame(static_cast<uint8_t>(address_char - 'a'), command, payload.data(), payload.size());
  return f.str();
}

TEST(FlightCtrlEmulatorTest, CorruptTruncatedAndUnknownFramesAreCountedAndIgnored) {
  Board b(FlightCtrlParams{}, Armed(200.0));
  const std::string good_b = mk::Encode(Ext(50, 0, 0, 0, 0x01, 9)).str();
  std::string bad_crc = good_b;
  bad_crc[bad_crc.size() - 2] = bad_crc[bad_crc.size() - 2] == '=' ? '>' : '=';
  b.SendBytes(bad_crc);                                         // bad CRC
  b.SendBytes(good_b.substr(0, 10));                            // truncated by the next '#'
  b.SendBytes(RawFrame('b', 'x', {1, 2, 3}));                   // unknown command
  b.SendBytes(RawFrame('b', 'b', {1, 2, 3}));                   // ExternControl, payload too short
  b.SendBytes(mk::Encode(mk::DebugOut{}).str());                // a board message sent to the board
  b.SendBytes(RawFrame('c', 'v', {}));                          // addressed to another board
  b.SendBytes(std::string("\x01\xff garbage \r\r", 13));       // noise between frames
  b.SendBytes(good_b.substr(0, 5) + "\x80" + good_b.substr(6));  // a byte not allowed in a frame
  b.RunTo(0.5);
  const FlightCtrlRxCounters& c = b.emu.rx_counters();
  EXPECT_EQ(c.framing.bad_crc, 1u);
  EXPECT_GE(c.framing.truncated, 1u);
  EXPECT_EQ(c.framing.bad_char, 1u);
  EXPECT_EQ(c.framing.other_address, 1u);
  EXPECT_EQ(c.unknown_command, 1u);
  EXPECT_EQ(c.payload_too_short, 1u);
  EXPECT_EQ(c.unexpected_command, 1u);
  EXPECT_GE(c.rejected(), 6u);
  // Nothing was taken: no ExternControl, no answers.
  EXPECT_FALSE(b.emu.last_extern_control().has_value());
  EXPECT_EQ(c.extern_control, 0u);
  EXPECT_TRUE(b.sent.empty());
  // The decoder is back in sync: a good frame right after is taken.
  b.SendBytes(good_b);
  b.RunTo(0.6);
  EXPECT_TRUE(b.emu.external_control_active());
  EXPECT_EQ(b.Sent('B').size(), 1u);
}

TEST(FlightCtrlEmulatorTest, AwaitsTheAnswerToEveryVAndD) {
  Board b;
  b.Send(mk::VersionRequest{});
  b.RunTo(0.1);
  ASSERT_EQ(b.sent.size(), 1u);
  EXPECT_TRUE(b.emu.awaiting_answer());
  b.Send(mk::LabelRequest{0});  // any request answers a V
  EXPECT_FALSE(b.emu.awaiting_answer());
  b.RunTo(0.2);
  EXPECT_TRUE(b.emu.awaiting_answer());  // the A
  b.Send(mk::DebugRequest{2});
  EXPECT_FALSE(b.emu.awaiting_answer());
  b.RunTo(0.219);  // D queued at 0.202, 16.3 ms on the line
  ASSERT_EQ(b.Sent('D').size(), 1u);
  EXPECT_TRUE(b.emu.awaiting_answer());
  b.Send(mk::DebugRequest{2});  // housekeeping does not answer a D ...
  b.Send(mk::VersionRequest{});
  EXPECT_TRUE(b.emu.awaiting_answer());
  b.Send(Ext(0, 0, 0, 0, 0));  // ... the `b` does
  EXPECT_FALSE(b.emu.awaiting_answer());
}

TEST(FlightCtrlEmulatorTest, ALostFrameIsNotAwaitedButTheOnesBeforeItStillAre) {
  Board b;
  b.Send(mk::VersionRequest{});
  b.RunTo(0.1);
  ASSERT_EQ(b.sent.size(), 1u);
  b.emu.LoseLastPopped();  // the V never reached the PC
  EXPECT_FALSE(b.emu.awaiting_answer());
  // A frame popped after an awaited one: losing it keeps the first one awaited.
  b.Send(mk::VersionRequest{});
  b.RunTo(0.2);
  ASSERT_EQ(b.sent.size(), 2u);
  b.Send(mk::DebugRequest{2});
  b.Send(Ext(0, 0, 0, 0, 0x01, 7));
  // The D goes out first; the B for frame 7 waits for the line and follows it.
  while (b.Sent('B').empty() && b.t() < 0.3) b.RunTo(b.t() + 0.001);
  ASSERT_EQ(b.Sent('D').size(), 1u);
  ASSERT_EQ(b.sent.back().command, 'B');
  b.emu.LoseLastPopped();  // a B awaits nothing: the D still does
  EXPECT_TRUE(b.emu.awaiting_answer());
  b.emu.LoseLastPopped();  // twice in a row changes nothing more
  EXPECT_TRUE(b.emu.awaiting_answer());
}

TEST(FlightCtrlEmulatorTest, FramesFromTheBoardNeverOverlapOnTheLine) {
  Board b(FlightCtrlParams{}, Armed(200.0));
  b.Send(mk::DebugRequest{1});  // 10.24 ms: faster than a D frame takes on the line
  for (int k = 0; k < 100; ++k) {
    b.RunTo(0.01 * (k + 1));
    b.Send(Ext(100, 0, 0, 0, 0x01, static_cast<uint8_t>(k + 1)));
    if (k % 10 == 0) b.Send(mk::VersionRequest{});
  }
  b.RunTo(1.5);
  ASSERT_GT(b.sent.size(), 100u);
  for (size_t i = 1; i < b.sent.size(); ++i) {
    const double start = b.sent[i].delivery_s - b.sent[i].frame.size * kByte_s;
    EXPECT_GE(start, b.sent[i - 1].delivery_s - 1e-12) << i;
  }
  // D frames are limited by the line (16.3 ms each), not by the 10.24 ms interval.
  const auto d = b.Sent('D');
  for (size_t i = 1; i < d.size(); ++i) EXPECT_GE(d[i].queued_s - d[i - 1].queued_s, 94 * kByte_s - 1e-12);
}

TEST(FlightCtrlEmulatorTest, WorldTruthConvertsFromFluToFrd) {
  sim::TruthState t;
  t.w_flu_rad_s = Eigen::Vector3d(0.1, 0.2, 0.3);
  t.f_imu_flu_m_s2 = Eigen::Vector3d(1.0, 2.0, 9.81);  // FLU: up-pointing at rest
  t.omega.fill(100.0);
  const ImuTruth f = ImuTruthFromWorld(t);
  EXPECT_EQ(f.w_frd_rad_s, Eigen::Vector3d(0.1, -0.2, -0.3));
  EXPECT_EQ(f.f_frd_m_s2, Eigen::Vector3d(1.0, -2.0, -9.81));
  EXPECT_EQ(f.omega_unit[5], 100.0);
}

// Roll phi and nick theta of body FRD w.r.t. NED from the world's FLU -> z-up attitude.
void TruthEuler(const sim::TruthState& t, double* phi, double* theta) {
  const Eigen::Matrix3d R_ned_frd = sim::NedFrdFromWorldFlu(t.q_world_flu.toRotationMatrix());
  *theta = -std::asin(std::clamp(R_ned_frd(2, 0), -1.0, 1.0));
  *phi = std::atan2(R_ned_frd(2, 1), R_ned_frd(2, 2));
}

// Flies the real World with the board in the loop and a constant ExternControl.
struct HoverResult {
  double max_abs_phi_deg = 0.0;
  double max_abs_theta_deg = 0.0;
  double z_start_m = 0.0;
  double z_end_m = 0.0;
  bool external_all_along = true;
};

HoverResult FlyConstantExternControl(const ImuParams& imu, uint8_t gas, double duration_s) {
  auto world = sim::World::Load(sim::DefaultRoomModelPath());
  const double omega_h = std::sqrt(world->params().mass_kg * world->gravity_m_s2() / (6.0 * world->params().k_F));
  world->Reset(Eigen::Vector3d(0.0, 0.0, 1.5), 0.0, omega_h);
  // A kick of the body rates, so that the loop has something to hold.
  world->SetState(Eigen::Vector3d(0.0, 0.0, 1.5), Eigen::Quaterniond::Identity(), Eigen::Vector3d::Zero(),
                  Eigen::Vector3d(0.1, -0.1, 0.05));
  RcScript rc;
  rc.arm_time_s = 0.0;
  rc.throttle_unit = 200.0;
  FlightCtrlEmulator emu(FlightCtrlParams{}, imu, rc, 7);
  const mk::EncodedFrame b = mk::Encode(Ext(gas, 0, 0, 0, 0x01), mk::kFcAddress);
  HoverResult r;
  r.z_start_m = world->Truth().p_world_m.z();
  emu.OnRxBytes(b.data(), b.size, 0.0);
  emu.AfterPhysicsStep(*world);
  for (long k = 0; world->time_s() < duration_s; ++k) {
    if (k % 100 == 0) emu.OnRxBytes(b.data(), b.size, world->time_s());  // 10 Hz, like hexfsw
    emu.BeforePhysicsStep(*world);
    world->Step();
    emu.AfterPhysicsStep(*world);
    if (world->time_s() > 0.01) r.external_all_along &= emu.external_control_active();
    double phi, theta;
    TruthEuler(world->Truth(), &phi, &theta);
    r.max_abs_phi_deg = std::max(r.max_abs_phi_deg, std::abs(phi) * 180.0 / kPi);
    r.max_abs_theta_deg = std::max(r.max_abs_theta_deg, std::abs(theta) * 180.0 / kPi);
  }
  r.z_end_m = world->Truth().p_world_m.z();
  EXPECT_EQ(world->data()->warning[mjWARN_BADQACC].number, 0);
  return r;
}

TEST(FlightCtrlEmulatorWorldTest, ConstantHoverExternControlHoldsLevelFor10s) {
  // GIVEN the real World in the air with a 0.1 rad/s kick on roll and pitch, RC armed
  // with throttle 200, a constant hover ExternControl (Gas = omega_h rounded) resent
  // at 10 Hz, and a noise-free IMU.
  const HoverResult r = FlyConstantExternControl(NoiseFreeImuParams(), 139, 10.0);
  // THEN the board takes the kick out and holds level attitude on the computer's
  // throttle all along.
  EXPECT_TRUE(r.external_all_along);
  EXPECT_LT(r.max_abs_phi_deg, 0.5);
  EXPECT_LT(r.max_abs_theta_deg, 0.5);
  EXPECT_GT(r.max_abs_phi_deg, 0.05);  // the kick did move it
  // Gas 139 against omega_h = 138.7: a slow climb, no fall.
  EXPECT_GT(r.z_end_m, r.z_start_m - 0.1);
  EXPECT_LT(r.z_end_m, r.z_start_m + 5.0);
}

TEST(FlightCtrlEmulatorWorldTest, DefaultImuKeepsTheVehicleUnderControl) {
  // With the default IMU the board's attitude drifts at about its gyro bias: in hover
  // the accelerometers see thrust and rotor drag, not tilt (the report's point), so
  // the drift compensation cannot see it quickly. Without an outer loop the tilt grows
  // by about 0.3 deg/s here, and stays bounded.
  const HoverResult r = FlyConstantExternControl(ImuParams{}, 139, 5.0);
  EXPECT_TRUE(r.external_all_along);
  EXPECT_LT(r.max_abs_phi_deg, 5.0);
  EXPECT_LT(r.max_abs_theta_deg, 5.0);
}

}  // namespace
}  // namespace hexsim::flightctrl

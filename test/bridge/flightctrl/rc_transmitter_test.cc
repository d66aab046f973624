// Tests of the scripted RC transmitter: arming window, steps, ramps, interrupted
// ramps, event ordering and script validation.
#include "bridge/flightctrl/rc_transmitter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

namespace hexsim::flightctrl {
namespace {

TEST(RcTransmitterTest, ArmsAndDisarmsAtTheScriptedTimes) {
  RcScript s;
  s.arm_time_s = 1.0;
  s.disarm_time_s = 5.0;
  const RcTransmitter rc(s);
  EXPECT_FALSE(rc.At(0.999).armed);
  EXPECT_TRUE(rc.At(1.0).armed);
  EXPECT_TRUE(rc.At(4.999).armed);
  EXPECT_FALSE(rc.At(5.0).armed);
}

TEST(RcTransmitterTest, NeverArmsWithInfiniteArmTime) {
  RcScript s;
  s.arm_time_s = INFINITY;
  EXPECT_FALSE(RcTransmitter(s).At(1e6).armed);
}

TEST(RcTransmitterTest, StepsAndRampsFromTheValueInForce) {
  // GIVEN throttle 200, a pilot takeover ramping it to 100 over 2 s from t = 10,
  // and a nick input step at 11 s.
  RcScript s;
  s.throttle_unit = 200.0;
  s.events = {{11.0, RcChannel::kNick, -20.0, 0.0}, {10.0, RcChannel::kThrottle, 100.0, 2.0}};
  const RcTransmitter rc(s);
  EXPECT_DOUBLE_EQ(rc.At(9.0).throttle_unit, 200.0);
  EXPECT_DOUBLE_EQ(rc.At(11.0).throttle_unit, 150.0);
  EXPECT_DOUBLE_EQ(rc.At(13.0).throttle_unit, 100.0);
  EXPECT_DOUBLE_EQ(rc.At(10.9).nick_stick, 0.0);
  EXPECT_DOUBLE_EQ(rc.At(11.0).nick_stick, -20.0);
  EXPECT_DOUBLE_EQ(rc.At(11.0).roll_stick, 0.0);
}

TEST(RcTransmitterTest, LaterEventInterruptsARamp) {
  RcScript s;
  s.throttle_unit = 0.0;
  s.events = {{0.0, RcChannel::kThrottle, 200.0, 4.0}, {1.0, RcChannel::kThrottle, 0.0, 1.0}};
  const RcTransmitter rc(s);
  EXPECT_DOUBLE_EQ(rc.At(1.0).throttle_unit, 50.0);
  EXPECT_DOUBLE_EQ(rc.At(1.5).throttle_unit, 25.0);
  EXPECT_DOUBLE_EQ(rc.At(3.0).throttle_unit, 0.0);
}

TEST(RcTransmitterTest, ExternalSwitchReadsAsChannelValue) {
  RcScript s;
  s.external_switch_on = true;
  s.events = {{2.0, RcChannel::kExternalSwitch, 0.0, 0.0}};
  const RcTransmitter rc(s);
  EXPECT_TRUE(rc.At(1.0).external_switch_on);
  EXPECT_EQ(rc.At(1.0).external_switch_channel(), 255);
  EXPECT_FALSE(rc.At(2.0).external_switch_on);
  EXPECT_EQ(rc.At(2.0).external_switch_channel(), 0);
}

TEST(RcTransmitterTest, RejectsBadScriptsNamingTheField) {
  RcScript s;
  s.events = {{1.0, RcChannel::kYaw, 0.0, 0.0}, {2.0, RcChannel::kRoll, 300.0, 0.0}};
  try {
    RcTransmitter rc(s);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("events[1].value"), std::string::npos) << e.what();
  }
  s.events = {{-1.0, RcChannel::kYaw, 0.0, 0.0}};
  EXPECT_THROW(RcTransmitter{s}, std::invalid_argument);
  s.events = {{1.0, RcChannel::kYaw, 0.0, -0.5}};
  EXPECT_THROW(RcTransmitter{s}, std::invalid_argument);
  s.events.clear();
  s.throttle_unit = 256.0;
  EXPECT_THROW(RcTransmitter{s}, std::invalid_argument);
  s.throttle_unit = 100.0;
  s.arm_time_s = NAN;
  EXPECT_THROW(RcTransmitter{s}, std::invalid_argument);
}

}  // namespace
}  // namespace hexsim::flightctrl

// Tests of the serial line timing: 10 bits per byte, frames queue and never overlap.
#include "bridge/flightctrl/serial_line.h"

#include <gtest/gtest.h>

namespace hexsim::flightctrl {
namespace {

TEST(SerialLineTest, ByteTakesTenBitTimes) {
  const SerialLine line(57600);
  EXPECT_DOUBLE_EQ(line.byte_time_s(), 10.0 / 57600.0);
}

TEST(SerialLineTest, DebugFrameTakesAbout16Ms) {
  SerialLine line(57600);
  const double done = line.Transmit(1.0, 94);
  EXPECT_NEAR(done - 1.0, 0.016319, 1e-6);
  EXPECT_FALSE(line.IdleAt(1.01));
  EXPECT_TRUE(line.IdleAt(done));
}

TEST(SerialLineTest, FramesQueueBackToBackAndNeverOverlap) {
  SerialLine line(57600);
  const double bt = line.byte_time_s();
  const double a = line.Transmit(0.0, 94);
  const double b = line.Transmit(0.001, 10);  // queued while the first is on the line
  EXPECT_DOUBLE_EQ(a, 94 * bt);
  EXPECT_DOUBLE_EQ(b, a + 10 * bt);
  const double c = line.Transmit(1.0, 22);  // idle line: starts at once
  EXPECT_DOUBLE_EQ(c, 1.0 + 22 * bt);
}

}  // namespace
}  // namespace hexsim::flightctrl

#include "sim/app/wall_clock.h"

#include <gtest/gtest.h>
#include <unistd.h>

namespace hexsim::app {
namespace {

TEST(WallClockTest, NeverDecreasesAndAdvancesWithRealTime) {
  // GIVEN a reading, WHEN 20 ms of real time pass, THEN the clock has advanced by them
  const double start_s = WallNow_s();
  double last_s = start_s;
  for (int i = 0; i < 1000; ++i) {
    const double now_s = WallNow_s();
    EXPECT_GE(now_s, last_s);
    last_s = now_s;
  }
  usleep(20000);
  const double waited_s = WallNow_s() - start_s;
  EXPECT_GE(waited_s, 0.02);
  EXPECT_LT(waited_s, 10.0);
}

}  // namespace
}  // namespace hexsim::app

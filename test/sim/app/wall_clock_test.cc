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

TEST(RealtimePacerTest, WaitsForTheWallInstantOfASimTimeAndNotForAPastOne) {
  // GIVEN a pacer whose sim time 0 is now
  const RealtimePacer pacer(WallNow_s());
  // WHEN it waits for sim time 0.02 s, THEN at least 20 ms of wall time have passed
  pacer.WaitUntil(0.02);
  EXPECT_GE(WallNow_s(), pacer.wall_at_sim_zero_s() + 0.02);
  // WHEN a pacer whose sim time 0 was 100 s ago waits for sim time 50 s, THEN it returns
  // without sleeping the 50 s
  const RealtimePacer behind(WallNow_s() - 100.0);
  const double before_s = WallNow_s();
  behind.WaitUntil(50.0);
  EXPECT_LT(WallNow_s() - before_s, 10.0);
}

}  // namespace
}  // namespace hexsim::app

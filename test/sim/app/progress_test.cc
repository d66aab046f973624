#include "sim/app/progress.h"

#include <gtest/gtest.h>

namespace hexsim::app {
namespace {

ProgressStatus Hovering() {
  ProgressStatus s;
  s.scenario = "hover";
  s.t_s = 12.345;
  s.duration_s = 30.0;
  s.wall_s = 0.25;
  s.p_ned_m = Eigen::Vector3d(1.0, -0.5, -1.2);
  s.on_ground = false;
  s.external_control = true;
  return s;
}

TEST(FormatProgressTest, ShowsTimesTruePositionAndTheBoardsState) {
  // GIVEN a vehicle hovering at 12.345 s of a 30 s flight, run 0.25 s of wall time
  // WHEN its progress line is formatted
  const std::string line = FormatProgress(Hovering());
  // THEN it has the times, the real-time factor 12.345 / 0.25, the NED position, air, ext on
  EXPECT_EQ(line, "hover  t=  12.35/30 s  rtf=  49.4x  ned +1.00 -0.50 -1.20 m  air     ext=on ");
}

TEST(FormatProgressTest, OnTheGroundWithoutExternalControlAndWithFaults) {
  ProgressStatus s = Hovering();
  s.p_ned_m = Eigen::Vector3d(0.0, 0.0, 0.0);
  s.on_ground = true;
  s.external_control = false;
  s.faults = "motor_failure,serial_stall";
  EXPECT_EQ(FormatProgress(s),
            "hover  t=  12.35/30 s  rtf=  49.4x  ned +0.00 +0.00 +0.00 m  ground  ext=off"
            "  fault: motor_failure,serial_stall");
}

TEST(FormatProgressTest, NoWallTimeYetGivesAFiniteFactor) {
  ProgressStatus s = Hovering();
  s.t_s = 0.0;
  s.wall_s = 0.0;
  EXPECT_NE(FormatProgress(s).find("rtf=   0.0x"), std::string::npos) << FormatProgress(s);
}

TEST(ProgressPacerTest, FirstLineThenOnePerPeriodAndAlwaysTheFinalOne) {
  // GIVEN a pacer of 0.25 s
  ProgressPacer pacer(0.25);
  // THEN the first line is due, lines within the period are not, the next one after
  // it is, and the final line is due whenever it comes
  EXPECT_TRUE(pacer.Due(100.0, false));
  EXPECT_FALSE(pacer.Due(100.1, false));
  EXPECT_FALSE(pacer.Due(100.249, false));
  EXPECT_TRUE(pacer.Due(100.25, false));
  EXPECT_FALSE(pacer.Due(100.3, false));
  EXPECT_TRUE(pacer.Due(100.3, true));
}

}  // namespace
}  // namespace hexsim::app

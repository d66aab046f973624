// A motor lost at hover (scenarios/faults/motor_failure_rolls_over.yaml): the real
// hexsim and hexfsw executables fly it. The board's fixed eq. (16) mixer cannot hold
// the attitude on five motors (the scenario's description gives the moments), so the
// vehicle rolls over onto its back and hexfsw's attitude-failure detector stops the
// motors. The test reads the mode changes from hexfsw's events.log and the tumble from
// truth.csv: how fast it turns over, when it hits the floor, when the motors stop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "sim/app/child_process.h"
#include "sim/app/csv_table.h"
#include "test/sim/app/scratch_files.h"

namespace hexsim::app {
namespace {

using testing::ReadBytes;

const std::string kHexsim = HEXSIM_BIN_DIR "/hexsim";
constexpr double kFailure_s = 12.0;  // the scenario's motor_failure t_s

// The modes of events.log's "flight: mode A -> B" lines: A of the first, then each B,
// joined by spaces.
std::string ModesFromEvents(const std::string& events) {
  std::string modes, last;
  const std::regex change(R"( flight: mode (\w+) -> (\w+))");
  std::istringstream lines(events);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, change)) continue;
    if (modes.empty()) modes = last = m[1];
    if (m[2] != last) {
      last = m[2];
      modes += " " + last;
    }
  }
  return modes;
}

// The time of events.log's first line containing `text`, NaN when there is none.
double EventTime_s(const std::string& events, const std::string& text) {
  std::istringstream lines(events);
  for (std::string line; std::getline(lines, line);) {
    if (line.find(text) != std::string::npos) return std::stod(line);
  }
  return NAN;
}

// Angle between body down and NED down [rad].
double Tilt_rad(double phi_rad, double theta_rad) {
  return std::acos(std::clamp(std::cos(phi_rad) * std::cos(theta_rad), -1.0, 1.0));
}

class MotorFailureFlightTest : public ::testing::TestWithParam<int> {};

TEST_P(MotorFailureFlightTest, RollsOverAndTheDetectorStopsTheMotorsOnTheFloor) {
  const int seed = GetParam();
  const std::string dir = scratch::Dir("hexsim_motor_failure_flight_test") + "/seed" + std::to_string(seed);
  // GIVEN the hover at 1 m that loses motor 3 at t = 12 s
  ChildExit exit;
  {
    ChildProcess run({kHexsim, "run", HEXSIM_SOURCE_DIR "/scenarios/faults/motor_failure_rolls_over.yaml", "--out",
                      dir, "--seed", std::to_string(seed), "--quiet"},
                     dir + ".stdout", dir + ".stderr");
    ASSERT_TRUE(run.Wait(240.0, &exit)) << "seed " << seed << " still runs";
  }
  // THEN the run passed the scenario's expect bounds
  EXPECT_TRUE(exit.exited && exit.code == 0) << exit.Describe() << "\n" << ReadBytes(dir + ".stdout");
  // AND hexfsw went from the hover straight to idle by its attitude-failure detector
  const std::string events = ReadBytes(dir + "/events.log");
  EXPECT_EQ(ModesFromEvents(events), "wait takeoff hover idle") << events;
  const double motors_off_s = EventTime_s(events, "hover -> idle: attitude failure");
  ASSERT_FALSE(std::isnan(motors_off_s)) << events;

  // AND the truth: upright at the failure, past 60 deg within 0.5 s, on the floor on
  // its back within 1 s, hitting it before the detector (60 deg for 0.3 s) stops the
  // motors
  const CsvTable truth = CsvTable::Read(dir + "/truth.csv");
  const std::vector<double>& t = truth.Column("t_s");
  const std::vector<double>& phi = truth.Column("phi_rad");
  const std::vector<double>& theta = truth.Column("theta_rad");
  const std::vector<double>& d = truth.Column("d_m");
  const double floor_d_m = d[0];
  double tilt_at_failure_rad = NAN, tilt_60_s = NAN, floor_s = NAN;
  for (size_t i = 0; i < truth.rows(); ++i) {
    if (t[i] < kFailure_s) continue;
    const double tilt = Tilt_rad(phi[i], theta[i]);
    if (std::isnan(tilt_at_failure_rad)) tilt_at_failure_rad = tilt;
    if (std::isnan(tilt_60_s) && tilt > 60.0 * M_PI / 180.0) tilt_60_s = t[i];
    // At the floor: the centre of mass back down to the height it had standing on its
    // feet (metrics.json's touchdown.contact_s).
    if (std::isnan(floor_s) && d[i] >= floor_d_m - 0.005) floor_s = t[i];
  }
  EXPECT_LT(tilt_at_failure_rad, 0.1);
  EXPECT_GT(tilt_60_s - kFailure_s, 0.2);
  EXPECT_LT(tilt_60_s - kFailure_s, 0.5);
  EXPECT_GT(floor_s - kFailure_s, 0.4);
  EXPECT_LT(floor_s - kFailure_s, 1.0);
  EXPECT_GT(motors_off_s, floor_s) << "the motors stopped in the air";
  EXPECT_LT(motors_off_s - floor_s, 0.3);
  const size_t last = truth.rows() - 1;
  EXPECT_GT(Tilt_rad(phi[last], theta[last]), 170.0 * M_PI / 180.0) << "not on its back";
}

INSTANTIATE_TEST_SUITE_P(Seeds, MotorFailureFlightTest, ::testing::Values(4, 11),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return "seed" + std::to_string(info.param);
                         });

}  // namespace
}  // namespace hexsim::app

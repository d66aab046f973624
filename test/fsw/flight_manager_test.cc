// Tests of fsw/flight_manager.cc: the flight's modes from waiting to idle, and the
// camera-loss and estimator-loss failsafes, with an estimate that follows the
// reference exactly (a scripted vehicle; no physics).
#include "fsw/flight_manager.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

namespace hexsim::fsw {
namespace {

constexpr double kDt = 0.0205;  // the test's frame period, near the board's D period

// A scripted vehicle: it sits at `p` until the flight starts, then is exactly where the
// reference of the previous step said (level, heading 0).
struct ScriptedVehicle {
  EstimatorOutput estimate;
  ScriptedVehicle() {
    estimate.initialized = true;
    estimate.x.setZero();
    estimate.x[kN] = 1.5;
    estimate.x[kE] = -0.5;
    estimate.x[kD] = -0.02;
    estimate.cam_age_s = 0.3;
  }
  void Follow(const FlightStep& step) {
    estimate.x.segment<3>(kN) = step.reference.p_ned_m;
    estimate.x.segment<3>(kU) = step.reference.v_ned_m_s;  // level, psi 0: body = NED
  }
};

// Flies the default flight from *t_s (armed, camera fixes 0.3 s old) until `end_s`;
// returns the last step, *t_s the time after it.
FlightStep FlyUntil(double end_s, FlightManager* manager, ScriptedVehicle* vehicle, double* t_s) {
  FlightStep step;
  for (; *t_s < end_s; *t_s += kDt) {
    step = manager->Step(*t_s, vehicle->estimate, true, *t_s - 0.3);
    vehicle->Follow(step);
  }
  return step;
}

// The default flight flown to its hover (t = 6 s).
class HoveringTest : public ::testing::Test {
 protected:
  void SetUp() override {
    step = FlyUntil(6.0, &manager, &vehicle, &t);
    ASSERT_EQ(step.mode, FlightMode::kHover);
  }
  const FswConfig config = ParseConfig("", "default");
  FlightManager manager{config};
  ScriptedVehicle vehicle;
  double t = 0.0;
  FlightStep step;
};

TEST(FlightManagerTest, WaitTakeoffHoverLandIdle) {
  // GIVEN the default flight (takeoff 1 m, hover 10 s, land) and a board armed at t = 1 s
  FlightManager manager(ParseConfig("", "default"));
  ScriptedVehicle vehicle;
  std::map<std::string, double> first_time;
  double max_height_m = 0.0;
  FlightStep step;
  for (double t = 0.0; t < 40.0; t += kDt) {
    vehicle.estimate.t_s = t;
    step = manager.Step(t, vehicle.estimate, t >= 1.0, t - 0.3);
    first_time.emplace(ToString(step.mode), t);
    if (step.mode == FlightMode::kWait || step.mode == FlightMode::kIdle) {
      EXPECT_FALSE(step.motors_on) << t;
    } else {
      EXPECT_TRUE(step.motors_on) << t;
      EXPECT_GT(step.command.thrust_N, 0.0);
    }
    max_height_m = std::max(max_height_m, -step.reference.p_ned_m[2]);
    vehicle.Follow(step);
  }
  // THEN the modes come in order, at the expected times
  ASSERT_TRUE(first_time.count("takeoff"));
  ASSERT_TRUE(first_time.count("hover"));
  ASSERT_TRUE(first_time.count("land"));
  ASSERT_TRUE(first_time.count("idle"));
  EXPECT_FALSE(first_time.count("failsafe"));
  EXPECT_NEAR(first_time["takeoff"], 1.5, 2 * kDt);  // armed_hold_s 0.5
  EXPECT_LT(first_time["takeoff"], first_time["hover"]);
  EXPECT_NEAR(first_time["land"] - first_time["hover"], 10.0, 2 * kDt);
  EXPECT_LT(first_time["land"], first_time["idle"]);
  EXPECT_NEAR(max_height_m, 1.02, 1e-6);  // 1 m above the start at d = -0.02
  EXPECT_EQ(step.mode, FlightMode::kIdle);
  // AND the landing ended at the takeoff point (below touchdown, at most sink_m)
  EXPECT_GT(vehicle.estimate.x[kD], -0.02);
  EXPECT_LE(vehicle.estimate.x[kD], -0.02 + 0.05 + 1e-9);
}

TEST(FlightManagerTest, NoTakeoffWithoutCameraOrEstimate) {
  FlightManager manager(ParseConfig("", "default"));
  ScriptedVehicle vehicle;
  for (double t = 0.0; t < 5.0; t += kDt) {
    vehicle.estimate.t_s = t;
    EXPECT_EQ(manager.Step(t, vehicle.estimate, true, -1.0).mode, FlightMode::kWait);
  }
  vehicle.estimate.initialized = false;
  for (double t = 5.0; t < 8.0; t += kDt) {
    EXPECT_EQ(manager.Step(t, vehicle.estimate, true, t - 0.3).mode, FlightMode::kWait);
  }
}

TEST(FlightManagerTest, CameraLossHoldsThenLands) {
  // GIVEN a flight hovering at 5 s, when the camera stops at 5 s
  FlightManager manager(ParseConfig("", "default"));
  ScriptedVehicle vehicle;
  const double camera_stop_s = 5.0;
  double hold_s = -1.0, idle_s = -1.0;
  Eigen::Vector3d hold_point = Eigen::Vector3d::Zero();
  std::vector<std::string> events;
  for (double t = 0.0; t < 30.0; t += kDt) {
    vehicle.estimate.t_s = t;
    const double last_fused = std::min(t, camera_stop_s) - 0.3;
    const FlightStep step = manager.Step(t, vehicle.estimate, true, last_fused);
    if (!step.event.empty()) events.push_back(step.event);
    if (step.mode == FlightMode::kFailsafe && hold_s < 0) {
      hold_s = t;
      hold_point = step.reference.p_ned_m;
    }
    if (hold_s > 0 && t < camera_stop_s + 3.0 - 0.3 - kDt) {
      // THEN it holds the point where the loss was noticed
      EXPECT_NEAR((step.reference.p_ned_m - hold_point).norm(), 0.0, 1e-9) << t;
    }
    if (step.mode == FlightMode::kIdle && idle_s < 0) idle_s = t;
    vehicle.Follow(step);
  }
  // camera age = t - (5 - 0.3) exceeds 1 s at t = 5.7
  EXPECT_NEAR(hold_s, camera_stop_s - 0.3 + 1.0, 2 * kDt);
  ASSERT_GT(idle_s, 0.0);
  EXPECT_GT(vehicle.estimate.x[kD], -0.02);
  EXPECT_LE(vehicle.estimate.x[kD], -0.02 + 0.05 + 1e-9);
  ASSERT_GE(events.size(), 4u);
  bool saw_hold = false, saw_land = false;
  for (const auto& e : events) {
    saw_hold = saw_hold || e.find("holding on dead reckoning") != std::string::npos;
    saw_land = saw_land || e.find("failsafe landing") != std::string::npos;
  }
  EXPECT_TRUE(saw_hold);
  EXPECT_TRUE(saw_land);
}

TEST_F(HoveringTest, EstimatorLossGivesLevelBlindDescentThenIdle) {
  vehicle.estimate.initialized = false;
  step = manager.Step(t, vehicle.estimate, true, t - 0.3);
  EXPECT_EQ(step.mode, FlightMode::kFailsafe);
  EXPECT_TRUE(step.motors_on);
  EXPECT_NEAR(step.command.thrust_N, 0.9 * 2.0 * 9.81, 1e-9);
  EXPECT_EQ(step.command.phi_rad, 0.0);
  EXPECT_EQ(step.command.theta_rad, 0.0);
  for (t += kDt; t < 6.0 + config.failsafe.blind_descent_max_s + 0.1; t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, -1.0);
  }
  EXPECT_EQ(step.mode, FlightMode::kIdle);
  EXPECT_FALSE(step.motors_on);
}

TEST_F(HoveringTest, TumbleStopsTheMotorsButABriefTiltDoesNot) {
  // A tilt beyond the limit for less than tilt_failure_s: the flight goes on.
  vehicle.estimate.x[kPhi] = config.failsafe.tilt_failure_rad + 0.05;
  const double brief_end_s = t + 0.5 * config.failsafe.tilt_failure_s;
  for (; t < brief_end_s; t += kDt) step = manager.Step(t, vehicle.estimate, true, t - 0.3);
  vehicle.estimate.x[kPhi] = 0.0;
  step = manager.Step(t, vehicle.estimate, true, t - 0.3);
  t += kDt;
  EXPECT_EQ(step.mode, FlightMode::kHover);
  EXPECT_TRUE(step.motors_on);
  // Tilted past the limit (here pitched over) and staying there: motors off.
  vehicle.estimate.x[kTheta] = -(config.failsafe.tilt_failure_rad + 0.05);
  const double tilt_start_s = t;
  for (; step.mode == FlightMode::kHover && t < tilt_start_s + 2.0; t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, t - 0.3);
  }
  EXPECT_EQ(step.mode, FlightMode::kIdle);
  EXPECT_FALSE(step.motors_on);
  EXPECT_NE(step.event.find("attitude failure"), std::string::npos) << step.event;
  EXPECT_NEAR(t - kDt - tilt_start_s, config.failsafe.tilt_failure_s, 1.5 * kDt);
  // And they stay off.
  vehicle.estimate.x[kTheta] = 0.0;
  for (double end = t + 2.0; t < end; t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, t - 0.3);
    EXPECT_FALSE(step.motors_on);
  }
}

TEST_F(HoveringTest, OnlyAContinuousTiltInTheAirCountsAndATerminatedVehicleIsNotResting) {
  EXPECT_FALSE(manager.resting());
  const double over_rad = config.failsafe.tilt_failure_rad + 0.05;
  // Tilted for most of the limit, then the estimate is lost for a while (blind descent).
  vehicle.estimate.x[kPhi] = over_rad;
  for (const double end = t + 0.8 * config.failsafe.tilt_failure_s; t < end; t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, t - 0.3);
  }
  vehicle.estimate.initialized = false;
  for (const double end = t + 0.5; t < end; t += kDt) step = manager.Step(t, vehicle.estimate, true, t - 0.3);
  ASSERT_EQ(step.mode, FlightMode::kFailsafe);
  // Back, still tilted: the count starts again, it does not trip at once.
  vehicle.estimate.initialized = true;
  const double back_s = t;
  for (; step.mode != FlightMode::kIdle && t < back_s + 2.0; t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, t - 0.3);
  }
  ASSERT_EQ(step.mode, FlightMode::kIdle);
  EXPECT_GE(t - kDt - back_s, config.failsafe.tilt_failure_s - 1e-9);
  // Motors stopped in the air: idle, but not resting on the floor.
  EXPECT_FALSE(manager.resting());
}

TEST(FlightManagerTest, RestingWhileWaitingAndAfterALanding) {
  FlightManager manager(ParseConfig("", "default"));
  ScriptedVehicle vehicle;
  EXPECT_TRUE(manager.resting());
  double t = 0.0;
  const FlightStep step = FlyUntil(60.0, &manager, &vehicle, &t);
  ASSERT_EQ(step.mode, FlightMode::kIdle);
  EXPECT_TRUE(manager.resting());
}

}  // namespace
}  // namespace hexsim::fsw

// Tests of fsw/flight_manager.cc: the flight's modes from waiting to idle, and the
// camera-loss and estimator-loss failsafes, with an estimate that follows the
// reference exactly (a scripted vehicle; no physics).
#include "fsw/flight_manager.h"

#include <gtest/gtest.h>

#include <cmath>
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
  // Tells `manager` the IMU's body-z specific force of a 2 kg vehicle commanded `step`:
  // on the floor until the thrust exceeds its weight (the floor carries the rest), then
  // in the air (the thrust per mass) until it is back at its floor (d = -0.02).
  void Imu(double t_s, const FlightStep& step, FlightManager* manager) {
    const double thrust_m_s2 = step.motors_on ? step.command.thrust_N / 2.0 : 0.0;
    airborne = thrust_m_s2 > 9.81 || (airborne && estimate.x[kD] < -0.02);
    const double f_z = airborne ? -thrust_m_s2 : -9.81;
    manager->NoteSpecificForce(t_s, f_z, -thrust_m_s2);
  }
  bool airborne = false;
};

// Flies the default flight from *t_s (armed, camera fixes 0.3 s old) until `end_s`;
// returns the last step, *t_s the time after it.
FlightStep FlyUntil(double end_s, FlightManager* manager, ScriptedVehicle* vehicle, double* t_s) {
  FlightStep step;
  for (; *t_s < end_s; *t_s += kDt) {
    step = manager->Step(*t_s, vehicle->estimate, true, *t_s - 0.3);
    vehicle->Follow(step);
    vehicle->Imu(*t_s, step, manager);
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
    vehicle.Imu(t, step, &manager);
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
    vehicle.Imu(t, step, &manager);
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

TEST_F(HoveringTest, EstimatorLossGivesALevelBlindDescentUntilTheFloorCarriesTheVehicle) {
  // GIVEN the hover at 1 m, the estimator lost, and a vehicle with 10 % more thrust than
  // the manager thinks it commands (a full pack): an open-loop descent at a fraction of
  // the weight would hover or climb
  vehicle.estimate.initialized = false;
  const double mass_kg = 2.0, g = 9.81, scale = 1.1;
  double height_m = 1.0, vd_m_s = 0.0, impact_m_s = -1.0, touch_s = -1.0;
  bool first = true;
  for (; t < 60.0 && step.mode != FlightMode::kIdle; t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, -1.0);
    if (first) {
      // THEN it descends level, from slow_descent_thrust_fraction of the weight
      EXPECT_EQ(step.mode, FlightMode::kFailsafe);
      EXPECT_NE(step.event.find("estimator lost, level blind descent"), std::string::npos) << step.event;
      EXPECT_NEAR(step.command.thrust_N, config.failsafe.slow_descent_thrust_fraction * mass_kg * g, 1e-9);
      first = false;
    }
    EXPECT_EQ(step.command.phi_rad, 0.0);
    EXPECT_EQ(step.command.theta_rad, 0.0);
    // AND the motors stay on while the vehicle is above the floor, however long it takes
    if (height_m > 0.0) {
      ASSERT_TRUE(step.motors_on) << t << " at " << height_m << " m";
    }
    const double lift_m_s2 = step.motors_on ? scale * step.command.thrust_N / mass_kg : 0.0;
    if (height_m > 0.0) {
      vd_m_s += (g - lift_m_s2) * kDt;
      height_m -= vd_m_s * kDt;
      if (height_m <= 0.0) {
        impact_m_s = vd_m_s;
        touch_s = t;
      }
    }
    manager.NoteSpecificForce(t, height_m > 0.0 ? -lift_m_s2 : -g, -step.command.thrust_N / mass_kg);
  }
  // AND it ends on the floor, told by the thrust falling below slow_descent_touchdown_fraction
  // of the weight with the lift still g, within 3 s of a contact at about the speed of a
  // (1 - 0.95) g descent from 1 m (1 m/s)
  ASSERT_EQ(step.mode, FlightMode::kIdle);
  EXPECT_FALSE(step.motors_on);
  EXPECT_LE(height_m, 0.0);
  EXPECT_NE(step.event.find("blind descent done, touchdown: thrust"), std::string::npos) << step.event;
  EXPECT_GT(impact_m_s, 0.3);
  EXPECT_LT(impact_m_s, 1.2);
  EXPECT_LT(t - touch_s, 3.0);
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

// --- The liftoff: the takeoff counts as on the floor until the vehicle is seen leaving it ---

// A board armed from t = 0 with the vehicle resting: the manager waits for armed_hold_s.
class LiftoffTest : public ::testing::Test {
 protected:
  // Steps the state machine at *t and advances it one frame.
  FlightStep Frame() {
    vehicle.estimate.t_s = t;
    const FlightStep step = manager.Step(t, vehicle.estimate, true, t - 0.3);
    vehicle.Follow(step);
    t += kDt;
    return step;
  }
  // Frames until the takeoff starts; the mode then is takeoff.
  void WaitForTakeoff() {
    while (Frame().mode == FlightMode::kWait) ASSERT_LT(t, 2.0);
  }
  const FswConfig config = ParseConfig("", "default");
  FlightManager manager{config};
  ScriptedVehicle vehicle;
  double t = 0.0;
};

TEST_F(LiftoffTest, UpwardSpecificForceBeyondTheRestMeanIsTheLiftoff) {
  // GIVEN a wait with body-z specific forces alternating -9.51 and -10.11 m/s^2 (mean
  // -9.81, the last -10.11) and non-finite samples among them
  ASSERT_EQ(config.flight.liftoff_accel_m_s2, 0.5);
  ASSERT_EQ(config.flight.liftoff_accel_samples, 5);
  EXPECT_TRUE(manager.resting());
  EXPECT_FALSE(manager.airborne());
  for (int i = 0; i < 10; ++i) {
    const FlightManager::LiftoffNote note = manager.NoteSpecificForce(t, i % 2 ? -10.11 : -9.51, -9.81);
    EXPECT_TRUE(note.event.empty());
    EXPECT_EQ(note.liftoff_t_s, -1.0);
    manager.NoteSpecificForce(t, std::nan(""), -9.81);
    manager.NoteSpecificForce(std::nan(""), -30.0, -9.81);
    manager.NoteSpecificForce(t, -INFINITY, -9.81);
    Frame();
  }
  // WHEN the takeoff starts
  WaitForTakeoff();
  // THEN the vehicle is neither resting nor airborne
  EXPECT_FALSE(manager.resting());
  EXPECT_FALSE(manager.airborne());
  // WHEN 30 samples come 0.45 m/s^2 beyond the rest mean (0.05 short of the threshold),
  // then floor samples
  double t_f = t;
  for (int i = 0; i < 30; ++i, t_f += 0.001) {
    const FlightManager::LiftoffNote note = manager.NoteSpecificForce(t_f, -9.81 - 0.45, -9.81);
    // THEN there is no liftoff
    ASSERT_TRUE(note.event.empty());
    ASSERT_EQ(note.liftoff_t_s, -1.0);
  }
  for (int i = 0; i < 10; ++i, t_f += 0.001) manager.NoteSpecificForce(t_f, -9.81, -9.81);
  const double last_floor_t_s = t_f - 0.001;
  EXPECT_FALSE(manager.airborne());
  // WHEN samples come 0.6 m/s^2 beyond the rest mean (a NaN among them): the window's
  // mean excess is 0.12 per sample, 0.6 at the fifth
  FlightManager::LiftoffNote note;
  int high = 0;
  while (note.liftoff_t_s < 0.0 && high < 10) {
    note = manager.NoteSpecificForce(t_f, -9.81 - 0.6, -9.81);
    ++high;
    t_f += 0.001;
    if (high == 2) {
      EXPECT_EQ(manager.NoteSpecificForce(t_f, std::nan(""), -9.81).liftoff_t_s, -1.0);
    }
  }
  // THEN the fifth is the liftoff, dated at the floor sample before the window
  EXPECT_EQ(high, 5);
  EXPECT_DOUBLE_EQ(note.liftoff_t_s, last_floor_t_s);
  EXPECT_NE(note.event.find("liftoff: upward specific force 0.600 m/s^2"), std::string::npos)
      << note.event;
  EXPECT_NE(note.event.find("over 5 IMU samples"), std::string::npos) << note.event;
  EXPECT_TRUE(manager.airborne());
  EXPECT_FALSE(manager.resting());
  // AND there is only one liftoff
  EXPECT_EQ(manager.NoteSpecificForce(t_f, -15.0, -9.81).liftoff_t_s, -1.0);
  EXPECT_TRUE(manager.airborne());
  // AND the flight goes on in the air until the landing's idle, which is on the floor again
  FlightStep step = Frame();
  EXPECT_TRUE(step.motors_on);
  while (step.mode != FlightMode::kIdle && t < 60.0) {
    step = Frame();
    if (step.mode != FlightMode::kIdle) {
      ASSERT_TRUE(manager.airborne()) << t;
    }
  }
  EXPECT_EQ(step.mode, FlightMode::kIdle);
  EXPECT_FALSE(manager.airborne());
}

TEST_F(LiftoffTest, ConsecutiveCameraFixesAboveTheFloorMeanAreTheLiftoff) {
  // GIVEN a wait with camera fixes alternating d = +0.02 and -0.06 m (mean -0.02 over 10,
  // the first +0.02, the last -0.06) and non-finite ones among them
  ASSERT_EQ(config.flight.liftoff_height_m, 0.05);
  ASSERT_EQ(config.flight.liftoff_fixes, 3);
  for (int i = 0; i < 10; ++i) {
    const FlightManager::LiftoffNote note = manager.NoteCameraFix(t - 0.29, i % 2 ? -0.06 : 0.02);
    EXPECT_TRUE(note.event.empty());
    EXPECT_EQ(note.liftoff_t_s, -1.0);
    manager.NoteCameraFix(t - 0.29, std::nan(""));
    manager.NoteCameraFix(std::nan(""), -5.0);
    Frame();
  }
  WaitForTakeoff();
  EXPECT_FALSE(manager.airborne());
  // WHEN during the takeoff a fix comes 0.045 m above the mean (above the first fix by
  // 0.085) and four 0.025 m above it: at the floor, they join its mean (-0.0297 over 15)
  double t_img = t;
  ASSERT_EQ(manager.NoteCameraFix(t_img, -0.065).liftoff_t_s, -1.0);
  for (int i = 0; i < 4; ++i) {
    t_img += 0.1;
    ASSERT_EQ(manager.NoteCameraFix(t_img, -0.045).liftoff_t_s, -1.0);
  }
  // AND three fixes at -0.075, 0.055 m above the waiting mean but at most 0.046 above the
  // floor's (each joins it: -0.0372 over 18 at the end)
  for (int i = 0; i < 3; ++i) {
    t_img += 0.1;
    ASSERT_EQ(manager.NoteCameraFix(t_img, -0.075).liftoff_t_s, -1.0);
  }
  // THEN there is no liftoff
  EXPECT_FALSE(manager.airborne());
  // WHEN two fixes come 0.053 m above the floor's mean, then one at the floor
  for (int i = 0; i < 2; ++i) {
    t_img += 0.1;
    ASSERT_EQ(manager.NoteCameraFix(t_img, -0.0903).liftoff_t_s, -1.0);
  }
  t_img += 0.1;
  const double floor_fix_t_s = t_img;
  EXPECT_EQ(manager.NoteCameraFix(floor_fix_t_s, -0.0353).liftoff_t_s, -1.0);
  // THEN the floor fix reset the count: two more high fixes (a NaN between them) are not
  // the liftoff yet
  for (int i = 0; i < 2; ++i) {
    t_img += 0.1;
    ASSERT_EQ(manager.NoteCameraFix(t_img, -0.0903).liftoff_t_s, -1.0);
    EXPECT_EQ(manager.NoteCameraFix(t_img + 0.05, std::nan("")).liftoff_t_s, -1.0);
  }
  EXPECT_FALSE(manager.airborne());
  // AND the third consecutive high fix is the liftoff, dated at the last fix at the floor
  t_img += 0.1;
  const FlightManager::LiftoffNote note = manager.NoteCameraFix(t_img, -0.0903);
  EXPECT_DOUBLE_EQ(note.liftoff_t_s, floor_fix_t_s);
  EXPECT_NE(note.event.find("liftoff: camera 0.053 m above the floor (mean of 19 fixes at the floor)"),
            std::string::npos)
      << note.event;
  EXPECT_TRUE(manager.airborne());
  // AND later fixes, low or high, change nothing
  EXPECT_EQ(manager.NoteCameraFix(t_img + 0.1, -0.5).liftoff_t_s, -1.0);
  EXPECT_EQ(manager.NoteCameraFix(t_img + 0.2, -0.02).liftoff_t_s, -1.0);
  EXPECT_TRUE(manager.airborne());
}

TEST_F(LiftoffTest, NoLiftoffWhileWaitingNorBeforeTheTakeoff) {
  // GIVEN a wait (not yet armed long enough)
  // WHEN high fixes and large upward specific forces arrive
  for (int i = 0; i < 10; ++i) {
    const double t_s = 0.01 * i;
    // THEN none is a liftoff and the vehicle stays resting
    EXPECT_EQ(manager.NoteCameraFix(t_s, -1.0).liftoff_t_s, -1.0);
    EXPECT_EQ(manager.NoteSpecificForce(t_s, -20.0, -9.81).liftoff_t_s, -1.0);
  }
  EXPECT_TRUE(manager.resting());
  EXPECT_FALSE(manager.airborne());
}

}  // namespace
}  // namespace hexsim::fsw

namespace hexsim::fsw {
namespace {

TEST(FlightManagerTest, TakeoffRampsTheThrustUntilTheLiftoffAndTheTrajectoryWaits) {
  // GIVEN the default flight, armed from t = 0, and a vehicle the floor holds
  const FswConfig config = ParseConfig("", "default");
  FlightManager manager(config);
  ScriptedVehicle vehicle;
  const FlightConfig& f = config.flight;
  const double weight_N = 2.0 * 9.81;
  double t = 0.0, spool_start_s = -1.0;
  FlightStep step;
  // WHEN it waits on the floor through the spool-up (no specific force beyond the floor's)
  for (; t < 3.0; t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, t - 0.3);
    manager.NoteSpecificForce(t, -9.81, -step.command.thrust_N / 2.0);
    if (step.mode != FlightMode::kTakeoff) continue;
    if (spool_start_s < 0.0) spool_start_s = t;
    // THEN the thrust ramps from takeoff_thrust_start x m g, capped at takeoff_thrust_max,
    // and the reference stays at the takeoff point
    const double ramp = std::min(f.takeoff_thrust_max,
                                 f.takeoff_thrust_start + f.takeoff_thrust_ramp_per_s * (t - spool_start_s));
    EXPECT_NEAR(step.command.thrust_N, weight_N * ramp, 1e-9) << t;
    EXPECT_NEAR(step.reference.p_ned_m[2], -0.02, 1e-12) << t;
    EXPECT_FALSE(manager.airborne());
  }
  ASSERT_GT(spool_start_s, 0.0);
  // AND once the accelerometers show the liftoff, the climb starts from there
  for (int i = 0; i < f.liftoff_accel_samples; ++i, t += kDt) manager.NoteSpecificForce(t, -11.0, -11.0);
  EXPECT_TRUE(manager.airborne());
  double highest_ref_m = 0.0;
  for (const double t_end = t + 2.0; t < t_end; t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, t - 0.3);
    highest_ref_m = std::max(highest_ref_m, -0.02 - step.reference.p_ned_m[2]);
    vehicle.Follow(step);
  }
  EXPECT_GT(highest_ref_m, 0.3);
}

}  // namespace
}  // namespace hexsim::fsw

namespace hexsim::fsw {
namespace {

TEST_F(HoveringTest, LowBatteryForLowBatterySecondsLandsAndABriefSagDoesNot) {
  const FailsafeConfig& fs = config.failsafe;
  // GIVEN the hover on a good pack
  for (const double t_end = t + 2.0; t < t_end; t += kDt) {
    manager.NoteBatteryVoltage(t, fs.low_battery_V + 1.0);
    step = manager.Step(t, vehicle.estimate, true, t - 0.3);
    vehicle.Follow(step);
  }
  // WHEN the voltage sags far below low_battery_V for a fraction of a second
  for (const double t_end = t + 0.3; t < t_end; t += kDt) {
    manager.NoteBatteryVoltage(t, fs.low_battery_V - 1.0);
    step = manager.Step(t, vehicle.estimate, true, t - 0.3);
    vehicle.Follow(step);
  }
  manager.NoteBatteryVoltage(t, fs.low_battery_V + 1.0);
  // THEN it keeps hovering; a reading of 0 V (no reading) changes nothing either
  for (const double t_end = t + 2.0 * fs.low_battery_s; t < t_end; t += kDt) {
    manager.NoteBatteryVoltage(t, 0.0);
    step = manager.Step(t, vehicle.estimate, true, t - 0.3);
    vehicle.Follow(step);
    ASSERT_EQ(step.mode, FlightMode::kHover) << t;
  }
  // WHEN it stays below, THEN a failsafe landing starts once the low-passed voltage has
  // been below for low_battery_s, descending
  std::string event;
  const double low_since_s = t;
  for (; t < low_since_s + fs.low_battery_s + 3.0 * fs.low_battery_filter_s; t += kDt) {
    manager.NoteBatteryVoltage(t, fs.low_battery_V - 0.3);
    step = manager.Step(t, vehicle.estimate, true, t - 0.3);
    if (!step.event.empty()) event = step.event;
    vehicle.Follow(step);
  }
  EXPECT_EQ(step.mode, FlightMode::kFailsafe);
  EXPECT_NE(event.find("battery low"), std::string::npos) << event;
  EXPECT_NE(event.find("failsafe landing"), std::string::npos) << event;
  EXPECT_GT(step.reference.v_ned_m_s[2], 0.0);
}

}  // namespace
}  // namespace hexsim::fsw

namespace hexsim::fsw {
namespace {

TEST(FlightManagerTest, NoLiftoffAfterTheRampsTopAndTimeoutGoesIdleOnTheFloor) {
  const FswConfig config = ParseConfig("", "default");
  const FlightConfig& f = config.flight;
  FlightManager manager(config);
  ScriptedVehicle vehicle;
  std::string event;
  double spool_start_s = -1.0, idle_s = -1.0;
  FlightStep step;
  // WHEN the vehicle stays on the floor through the whole ramp and beyond
  for (double t = 0.0; t < 10.0; t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, t - 0.3);
    manager.NoteSpecificForce(t, -9.81, -step.command.thrust_N / 2.0);
    if (!step.event.empty()) event = step.event;
    if (step.mode == FlightMode::kTakeoff && spool_start_s < 0.0) spool_start_s = t;
    if (step.mode == FlightMode::kIdle) {
      idle_s = t;
      break;
    }
  }
  // THEN the motors go to idle liftoff_timeout_s after the ramp's top
  ASSERT_GT(spool_start_s, 0.0);
  const double top_s = spool_start_s + (f.takeoff_thrust_max - f.takeoff_thrust_start) / f.takeoff_thrust_ramp_per_s;
  EXPECT_EQ(step.mode, FlightMode::kIdle);
  EXPECT_NEAR(idle_s, top_s + f.liftoff_timeout_s, 2 * kDt);
  EXPECT_FALSE(step.motors_on);
  EXPECT_NE(event.find("no liftoff"), std::string::npos) << event;
  EXPECT_TRUE(manager.resting());
}

TEST(FlightManagerTest, CameraLostBeforeTheLiftoffGoesIdleNotToAHold) {
  FlightManager manager(ParseConfig("", "default"));
  ScriptedVehicle vehicle;
  std::string event;
  // Fixes stop arriving at 1 s: their age passes camera_lost_hold_s at about 2 s.
  FlightStep step;
  for (double t = 0.0; t < 3.0; t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, std::min(t, 1.0) - 0.3);
    manager.NoteSpecificForce(t, -9.81, -step.command.thrust_N / 2.0);
    if (!step.event.empty()) event = step.event;
    ASSERT_NE(step.mode, FlightMode::kFailsafe) << t;
  }
  EXPECT_EQ(step.mode, FlightMode::kIdle);
  EXPECT_NE(event.find("before the liftoff"), std::string::npos) << event;
  EXPECT_TRUE(manager.resting());
}

TEST_F(HoveringTest, TheFloorsPushEndsALandingOnlyNearTheFloor) {
  // GIVEN the hover at 1 m: a push of 1 m/s^2 beyond the thrust is not the floor
  for (int i = 0; i < 20; ++i, t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, t - 0.3);
    manager.NoteSpecificForce(t, -10.81, -9.81);
    vehicle.Follow(step);
  }
  EXPECT_EQ(step.mode, FlightMode::kHover);
  // WHEN the landing descends, the push goes on while the vehicle is higher than
  // touchdown_arm_height_m, and stops before the floor
  const double arm_m = config.flight.touchdown_arm_height_m;
  for (; t < 40.0 && !(step.mode == FlightMode::kLand && vehicle.estimate.x[kD] > -0.02 - 0.5 * arm_m);
       t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, t - 0.3);
    const bool high = vehicle.estimate.x[kD] < -0.02 - 1.2 * arm_m;
    manager.NoteSpecificForce(t, high ? -10.81 : -9.81, -9.81);  // at height: ignored
    vehicle.Follow(step);
    ASSERT_NE(step.mode, FlightMode::kIdle) << t;
  }
  ASSERT_EQ(step.mode, FlightMode::kLand);
  // THEN touchdown_accel_samples samples of the push end it with the motors to idle
  for (int i = 0; i < config.flight.touchdown_accel_samples; ++i) {
    manager.NoteSpecificForce(t, -9.81 - 2 * config.flight.touchdown_accel_m_s2, -9.81);
  }
  step = manager.Step(t, vehicle.estimate, true, t - 0.3);
  EXPECT_EQ(step.mode, FlightMode::kIdle);
  EXPECT_NE(step.event.find("touchdown"), std::string::npos) << step.event;
}

TEST_F(HoveringTest, ALandingOnDeadReckoningWithTheVehicleStillUpNeverIdlesInTheAir) {
  // GIVEN the hover at 1 m, the camera lost at 6 s, a vehicle that flies 0.9 m above its
  // estimate (dead reckoning gone wrong: the estimate reaches the floor while the
  // vehicle is still up) and a learned thrust scale 3.5 % low (the vehicle's thrust is
  // 1.035 x what the manager thinks it commands, so the floor's-push detector would see
  // 0.34 m/s^2 of "push" in the air). Once the landing's time is out the vehicle's
  // height is integrated from its true thrust (level).
  const double camera_stop_s = 6.0, offset_m = 0.9, mass_kg = 2.0, g = 9.81, scale = 1.035;
  double height_m = -1.0, vd_m_s = 0.0, impact_m_s = -1.0, touch_s = -1.0;
  bool slow = false;
  for (; t < 60.0 && step.mode != FlightMode::kIdle; t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, std::min(t, camera_stop_s) - 0.3);
    slow = slow || step.event.find("slow descent at 0.950 g") != std::string::npos;
    // THEN the motors stay on while the vehicle is above the floor
    if (height_m > 0.0) {
      ASSERT_TRUE(step.motors_on) << t << " at " << height_m << " m";
    }
    const double lift_m_s2 = step.motors_on ? scale * step.command.thrust_N / mass_kg : 0.0;
    if (!slow) {
      vehicle.Follow(step);
      height_m = -0.02 - vehicle.estimate.x[kD] + offset_m;
      manager.NoteSpecificForce(t, -lift_m_s2, -step.command.thrust_N / mass_kg);
      continue;
    }
    if (height_m > 0.0) {
      vd_m_s += (g - lift_m_s2) * kDt;
      height_m -= vd_m_s * kDt;
      if (height_m <= 0.0) {
        impact_m_s = vd_m_s;
        touch_s = t;
      }
    }
    manager.NoteSpecificForce(t, height_m > 0.0 ? -lift_m_s2 : -g, -step.command.thrust_N / mass_kg);
  }
  // AND it ends on the floor, told by the thrust falling below 0.75 of the weight with
  // the lift still g, within 3 s of the contact; the impact about that of
  // (1 - 0.95) g over 0.85 m (0.91 m/s), a little less for the thrust scale's error at first
  EXPECT_TRUE(slow);
  ASSERT_EQ(step.mode, FlightMode::kIdle);
  EXPECT_FALSE(step.motors_on);
  EXPECT_LE(height_m, 0.0);
  EXPECT_NE(step.event.find("slow descent done, touchdown: thrust"), std::string::npos) << step.event;
  EXPECT_GT(impact_m_s, 0.5);
  EXPECT_LT(impact_m_s, 0.95);
  EXPECT_LT(t - touch_s, 3.0);
}

TEST_F(HoveringTest, AFailsafeLandingOnDeadReckoningTiltsAtMostItsLimit) {
  // GIVEN the hover at 1 m and the camera lost at 6 s, until the failsafe landing
  const double camera_stop_s = 6.0;
  for (; t < 20.0 && !(step.mode == FlightMode::kFailsafe && step.event.find("failsafe landing") != std::string::npos);
       t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, std::min(t, camera_stop_s) - 0.3);
    vehicle.Follow(step);
  }
  ASSERT_EQ(step.mode, FlightMode::kFailsafe);
  // WHEN the dead-reckoned velocity goes wrong by 1 m/s north during the descent
  const double max_tilt_rad = config.failsafe.dead_reckoning_max_tilt_rad;
  double max_commanded_rad = 0.0;
  for (int i = 0; i < 100; ++i, t += kDt) {
    vehicle.estimate.x[kU] = 1.0;
    step = manager.Step(t, vehicle.estimate, true, camera_stop_s - 0.3);
    ASSERT_TRUE(step.motors_on);
    // THEN no command tilts more than failsafe.dead_reckoning_max_tilt_rad
    const double tilt_rad = std::hypot(step.command.phi_rad, step.command.theta_rad);
    ASSERT_LE(tilt_rad, max_tilt_rad + 1e-12) << i;
    max_commanded_rad = std::max(max_commanded_rad, tilt_rad);
  }
  // AND the limit is what holds it: the controller asks for it in full
  EXPECT_NEAR(max_commanded_rad, max_tilt_rad, 1e-12);
}

TEST_F(HoveringTest, TheLandingsTimeOutIsASlowDescentNotMotorsToIdle) {
  // GIVEN the plan's landing with the camera lost at its start and an estimate that
  // hangs 0.5 m above the floor (the vehicle and its estimate both up)
  for (; t < 40.0 && step.mode != FlightMode::kLand; t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, t - 0.3);
    vehicle.Follow(step);
  }
  ASSERT_EQ(step.mode, FlightMode::kLand);
  const double lost_s = t;
  vehicle.estimate.x[kD] = -0.52;
  vehicle.estimate.x.segment<3>(kU).setZero();
  for (; t < 60.0 && step.mode == FlightMode::kLand; t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, lost_s - 0.3);
    manager.NoteSpecificForce(t, -step.command.thrust_N / 2.0, -step.command.thrust_N / 2.0);
  }
  // THEN its time out is a slow descent with the motors on, at 0.95 of the weight while
  // the accelerometers measure what the thrust gives (in the air)
  EXPECT_EQ(step.mode, FlightMode::kFailsafe);
  EXPECT_TRUE(step.motors_on);
  EXPECT_NE(step.event.find("landing's time over with no touchdown seen"), std::string::npos)
      << step.event;
  for (int i = 0; i < 100; ++i, t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, lost_s - 0.3);
    ASSERT_TRUE(step.motors_on) << t;
    manager.NoteSpecificForce(t, -step.command.thrust_N / 2.0, -step.command.thrust_N / 2.0);
  }
  EXPECT_NEAR(step.command.thrust_N, 0.95 * 2.0 * 9.81, 0.05);
  // AND on the floor (the lift stays g) the thrust falls until the floor carries the
  // vehicle: 0.2 x m g at 2 x m x 0.49 N/s, about 2 s
  const double floor_s = t;
  for (; t < floor_s + 5.0 && step.mode != FlightMode::kIdle; t += kDt) {
    step = manager.Step(t, vehicle.estimate, true, lost_s - 0.3);
    manager.NoteSpecificForce(t, -9.81, -step.command.thrust_N / 2.0);
  }
  EXPECT_EQ(step.mode, FlightMode::kIdle);
  EXPECT_NEAR(t - floor_s, 2.0, 0.3);
  EXPECT_NE(step.event.find("touchdown: thrust"), std::string::npos) << step.event;
}

// --- The camera regained after a camera-lost hold -------------------------------

// A flight of the line north and back as a trajectory override.
FswConfig LineFlight(const std::string& extra = "") {
  return ParseConfig(
      "flight:\n"
      "  trajectory:\n"
      "    - {type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5}\n"
      "    - {type: smooth_line, end_ned_m: [3.5, -0.5, -1.02], max_speed_m_s: 0.5,\n"
      "       max_accel_m_s2: 0.5, hover_before_s: 1.0, hover_after_s: 1.0}\n"
      "    - {type: land}\n" + extra,
      "line");
}

// One flight of `config` to 60 s with the camera's newest fused fix given by
// `last_fused(t)`; records each step's reference and mode and the events.
struct Flown {
  std::vector<double> t_s;
  std::vector<FlightStep> steps;
  std::vector<std::string> events;
  std::vector<std::string> modes;  // in order, repeats removed
};
template <class LastFused>
Flown Fly(const FswConfig& config, LastFused last_fused) {
  FlightManager manager(config);
  ScriptedVehicle vehicle;
  Flown flown;
  for (double t = 0.0; t < 60.0; t += kDt) {
    vehicle.estimate.t_s = t;
    const FlightStep step = manager.Step(t, vehicle.estimate, t >= 1.0, last_fused(t));
    if (!step.event.empty()) flown.events.push_back(step.event);
    const std::string mode = ToString(step.mode);
    if (flown.modes.empty() || flown.modes.back() != mode) flown.modes.push_back(mode);
    flown.t_s.push_back(t);
    flown.steps.push_back(step);
    vehicle.Follow(step);
    vehicle.Imu(t, step, &manager);
  }
  return flown;
}

std::string Joined(const std::vector<std::string>& parts) {
  std::string text;
  for (const std::string& p : parts) text += (text.empty() ? "" : " ") + p;
  return text;
}

bool AnyEventHas(const Flown& flown, const std::string& text) {
  for (const std::string& e : flown.events) {
    if (e.find(text) != std::string::npos) return true;
  }
  return false;
}

// Fixes 0.3 s old every frame except from `from_s` for `outage_s`.
auto OutageAt(double from_s, double outage_s) {
  return [=](double t) { return (t >= from_s && t < from_s + outage_s ? from_s : t) - 0.3; };
}

TEST(FlightManagerRegainTest, ResumeRejoinsThePausedPlanSmoothlyAndFliesTheRestOfIt) {
  // GIVEN the line flight, once without an outage and once with 1.5 s of camera lost
  // during the line (which moves from about 6.5 s to 14.5 s)
  const FswConfig config = LineFlight();
  const Flown nominal = Fly(config, [](double t) { return t - 0.3; });
  const Flown flown = Fly(config, OutageAt(9.0, 1.5));
  // THEN it holds, rejoins and finishes the plan: the line, then the land, then idle
  EXPECT_EQ(Joined(flown.modes), "wait takeoff track failsafe track land idle");
  EXPECT_TRUE(AnyEventHas(flown, "holding on dead reckoning"));
  EXPECT_TRUE(AnyEventHas(flown, "camera back, fixes fused for 1.0"));
  EXPECT_TRUE(AnyEventHas(flown, "rejoined the plan at its t="));
  EXPECT_FALSE(AnyEventHas(flown, "failsafe landing"));
  // AND the reference never jumps: at most the rejoin's or the line's speed per frame
  for (size_t i = 1; i < flown.steps.size(); ++i) {
    const double step_m =
        (flown.steps[i].reference.p_ned_m - flown.steps[i - 1].reference.p_ned_m).norm();
    EXPECT_LT(step_m, 0.7 * kDt) << "t=" << flown.t_s[i];
  }
  // AND after the rejoin the reference is the nominal flight's, delayed by the pause
  size_t rejoined = 0;
  while (rejoined + 1 < flown.steps.size() &&
         !(flown.steps[rejoined].mode == FlightMode::kFailsafe &&
           flown.steps[rejoined + 1].mode == FlightMode::kTrack)) {
    ++rejoined;
  }
  ASSERT_LT(rejoined + 1, flown.steps.size());
  const Eigen::Vector3d rejoin_point = flown.steps[rejoined + 1].reference.p_ned_m;
  size_t match = 0;
  double best_m = INFINITY;
  for (size_t i = 0; i < nominal.steps.size(); ++i) {
    if (nominal.steps[i].mode != FlightMode::kTrack) continue;
    const double d = (nominal.steps[i].reference.p_ned_m - rejoin_point).norm();
    if (d < best_m) best_m = d, match = i;
  }
  EXPECT_LT(best_m, 0.5 * kDt);  // within a frame at the line's 0.5 m/s
  const long shift = static_cast<long>(rejoined + 1) - static_cast<long>(match);
  // The hold (1.8 s: noticed 1 s after the last fix, the camera back 0.8 s later and
  // fused for 1 s) and the 2 s rejoin, in which the plan's clock gains 1 s.
  EXPECT_NEAR(shift * kDt, 1.8 + 2.0 - 1.0, 2 * kDt);
  for (size_t i = rejoined + 1; i < flown.steps.size() && i - shift < nominal.steps.size(); ++i) {
    if (flown.steps[i].mode != FlightMode::kTrack) break;
    EXPECT_NEAR((flown.steps[i].reference.p_ned_m - nominal.steps[i - shift].reference.p_ned_m).norm(),
                0.0, 0.5 * kDt)
        << "t=" << flown.t_s[i];
  }
}

TEST(FlightManagerRegainTest, LandOnRegainLandsWhereItHeld) {
  const Flown flown = Fly(LineFlight("failsafe: {on_camera_regained: land}\n"), OutageAt(9.0, 1.5));
  EXPECT_EQ(Joined(flown.modes), "wait takeoff track failsafe idle");
  EXPECT_TRUE(AnyEventHas(flown, "camera back, fixes fused for 1.0"));
  EXPECT_TRUE(AnyEventHas(flown, "failsafe landing done"));
}

TEST(FlightManagerRegainTest, HoldOnRegainHoldsUntilTheHoldsLimitThenLands) {
  const Flown flown = Fly(LineFlight("failsafe: {on_camera_regained: hold, hold_max_s: 8.0}\n"),
                          OutageAt(9.0, 1.5));
  EXPECT_EQ(Joined(flown.modes), "wait takeoff track failsafe idle");
  EXPECT_TRUE(AnyEventHas(flown, "holding until the hold's 8.000 s are over"));
  EXPECT_TRUE(AnyEventHas(flown, "failsafe hold for 8.0"));
}

TEST(FlightManagerRegainTest, ACameraThatFlickersNeverCountsAsBackAndTheHoldsLimitLands) {
  // GIVEN fixes in bursts: 0.4 s of fixes, then 0.8 s without (never 1 s lost, never
  // an uninterrupted second of fixes) from t = 9 s on
  const Flown flown = Fly(LineFlight("failsafe: {hold_max_s: 6.0, camera_lost_hold_s: 0.7}\n"),
                          [](double t) {
                            if (t < 9.0) return t - 0.3;
                            const double phase = std::fmod(t - 9.0, 1.2);
                            return (phase < 0.8 ? t - phase : t) - 0.3;
                          });
  EXPECT_EQ(Joined(flown.modes), "wait takeoff track failsafe idle");
  EXPECT_FALSE(AnyEventHas(flown, "camera back"));
  EXPECT_TRUE(AnyEventHas(flown, "failsafe hold for 6.0"));
}

TEST(FlightManagerRegainTest, AfterMaxResumesTheCameraBackLands) {
  // GIVEN three outages and max_resumes 2
  const Flown flown = Fly(LineFlight("failsafe: {max_resumes: 2}\n"), [](double t) {
    for (double from : {8.0, 13.0, 18.0}) {
      if (t >= from && t < from + 1.5) return from - 0.3;
    }
    return t - 0.3;
  });
  EXPECT_EQ(Joined(flown.modes), "wait takeoff track failsafe track failsafe track failsafe idle");
  EXPECT_TRUE(AnyEventHas(flown, "after 2 resumes, failsafe landing"));
}

TEST(FlightManagerRegainTest, LostLongerThanTheLandTimeLandsEvenIfTheCameraComesBack) {
  const Flown flown = Fly(LineFlight(), OutageAt(9.0, 4.0));
  EXPECT_EQ(Joined(flown.modes), "wait takeoff track failsafe idle");
  EXPECT_TRUE(AnyEventHas(flown, "camera lost for 3.0"));
  EXPECT_FALSE(AnyEventHas(flown, "camera back"));
}

TEST(FlightManagerRegainTest, AStreakOfGatedFixesHoldsThenLandsAndNeverResumes) {
  // GIVEN the line flight whose estimator reports 10 fixes gated in a row from t = 9 s
  // to 10 s (fixes 3 m off), after which the camera agrees again
  FlightManager manager(LineFlight());
  ScriptedVehicle vehicle;
  std::vector<std::string> events, modes;
  for (double t = 0.0; t < 60.0; t += kDt) {
    vehicle.estimate.t_s = t;
    const bool gating = t >= 9.0 && t < 10.0;
    vehicle.estimate.cam_gated_streak = gating ? static_cast<int>((t - 9.0) / 0.1) + 1 : 0;
    vehicle.estimate.innov_cam = gating ? Eigen::Vector4d(3.0, 0.0, 0.0, 0.0) : Eigen::Vector4d::Zero();
    const double last_fused = (gating ? 9.0 : t) - 0.3;
    const FlightStep step = manager.Step(t, vehicle.estimate, t >= 1.0, last_fused);
    if (!step.event.empty()) events.push_back(step.event);
    if (modes.empty() || modes.back() != ToString(step.mode)) modes.push_back(ToString(step.mode));
    vehicle.Follow(step);
    vehicle.Imu(t, step, &manager);
  }
  // THEN it held on dead reckoning for the inconsistent camera and landed; no resume
  EXPECT_EQ(Joined(modes), "wait takeoff track failsafe idle");
  const std::string all = Joined(events);
  EXPECT_NE(all.find("camera inconsistent: 10 fixes gated in a row (the last 3.000 m from the "
                     "estimate: n=3.000"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("camera inconsistent, held 2.0"), std::string::npos) << all;
  EXPECT_EQ(all.find("camera back"), std::string::npos) << all;
}

}  // namespace
}  // namespace hexsim::fsw

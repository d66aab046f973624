// Tests of fsw/config.cc: the shipped default file, the dump/parse round trip, and that
// every kind of bad input names the key and the line.
#include "fsw/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace hexsim::fsw {
namespace {

using ::testing::HasSubstr;

const std::string kDefaultPath = std::string(HEXSIM_SOURCE_DIR) + "/fsw/config/default.yaml";

// Returns the ConfigError message of parsing `text`, or "" when it parses.
std::string ErrorOf(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    ParseConfig(text, "test.yaml", overrides);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigTest, DefaultFileEqualsBuiltInDefaults) {
  // GIVEN the shipped default.yaml and an empty file
  // WHEN both are loaded
  // THEN every effective value is the same (the file documents the built-in values).
  const FswConfig from_file = LoadConfig(kDefaultPath);
  const FswConfig built_in = ParseConfig("", "empty.yaml");
  EXPECT_EQ(DumpConfig(from_file), DumpConfig(built_in));
  EXPECT_DOUBLE_EQ(from_file.vehicle.mass_kg, 2.0);
  EXPECT_DOUBLE_EQ(from_file.vehicle.k_F_N_per_unit2, 0.00017);
  EXPECT_EQ(from_file.serial.debug_interval_10ms, 2);
  ASSERT_EQ(from_file.flight.trajectory.size(), 3u);
  EXPECT_TRUE(std::holds_alternative<TakeoffParams>(from_file.flight.trajectory.front()));
  EXPECT_TRUE(std::holds_alternative<LandingParams>(from_file.flight.trajectory.back()));
}

TEST(ConfigTest, DumpParsesBackToTheSameValues) {
  // GIVEN a config with every trajectory type and non-default values
  const std::string text = R"(
vehicle: {mass_kg: 2.25, lambda_1: 0.00012}
estimator: {accel_model: traditional, delay_compensation: false, substeps: 7,
            P0_diag: [1, 2, 3, 4, 5, 6, 7, 8, 9, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6]}
camera: {mode: trigger, rate_hz: 4, clock_offset: fixed, fixed_offset_s: -0.25, gs_read: on_arrival}
failsafe: {tilt_failure_rad: 0.9, tilt_failure_s: 0.5}
control: {lqr: {use_integrator: true}}
flight:
  trajectory:
    - {type: takeoff, height_m: 0.8, max_climb_speed_m_s: 0.4}
    - {type: smooth_line, end_ned_m: [1.5, -0.5, -0.5], max_speed_m_s: 0.25, hover_before_s: 4}
    - type: waypoints
      waypoints:
        - {p_ned_m: [1, 1, -1], psi_rad: 0.5, hold_s: 1}
        - {p_ned_m: [0, 1, -1], psi_rad: -0.5, hold_s: 0}
      max_speed_m_s: 0.4
    - {type: circle, radius_m: 0.7, speed_m_s: 0.3, revolutions: 1.5, clockwise: false}
    - {type: figure8, half_length_m: 0.9, speed_m_s: 0.35, laps: 2}
    - {type: hover, duration_s: 3}
    - {type: land, descent_speed_m_s: 0.3}
)";
  const FswConfig config = ParseConfig(text, "t.yaml");
  // WHEN it is dumped and parsed again
  const std::string dump = DumpConfig(config);
  const FswConfig again = ParseConfig(dump, "dump.yaml");
  // THEN the dump is a fixed point and the values survived
  EXPECT_EQ(DumpConfig(again), dump);
  EXPECT_DOUBLE_EQ(again.vehicle.mass_kg, 2.25);
  EXPECT_DOUBLE_EQ(again.estimator.mass_kg, 2.25);  // copied from vehicle
  EXPECT_DOUBLE_EQ(again.control.vehicle.mass_kg, 2.25);
  EXPECT_DOUBLE_EQ(again.vehicle.lam1x, 0.00012);  // lam1x omitted -> lambda_1
  EXPECT_EQ(again.estimator.accel_model, AccelModel::kTraditional);
  EXPECT_FALSE(again.estimator.delay_compensation);
  EXPECT_DOUBLE_EQ(again.estimator.P0_diag[11], 0.3);
  EXPECT_EQ(again.camera.mode, CameraConfig::Mode::kTrigger);
  EXPECT_DOUBLE_EQ(again.camera.fixed_offset_s, -0.25);
  EXPECT_EQ(again.camera.gs_read, CameraConfig::GsRead::kOnArrival);
  EXPECT_DOUBLE_EQ(again.failsafe.tilt_failure_rad, 0.9);
  EXPECT_DOUBLE_EQ(again.failsafe.tilt_failure_s, 0.5);
  EXPECT_TRUE(again.control.lqr.use_integrator);
  ASSERT_EQ(again.flight.trajectory.size(), 7u);
  const auto& waypoints = std::get<WaypointsParams>(again.flight.trajectory[2]);
  ASSERT_EQ(waypoints.waypoints.size(), 2u);
  EXPECT_DOUBLE_EQ(waypoints.waypoints[1].psi_rad, -0.5);
  EXPECT_FALSE(std::get<CircleParams>(again.flight.trajectory[3]).clockwise);
  EXPECT_DOUBLE_EQ(std::get<FigureEightParams>(again.flight.trajectory[4]).laps, 2.0);
}

TEST(ConfigTest, ThrustScaleAndLiftoffKeysLoadAndAreDumped) {
  // GIVEN a config setting the thrust scale's bounds, P0 and Q and the liftoff detection
  const std::string text = R"(
estimator: {thrust_scale_min: 0.6, thrust_scale_max: 1.7,
            P0_diag: [1, 2, 3, 4, 5, 6, 7, 8, 9, 0.1, 0.2, 0.3, 0.04, 0.05, 0.06],
            Q_diag_psd: [0, 0, 0, 0.002, 0.002, 0.002, 0, 0, 0, 1e-7, 1e-7, 1e-7, 3e-6, 1e-7, 2e-7]}
flight: {liftoff_height_m: 0.08, liftoff_fixes: 3, liftoff_accel_m_s2: 0.7,
         liftoff_accel_samples: 8}
)";
  // WHEN it is loaded
  const FswConfig config = ParseConfig(text, "t.yaml");
  // THEN the values are set
  EXPECT_DOUBLE_EQ(config.estimator.thrust_scale_min, 0.6);
  EXPECT_DOUBLE_EQ(config.estimator.thrust_scale_max, 1.7);
  EXPECT_DOUBLE_EQ(config.estimator.P0_diag[12], 0.04);
  EXPECT_DOUBLE_EQ(config.estimator.Q_diag_psd[12], 3e-6);
  EXPECT_DOUBLE_EQ(config.flight.liftoff_height_m, 0.08);
  EXPECT_EQ(config.flight.liftoff_fixes, 3);
  EXPECT_DOUBLE_EQ(config.flight.liftoff_accel_m_s2, 0.7);
  EXPECT_EQ(config.flight.liftoff_accel_samples, 8);
  // AND the dump names every key and parses back to the same values
  const std::string dump = DumpConfig(config);
  for (const char* key : {"thrust_scale_min", "thrust_scale_max", "liftoff_height_m",
                          "liftoff_fixes", "liftoff_accel_m_s2", "liftoff_accel_samples"}) {
    EXPECT_THAT(dump, HasSubstr(key));
  }
  const FswConfig again = ParseConfig(dump, "dump.yaml");
  EXPECT_EQ(DumpConfig(again), dump);
  EXPECT_DOUBLE_EQ(again.estimator.thrust_scale_max, 1.7);
  EXPECT_DOUBLE_EQ(again.estimator.P0_diag[12], 0.04);
  EXPECT_EQ(again.flight.liftoff_accel_samples, 8);
  // AND the defaults are those documented in default.yaml
  const FswConfig defaults = ParseConfig("", "empty.yaml");
  EXPECT_DOUBLE_EQ(defaults.estimator.thrust_scale_min, 0.5);
  EXPECT_DOUBLE_EQ(defaults.estimator.thrust_scale_max, 2.0);
  EXPECT_DOUBLE_EQ(defaults.flight.liftoff_height_m, 0.05);
  EXPECT_EQ(defaults.flight.liftoff_fixes, 3);
}

TEST(ConfigTest, ThrustScaleAndLiftoffKeysAreRangeChecked) {
  EXPECT_THAT(ErrorOf("estimator:\n  thrust_scale_min: 1.2\n"),
              HasSubstr("test.yaml:2: key 'estimator.thrust_scale_min': value 1.2 is outside"));
  EXPECT_THAT(ErrorOf("estimator:\n  thrust_scale_max: 0.9\n"),
              HasSubstr("test.yaml:2: key 'estimator.thrust_scale_max': value 0.9 is outside"));
  EXPECT_THAT(ErrorOf("flight:\n  liftoff_height_m: 0\n"),
              HasSubstr("test.yaml:2: key 'flight.liftoff_height_m': value 0"));
  EXPECT_THAT(ErrorOf("flight:\n  liftoff_fixes: 0\n"),
              HasSubstr("test.yaml:2: key 'flight.liftoff_fixes': value 0"));
  EXPECT_THAT(ErrorOf("flight:\n  liftoff_accel_m_s2: 25\n"),
              HasSubstr("test.yaml:2: key 'flight.liftoff_accel_m_s2': value 25"));
  EXPECT_THAT(ErrorOf("flight:\n  liftoff_accel_samples: 1001\n"),
              HasSubstr("test.yaml:2: key 'flight.liftoff_accel_samples': value 1001"));
  EXPECT_THAT(ErrorOf("estimator:\n  P0_diag: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1]\n"),
              HasSubstr("key 'estimator.P0_diag': expected a list of 15 numbers, got a list of 14"));
  EXPECT_THAT(ErrorOf("", {"flight.liftoff_fixes=-2"}),
              HasSubstr("--set flight.liftoff_fixes=-2: key 'flight.liftoff_fixes': value"));
}

TEST(ConfigTest, SlowDescentKeysAreCheckedTogether) {
  EXPECT_THAT(ErrorOf("failsafe:\n  slow_descent_touchdown_fraction: 0.95\n"),
              HasSubstr("test.yaml:2: key 'failsafe.slow_descent_touchdown_fraction': must be below"));
  EXPECT_THAT(ErrorOf("failsafe:\n  slow_descent_thrust_fraction: 0.995\n"),
              HasSubstr("key 'failsafe.slow_descent_thrust_fraction': value 0.995 is outside"));
  const FswConfig defaults = ParseConfig("", "default");
  EXPECT_DOUBLE_EQ(defaults.failsafe.slow_descent_thrust_fraction, 0.95);
  EXPECT_DOUBLE_EQ(defaults.failsafe.slow_descent_gain_per_s, 2.0);
  EXPECT_DOUBLE_EQ(defaults.failsafe.slow_descent_touchdown_fraction, 0.75);
}

TEST(ConfigTest, UnknownKeyNamesKeyAndLine) {
  EXPECT_THAT(ErrorOf("vehicle:\n  mass_kg: 2.0\n  mass_kgg: 2.0\n"),
              HasSubstr("test.yaml:3: key 'vehicle.mass_kgg': unknown key"));
  EXPECT_THAT(ErrorOf("\nvehicel:\n  mass_kg: 2.0\n"), HasSubstr("test.yaml:2: key 'vehicel': unknown key"));
}

TEST(ConfigTest, WrongTypeNamesKeyAndLine) {
  EXPECT_THAT(ErrorOf("vehicle:\n  mass_kg: heavy\n"),
              HasSubstr("test.yaml:2: key 'vehicle.mass_kg': expected a number, got 'heavy'"));
  EXPECT_THAT(ErrorOf("serial:\n  debug_interval_10ms: 2.5\n"),
              HasSubstr("test.yaml:2: key 'serial.debug_interval_10ms': expected an integer"));
  EXPECT_THAT(ErrorOf("estimator:\n  delay_compensation: maybe\n"),
              HasSubstr("test.yaml:2: key 'estimator.delay_compensation': expected true or false"));
  EXPECT_THAT(ErrorOf("estimator:\n  accel_model: magic\n"),
              HasSubstr("test.yaml:2: key 'estimator.accel_model': expected one of {rotor_drag, traditional}"));
  EXPECT_THAT(ErrorOf("estimator:\n  R_cam_var: [1, 2, 3]\n"),
              HasSubstr("test.yaml:2: key 'estimator.R_cam_var': expected a list of 4 numbers, got a list of 3"));
  EXPECT_THAT(ErrorOf("camera:\n  gs_read: sometimes\n"),
              HasSubstr("test.yaml:2: key 'camera.gs_read': expected one of {auto, d_frame, on_arrival}"));
  EXPECT_THAT(ErrorOf("vehicle: 3\n"), HasSubstr("test.yaml:1: key 'vehicle': expected a mapping"));
  EXPECT_THAT(ErrorOf("vehicle:\n  mass_kg: .nan\n"), HasSubstr("expected a finite number"));
}

TEST(ConfigTest, OutOfRangeNamesKeyAndLine) {
  EXPECT_THAT(ErrorOf("vehicle:\n  mass_kg: -1\n"),
              HasSubstr("test.yaml:2: key 'vehicle.mass_kg': value -1.0 is outside [0.1, 50.0]"));
  EXPECT_THAT(ErrorOf("estimator:\n  R_cam_var: [0.1, 0.1, -0.1, 0.1]\n"),
              HasSubstr("test.yaml:2: key 'estimator.R_cam_var[2]': value -0.1 is outside"));
  // Checks across keys point at the first key named.
  EXPECT_THAT(ErrorOf("vehicle:\n  motor_min_unit: 240\n  motor_max_unit: 230\n"),
              HasSubstr("test.yaml:2: key 'vehicle.motor_min_unit': must be below"));
  // The components' own validation is reported against the config.
  EXPECT_THAT(ErrorOf("control:\n  lqr:\n    q_pos_per_m2: [4, 0, 6]\n"),
              HasSubstr("test.yaml:1: key 'control':"));
}

TEST(ConfigTest, TrajectoryErrorsNameTheSegment) {
  const std::string head = "flight:\n  trajectory:\n    - {type: takeoff}\n";
  EXPECT_THAT(ErrorOf(head + "    - {type: loop}\n    - {type: land}\n"),
              HasSubstr("test.yaml:4: key 'flight.trajectory.1.type': expected one of {hover,"));
  // A field of another segment type is an unknown key of this one.
  EXPECT_THAT(ErrorOf(head + "    - {type: hover, height_m: 1}\n    - {type: land}\n"),
              HasSubstr("test.yaml:4: key 'flight.trajectory.1.height_m': unknown key"));
  EXPECT_THAT(ErrorOf("flight:\n  trajectory:\n    - {type: hover}\n    - {type: land}\n"),
              HasSubstr("key 'flight.trajectory': must be a list that starts with a takeoff"));
  EXPECT_THAT(ErrorOf(head + "    - {type: land}\n    - {type: hover}\n    - {type: land}\n"),
              HasSubstr("key 'flight.trajectory.1.type': takeoff and land may only be"));
  EXPECT_THAT(ErrorOf(head + "    - {type: waypoints, waypoints: []}\n    - {type: land}\n"),
              HasSubstr("test.yaml:4: key 'flight.trajectory.1': "));
}

TEST(ConfigTest, OverridesApplyAndAreNamedInErrors) {
  const FswConfig config = ParseConfig(
      "vehicle: {mass_kg: 2.0}\nflight:\n  trajectory: [{type: takeoff}, {type: hover}, {type: land}]\n",
      "t.yaml",
                                       {"vehicle.mass_kg=2.5", "camera.mode=trigger",
                                        "flight.trajectory.1.duration_s=3", "serial.debug_interval_10ms=5"});
  EXPECT_DOUBLE_EQ(config.vehicle.mass_kg, 2.5);
  EXPECT_EQ(config.camera.mode, CameraConfig::Mode::kTrigger);
  EXPECT_DOUBLE_EQ(std::get<HoverParams>(config.flight.trajectory[1]).duration_s, 3.0);
  EXPECT_EQ(config.serial.debug_interval_10ms, 5);
  EXPECT_THAT(ErrorOf("", {"vehicle.mass_kgg=1"}),
              HasSubstr("--set vehicle.mass_kgg=1: key 'vehicle.mass_kgg': unknown key"));
  EXPECT_THAT(ErrorOf("", {"vehicle.mass_kg=-3"}), HasSubstr("--set vehicle.mass_kg=-3: key 'vehicle.mass_kg': value"));
  EXPECT_THAT(ErrorOf("", {"vehicle.mass_kg"}), HasSubstr("expected KEY.PATH=VALUE"));
  EXPECT_THAT(ErrorOf("", {"flight.trajectory.9.duration_s=1"}), HasSubstr("is not an index of the list"));
}

TEST(ConfigTest, FileErrors) {
  EXPECT_THROW(LoadConfig("/nonexistent/hexfsw.yaml"), ConfigError);
  EXPECT_THAT(ErrorOf("vehicle: [1, 2\n"), HasSubstr("test.yaml:"));
  EXPECT_THAT(ErrorOf("vehicle: [1, 2\n"), HasSubstr("YAML syntax error"));
}

TEST(ConfigTest, FailsafeRegainKeysLoadAndAreDumped) {
  // GIVEN the camera-regained policy, the hold limit and the rejoin keys
  const std::string text = R"(
failsafe: {camera_regained_s: 1.5, camera_regained_max_gap_s: 0.4, on_camera_regained: land,
           hold_max_s: 20, max_resumes: 1, rejoin_speed_m_s: 0.4, rejoin_min_s: 3,
           land_rebase_m: 0.8}
)";
  const FswConfig config = ParseConfig(text, "t.yaml");
  // THEN they load, and the dump gives them back
  EXPECT_EQ(config.failsafe.on_camera_regained, FailsafeConfig::OnCameraRegained::kLand);
  EXPECT_DOUBLE_EQ(config.failsafe.camera_regained_s, 1.5);
  EXPECT_DOUBLE_EQ(config.failsafe.camera_regained_max_gap_s, 0.4);
  EXPECT_DOUBLE_EQ(config.failsafe.hold_max_s, 20.0);
  EXPECT_EQ(config.failsafe.max_resumes, 1);
  EXPECT_DOUBLE_EQ(config.failsafe.rejoin_speed_m_s, 0.4);
  EXPECT_DOUBLE_EQ(config.failsafe.rejoin_min_s, 3.0);
  EXPECT_DOUBLE_EQ(config.failsafe.land_rebase_m, 0.8);
  const std::string dump = DumpConfig(config);
  EXPECT_NE(dump.find("on_camera_regained: land"), std::string::npos) << dump;
  EXPECT_EQ(DumpConfig(ParseConfig(dump, "dump.yaml")), dump);
  // AND the default policy is resume
  EXPECT_EQ(ParseConfig("", "default").failsafe.on_camera_regained,
            FailsafeConfig::OnCameraRegained::kResume);
  // AND an unknown policy names the key and the line
  try {
    ParseConfig("failsafe:\n  on_camera_regained: retry\n", "bad.yaml");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("failsafe.on_camera_regained"), std::string::npos) << e.what();
  }
}

TEST(ConfigTest, LogSyncKeysLoadAndAreDumped) {
  const FswConfig config =
      ParseConfig("log: {flush_period_s: 0.25, fsync_period_s: 2.0, events_reserve_bytes: 4096}\n", "t.yaml");
  EXPECT_DOUBLE_EQ(config.log.flush_period_s, 0.25);
  EXPECT_DOUBLE_EQ(config.log.fsync_period_s, 2.0);
  EXPECT_EQ(config.log.events_reserve_bytes, 4096);
  const std::string dump = DumpConfig(config);
  EXPECT_NE(dump.find("fsync_period_s: 2"), std::string::npos) << dump;
  EXPECT_EQ(DumpConfig(ParseConfig(dump, "dump.yaml")), dump);
  EXPECT_DOUBLE_EQ(ParseConfig("", "default").log.fsync_period_s, 1.0);
}

}  // namespace
}  // namespace hexsim::fsw

// hexfsw's configuration: every parameter the flight software uses, in one YAML file
// (fsw/config/default.yaml). The loader rejects unknown keys, wrong types and values
// outside their documented range with a message naming the file, the line and the
// full key path; the effective configuration (every value, defaults included) can be
// written back as YAML so that hexfsw prints and logs exactly what it flies with.
//
// SI units everywhere except in `units` (the one conversion table between MikroKopter
// values and SI) and in `serial` (the board's own units for the debug interval).
#pragma once

#include <array>
#include <map>
#include <string>
#include <vector>

#include "bridge/schema/schema.h"
#include "bridge/wire/check.h"
#include "fsw/control/controller.h"
#include "fsw/control/trajectories.h"
#include "fsw/estimation/estimator_params.h"
#include "fsw/logging.h"

namespace YAML {
class Node;
}  // namespace YAML

namespace hexsim::fsw {

/// Bad configuration input. what() is "FILE:LINE: key 'a.b.c': problem" (or names the
/// `--set` override that carried the bad value).
using ConfigError = hexsim::InputError;

/// Vehicle constants (report Section II-B; omega in MikroKopter motor units 0-255).
struct VehicleConfig {
  double mass_kg = 2.0;                 ///< m, total mass
  double g_m_s2 = 9.81;                 ///< gravity
  double k_F_N_per_unit2 = 0.00017;     ///< thrust per omega^2, eq. (1)
  double lambda_1 = 0.0001;             ///< rotor drag, N / (unit m/s), eq. (3)
  /// Rotor drag the estimator uses on body x and y in eq. (22) (the report's lam1x,
  /// lam1y); a value left out (or null) in YAML takes lambda_1.
  double lam1x = 0.0001;
  double lam1y = 0.0001;                ///< see lam1x
  double k_m_per_s = 20.0;              ///< motor first-order rate, eq. (15)
  double motor_min_unit = 8.0;          ///< Gas_Min of the board
  double motor_max_unit = 230.0;        ///< Gas_Max of the board
};

/// MikroKopter debug values (`D` frame Analog[] index) to SI: value_SI = raw * scale.
struct DebugUnits {
  double angle_nick_rad = 0.0017453292519943296;  ///< index 0 AngleNick -> theta (0.1 deg)
  double angle_roll_rad = 0.0017453292519943296;  ///< index 1 AngleRoll -> phi (0.1 deg)
  double acc_nick_m_s2 = 0.01;    ///< index 2 AccNick -> specific force body x (FRD)
  double acc_roll_m_s2 = 0.01;    ///< index 3 AccRoll -> specific force body y (FRD)
  double yaw_gyro_rad_s = 0.001;  ///< index 4 YawGyro -> r (FRD)
  double acc_z_m_s2 = 0.01;       ///< index 6 AccZ -> specific force body z (FRD)
  double gas_unit = 1.0;          ///< index 7 Gas -> throttle in use, motor units
  double voltage_V = 0.1;         ///< index 9 Voltage
  double motor_unit = 1.0;        ///< indices 12-15, 18, 25 Motor1..6 -> motor units
  double gyro_nick_rad_s = 0.001; ///< index 16 GyroNick -> q (FRD)
  double gyro_roll_rad_s = 0.001; ///< index 17 GyroRoll -> p (FRD)
};

/// SI commands to ExternControl fields: field = round(value_SI / scale), then clamped.
struct ExternControlUnits {
  double nick_rad_per_unit = 0.0034906585039886592;  ///< theta setpoint per Nick unit (Stick_P x angle per stick unit)
  double roll_rad_per_unit = 0.0034906585039886592;  ///< phi setpoint per Roll unit
  double yaw_rad_s_per_unit = 0.01;  ///< yaw-rate setpoint per Yaw unit
  int gas_min_unit = 0;              ///< lowest Gas sent while flying (motor units)
  int gas_max_unit = 220;            ///< highest Gas sent (motor units, <= 255)
  int nick_max_unit = 127;           ///< |Nick| limit (<= 127)
  int roll_max_unit = 127;           ///< |Roll| limit (<= 127)
  int yaw_max_unit = 127;            ///< |Yaw| limit (<= 127)
};

/// The conversion table between MikroKopter values and SI.
struct UnitsConfig {
  DebugUnits debug;
  ExternControlUnits extern_control;
};

/// Serial link and FlightCtrl protocol housekeeping.
struct SerialConfig {
  int debug_interval_10ms = 2;        ///< `d` interval in firmware 10 ms units (2: about 45 Hz, the firmware adding 1-2 ms)
  double debug_renew_s = 1.0;         ///< renew the `D` subscription this often (lapses at 4 s)
  double request_retry_s = 0.5;       ///< resend an unanswered start-up request after this
  double startup_timeout_s = 10.0;    ///< give up the start-up handshake after this
  int confirm_timeout_frames = 5;     ///< a `B` not seen after this many later `b` counts as missing
};

/// The flight: arming detection and the trajectory flown after takeoff.
struct FlightConfig {
  double armed_motor_min_unit = 8.0;   ///< all six motor values at least this -> board armed
  double armed_hold_s = 0.5;           ///< armed for this long before takeoff starts
  double landed_speed_m_s = 0.1;       ///< |vertical speed| below this near the floor -> landed
  double landed_hold_s = 1.0;          ///< landed for this long -> motors to idle
  /// During the takeoff the vehicle counts as on the floor until liftoff_fixes
  /// consecutive camera fixes put it this far above the mean of the fixes taken at the
  /// floor (while it waited, and since, below this height): on the floor the filter's thrust model does not hold (the floor carries
  /// what the rotors do not), so the thrust scale is learned only after the liftoff.
  double liftoff_height_m = 0.05;
  int liftoff_fixes = 3;               ///< consecutive fixes above liftoff_height_m -> liftoff
  /// ... or until the mean body-z specific force of the last liftoff_accel_samples IMU
  /// samples is this much beyond its mean while the vehicle waited (the floor can only
  /// push: a vehicle accelerating upward has left it). Detects a liftoff long before a
  /// slow or delayed camera can.
  double liftoff_accel_m_s2 = 0.5;
  int liftoff_accel_samples = 5;       ///< IMU samples averaged for liftoff_accel_m_s2
  /// The takeoff's spool-up: until the liftoff the thrust command ramps from
  /// takeoff_thrust_start x m g up by takeoff_thrust_ramp_per_s x m g each second, at
  /// most takeoff_thrust_max x m g, with the LQR's attitude for the trajectory's first
  /// point, which waits there; the trajectory's clock starts at the liftoff. A vehicle
  /// heavier or weaker than configured lifts when the ramp reaches its weight instead of
  /// lagging its climb.
  double takeoff_thrust_start = 0.7;
  double takeoff_thrust_ramp_per_s = 0.5;
  double takeoff_thrust_max = 1.8;
  /// No liftoff this long after the ramp reached takeoff_thrust_max: motors to idle.
  double liftoff_timeout_s = 3.0;
  /// The touchdown detector is armed only when the estimate is within this height of
  /// the takeoff point (a gust at height is not the floor).
  double touchdown_arm_height_m = 0.3;
  /// During a landing (the land segment or a failsafe landing), the mean over
  /// touchdown_accel_samples IMU samples of the upward body-z specific force beyond the
  /// thrust per mass the motors give (s k_F sum omega^2 / m, with the estimator's thrust
  /// scale s) above this is the touchdown: the floor carries the vehicle, motors to idle.
  double touchdown_accel_m_s2 = 0.3;
  int touchdown_accel_samples = 5;     ///< IMU samples averaged for touchdown_accel_m_s2
  /// The same threshold with no fix fused within failsafe.camera_lost_hold_s: dead
  /// reckoning moves the learned thrust scale the push is measured against (3.5 %,
  /// about 0.31 m/s^2 of apparent push in the air, after 6 s without the camera in a
  /// turn), so a larger push is asked for.
  double touchdown_accel_stale_m_s2 = 0.6;
  /// In order: a takeoff, any airborne segments, a land. Each segment starts at rest
  /// where the previous one ended, the takeoff where the vehicle stands when armed;
  /// the land's touchdown_d_m is set to the d of that takeoff point when the flight
  /// starts (it is not read from YAML).
  std::vector<TrajectorySegment> trajectory = {TakeoffParams{1.0, 0.5}, HoverParams{10.0},
                                               LandingParams{0.0, 0.2, 0.1, 0.05}};
};

/// Ground Station camera measurements and the clock offset.
struct CameraConfig {
  enum class Mode { kPush, kTrigger };
  enum class ClockOffset { kEstimate, kFixed };
  /// When Ground Station packets are read: at each D frame (the lockstep's deterministic
  /// order), as soon as they arrive (exact time-sync stamps on the vehicle), or auto:
  /// on arrival with --clock monotonic, at D frames with --clock sim.
  enum class GsRead { kAuto, kAtDFrame, kOnArrival };
  Mode mode = Mode::kPush;            ///< GS pushes poses, or hexfsw triggers each picture
  double rate_hz = 10.0;              ///< trigger rate (trigger mode)
  ClockOffset clock_offset = ClockOffset::kEstimate;  ///< time-sync estimate or fixed_s
  double fixed_offset_s = 0.0;        ///< GS clock minus vehicle clock, when fixed
  double time_sync_period_s = 0.5;    ///< time-sync request period (estimate mode)
  int time_sync_min_exchanges = 8;    ///< exchanges needed before the estimate is used
  double time_sync_step_threshold = 12.0;  ///< CUSUM threshold of the GS clock-step test (0: off)
  GsRead gs_read = GsRead::kAuto;     ///< when Ground Station packets are read
};

/// Failsafe timings.
struct FailsafeConfig {
  /// What a camera-lost hold does once fixes have been fused again for
  /// camera_regained_s: rejoin the plan where it was left (its clock paused during the
  /// hold), land where the vehicle is, or go on holding (on the camera now) until
  /// hold_max_s.
  enum class OnCameraRegained { kResume, kLand, kHold };
  double camera_lost_hold_s = 1.0;    ///< no fused camera for this long -> hold on dead reckoning
  double camera_lost_land_s = 3.0;    ///< no fused camera for this long -> descend and land
  /// During a camera-lost hold, fixes fused over this span of image time, none more
  /// than camera_regained_max_gap_s after the one before, are the camera regained.
  double camera_regained_s = 1.0;
  /// The longest gap between two fused fixes that still counts as a camera fusing
  /// without interruption (more than the camera's period: 0.5 s at the report's 2 Hz).
  double camera_regained_max_gap_s = 0.6;
  OnCameraRegained on_camera_regained = OnCameraRegained::kResume;  ///< see OnCameraRegained
  /// A failsafe hold (camera lost, camera inconsistent) that lasts this long lands,
  /// whatever the camera does meanwhile.
  double hold_max_s = 15.0;
  /// The camera regained after this many resumes in one flight lands instead: a camera
  /// that keeps dropping out is not one to fly a plan on.
  int max_resumes = 3;
  /// This many consecutive camera fixes rejected by the estimator's chi-square gate
  /// are a camera inconsistent with the estimate: hold on dead reckoning, then land
  /// after camera_lost_land_s - camera_lost_hold_s of hold, whatever the camera does
  /// meanwhile (which of the two is wrong is not known, so never resume, and never
  /// fuse a fix the gate refused). 0: off.
  int camera_inconsistent_fixes = 10;
  /// The rejoin after a hold: a minimum-jerk transition from the hold point to the
  /// plan's state where the hold paused it, at this peak speed ...
  double rejoin_speed_m_s = 0.3;
  double rejoin_min_s = 2.0;          ///< ... taking at least this long
  /// A failsafe landing whose point is this far (horizontally) from the estimate once
  /// the camera is back (fixes fused within camera_lost_hold_s after dead reckoning)
  /// starts again where the vehicle is, once per landing.
  double land_rebase_m = 0.5;
  /// A failsafe landing on dead reckoning (no fix fused within camera_lost_hold_s)
  /// commands at most this tilt [rad]: a velocity estimate gone wrong then accelerates
  /// the vehicle sideways by at most g tan(this), and it meets the floor slowly enough
  /// not to tip over on its legs (it did, sliding at 1 m/s after a 13 deg command on a
  /// wrong velocity, in a 6 s outage).
  double dead_reckoning_max_tilt_rad = 0.1;
  double failsafe_descent_m_s = 0.3;  ///< descent rate of a failsafe landing
  double failsafe_touchdown_m_s = 0.1;  ///< its speed at the floor (at most the descent rate)
  /// A landing (the plan's or a failsafe one) whose time runs out without a touchdown
  /// seen, and without the camera to say it is on the floor, is not ended on the
  /// estimate: the vehicle descends level with its measured body-z specific force held
  /// at this fraction of g (the thrust integrated on the accelerometer's error, so a
  /// (1 - fraction) g descent whatever the position estimate and the learned thrust
  /// scale say), until the floor carries it (slow_descent_touchdown_fraction).
  double slow_descent_thrust_fraction = 0.95;
  /// The slow descent's thrust changes by this x m x (specific force error) per second.
  double slow_descent_gain_per_s = 2.0;
  /// In the slow descent the floor carries the vehicle when the commanded thrust is
  /// below this fraction of the weight while the measured specific force still is
  /// slow_descent_thrust_fraction g or more (the vehicle not falling): motors to idle.
  double slow_descent_touchdown_fraction = 0.75;
  double d_frame_silence_s = 0.5;     ///< no `D` frame for this long -> link lost
  /// Attitude failure (a tumble, e.g. after a motor failure): estimated tilt (the angle
  /// between body down and NED down) above this for tilt_failure_s in the air -> motors off.
  double tilt_failure_rad = 1.05;
  double tilt_failure_s = 0.3;        ///< ... for this long
  /// The board's battery voltage (D frame Voltage) below this for low_battery_s in the
  /// air -> descend and land where the vehicle is (a 4S pack at 3.3 V per cell, the
  /// FlightCtrl's own low-voltage warning); 0 turns it off. A reading <= 0 is no reading.
  double low_battery_V = 13.2;
  double low_battery_s = 2.0;         ///< ... for this long (load spikes sag the voltage briefly)
  double low_battery_filter_s = 1.0;  ///< time constant of the voltage's low-pass (0: none)
};

/// The Ground Station link's receiver rules when it is signed (--gs-key): the
/// signature's stale window, the caps on packets, bytes and connections, and the
/// time-sync requests awaiting a reply (docs/flying_the_hexakopter.md, "The link key").
struct GsLinkConfig {
  int link_id = 0;                    ///< hexfsw's own signing link id (the GS's differ)
  double stale_window_s = 2.0;        ///< signed packets older than this are stale [s]
  double max_packets_per_s = 2000.0;  ///< packets checked per second and connection
  double max_packets_burst = 400.0;   ///< ... back to back
  int max_bytes_per_drain = 16384;    ///< bytes read per D frame at most (bounded work)
  int max_pending_connections = 4;    ///< newcomers held while the peer keeps the link
  double pending_timeout_s = 2.0;     ///< a newcomer must authenticate within this [s]
  double max_accepts_per_s = 5.0;     ///< connections accepted per second (more: closed)
  double accept_burst = 5.0;          ///< ... back to back
  int time_sync_outstanding = 128;    ///< requests remembered for matching their replies
  double report_period_s = 1.0;       ///< rejected packets: one events.log line at most this often
};

/// Log files: how often they are flushed and fsync'd, events.log's reserve
/// (fsw/logging.h).
using LogConfig = RunLogParams;

/// hexfsw's built-in controller parameters: ControllerParams' own defaults with the
/// position-error integrator on, which removes the steady hover offset that the board's
/// own attitude bias (its accelerometer drift compensation) leaves.
inline ControllerParams DefaultFswControllerParams() {
  ControllerParams params;
  params.lqr.use_integrator = true;
  return params;
}

/// Everything hexfsw reads from its YAML file.
struct FswConfig {
  VehicleConfig vehicle;
  UnitsConfig units;
  SerialConfig serial;
  EstimatorParams estimator;  ///< vehicle constants are copied in from `vehicle`
  ControllerParams control = DefaultFswControllerParams();  ///< vehicle (mass, g) is copied in from `vehicle`
  FlightConfig flight;
  CameraConfig camera;
  FailsafeConfig failsafe;
  LogConfig log;
  GsLinkConfig gs_link;
};

// ---------------------------------------------------------------------------------
// The schema (bridge/schema/schema.h): key names, ranges and nesting of every
// parameter, beside the structs; the components' own parts (estimator, controller,
// trajectory segments) are declared beside theirs.

template <class V>
void VisitParams(V& v, VehicleConfig& x) {
  v.Num("mass_kg", x.mass_kg, 0.1, 50);
  v.Num("g_m_s2", x.g_m_s2, 9.7, 9.9);
  v.Num("k_F_N_per_unit2", x.k_F_N_per_unit2, 1e-7, 1e-1);
  v.Num("lambda_1", x.lambda_1, 0, 1e-1);
  v.Num("lam1x", x.lam1x, 0, 1e-1);
  v.Num("lam1y", x.lam1y, 0, 1e-1);
  v.Num("k_m_per_s", x.k_m_per_s, 0.1, 1000);
  v.Num("motor_min_unit", x.motor_min_unit, 0, 255);
  v.Num("motor_max_unit", x.motor_max_unit, 1, 255);
}

template <class V>
void VisitParams(V& v, DebugUnits& x) {
  v.Num("angle_nick_rad", x.angle_nick_rad, -1, 1);
  v.Num("angle_roll_rad", x.angle_roll_rad, -1, 1);
  v.Num("acc_nick_m_s2", x.acc_nick_m_s2, -1, 1);
  v.Num("acc_roll_m_s2", x.acc_roll_m_s2, -1, 1);
  v.Num("yaw_gyro_rad_s", x.yaw_gyro_rad_s, -1, 1);
  v.Num("acc_z_m_s2", x.acc_z_m_s2, -1, 1);
  v.Num("gas_unit", x.gas_unit, -10, 10);
  v.Num("voltage_V", x.voltage_V, -10, 10);
  v.Num("motor_unit", x.motor_unit, -10, 10);
  v.Num("gyro_nick_rad_s", x.gyro_nick_rad_s, -1, 1);
  v.Num("gyro_roll_rad_s", x.gyro_roll_rad_s, -1, 1);
}

template <class V>
void VisitParams(V& v, ExternControlUnits& x) {
  v.Num("nick_rad_per_unit", x.nick_rad_per_unit, -1, 1);
  v.Num("roll_rad_per_unit", x.roll_rad_per_unit, -1, 1);
  v.Num("yaw_rad_s_per_unit", x.yaw_rad_s_per_unit, -1, 1);
  v.Int("gas_min_unit", x.gas_min_unit, 0, 255);
  v.Int("gas_max_unit", x.gas_max_unit, 0, 255);
  v.Int("nick_max_unit", x.nick_max_unit, 0, 127);
  v.Int("roll_max_unit", x.roll_max_unit, 0, 127);
  v.Int("yaw_max_unit", x.yaw_max_unit, 0, 127);
}

template <class V>
void VisitParams(V& v, SerialConfig& x) {
  v.Int("debug_interval_10ms", x.debug_interval_10ms, 1, 255);
  v.Num("debug_renew_s", x.debug_renew_s, 0.05, 3.5);
  v.Num("request_retry_s", x.request_retry_s, 0.01, 10);
  v.Num("startup_timeout_s", x.startup_timeout_s, 0.1, 600);
  v.Int("confirm_timeout_frames", x.confirm_timeout_frames, 1, 200);
}

template <class V>
void VisitParams(V& v, FlightConfig& x) {
  v.Num("armed_motor_min_unit", x.armed_motor_min_unit, 0, 255);
  v.Num("armed_hold_s", x.armed_hold_s, 0, 60);
  v.Num("landed_speed_m_s", x.landed_speed_m_s, 0, 5);
  v.Num("landed_hold_s", x.landed_hold_s, 0, 60);
  v.Num("liftoff_height_m", x.liftoff_height_m, 0.001, 1);
  v.Int("liftoff_fixes", x.liftoff_fixes, 1, 100);
  v.Num("liftoff_accel_m_s2", x.liftoff_accel_m_s2, 0.01, 20);
  v.Int("liftoff_accel_samples", x.liftoff_accel_samples, 1, 1000);
  v.Num("takeoff_thrust_start", x.takeoff_thrust_start, 0, 2);
  v.Num("takeoff_thrust_ramp_per_s", x.takeoff_thrust_ramp_per_s, 0.01, 10);
  v.Num("takeoff_thrust_max", x.takeoff_thrust_max, 1, 5);
  v.Num("liftoff_timeout_s", x.liftoff_timeout_s, 0, 60);
  v.Num("touchdown_arm_height_m", x.touchdown_arm_height_m, 0.01, 10);
  v.Num("touchdown_accel_m_s2", x.touchdown_accel_m_s2, 0.01, 20);
  v.Num("touchdown_accel_stale_m_s2", x.touchdown_accel_stale_m_s2, 0.01, 20);
  v.Int("touchdown_accel_samples", x.touchdown_accel_samples, 1, 1000);
  v.List("trajectory", x.trajectory, [&](TrajectorySegment& s) { VisitParams(v, s); });
}

template <class V>
void VisitParams(V& v, CameraConfig& x) {
  using C = CameraConfig;
  v.Choice("mode", x.mode, schema::Choices<C::Mode>{{"push", C::Mode::kPush}, {"trigger", C::Mode::kTrigger}});
  v.Num("rate_hz", x.rate_hz, 0.1, 100);
  v.Choice("clock_offset", x.clock_offset,
           schema::Choices<C::ClockOffset>{{"estimate", C::ClockOffset::kEstimate},
                                           {"fixed", C::ClockOffset::kFixed}});
  v.Num("fixed_offset_s", x.fixed_offset_s, -1e6, 1e6);
  v.Num("time_sync_period_s", x.time_sync_period_s, 0.01, 60);
  v.Int("time_sync_min_exchanges", x.time_sync_min_exchanges, 1, 10000);
  v.Num("time_sync_step_threshold", x.time_sync_step_threshold, 0, 1000);
  v.Choice("gs_read", x.gs_read,
           schema::Choices<C::GsRead>{{"auto", C::GsRead::kAuto},
                                      {"d_frame", C::GsRead::kAtDFrame},
                                      {"on_arrival", C::GsRead::kOnArrival}});
}

template <class V>
void VisitParams(V& v, FailsafeConfig& x) {
  v.Num("camera_lost_hold_s", x.camera_lost_hold_s, 0.05, 600);
  v.Num("camera_lost_land_s", x.camera_lost_land_s, 0.05, 600);
  v.Num("dead_reckoning_max_tilt_rad", x.dead_reckoning_max_tilt_rad, 0.0, 1.0);
  v.Num("camera_regained_s", x.camera_regained_s, 0.0, 600);
  v.Num("camera_regained_max_gap_s", x.camera_regained_max_gap_s, 0.01, 10);
  using F = FailsafeConfig;
  v.Choice("on_camera_regained", x.on_camera_regained,
           schema::Choices<F::OnCameraRegained>{{"resume", F::OnCameraRegained::kResume},
                                                {"land", F::OnCameraRegained::kLand},
                                                {"hold", F::OnCameraRegained::kHold}});
  v.Num("hold_max_s", x.hold_max_s, 0.1, 3600);
  v.Int("max_resumes", x.max_resumes, 0, 1000);
  v.Int("camera_inconsistent_fixes", x.camera_inconsistent_fixes, 0, 100000);
  v.Num("rejoin_speed_m_s", x.rejoin_speed_m_s, 0.01, 5);
  v.Num("rejoin_min_s", x.rejoin_min_s, 0.1, 60);
  v.Num("land_rebase_m", x.land_rebase_m, 0.05, 100);
  v.Num("failsafe_descent_m_s", x.failsafe_descent_m_s, 0.01, 2);
  v.Num("failsafe_touchdown_m_s", x.failsafe_touchdown_m_s, 0.01, 2);
  v.Num("d_frame_silence_s", x.d_frame_silence_s, 0.05, 0.9);
  v.Num("slow_descent_thrust_fraction", x.slow_descent_thrust_fraction, 0.5, 0.99);
  v.Num("slow_descent_gain_per_s", x.slow_descent_gain_per_s, 0.1, 50);
  v.Num("slow_descent_touchdown_fraction", x.slow_descent_touchdown_fraction, 0.1, 0.95);
  v.Num("tilt_failure_rad", x.tilt_failure_rad, 0.2, 3.2);
  v.Num("tilt_failure_s", x.tilt_failure_s, 0.0, 10);
  v.Num("low_battery_V", x.low_battery_V, 0, 60);
  v.Num("low_battery_s", x.low_battery_s, 0, 60);
  v.Num("low_battery_filter_s", x.low_battery_filter_s, 0, 60);
}

template <class V>
void VisitParams(V& v, GsLinkConfig& x) {
  v.Int("link_id", x.link_id, 0, 255);
  v.Num("stale_window_s", x.stale_window_s, 0.01, 60);
  v.Num("max_packets_per_s", x.max_packets_per_s, 1, 1e6);
  v.Num("max_packets_burst", x.max_packets_burst, 1, 1e6);
  v.Int("max_bytes_per_drain", x.max_bytes_per_drain, 143, 1 << 24);
  v.Int("max_pending_connections", x.max_pending_connections, 1, 64);
  v.Num("pending_timeout_s", x.pending_timeout_s, 0.01, 60);
  v.Num("max_accepts_per_s", x.max_accepts_per_s, 0.01, 1000);
  v.Num("accept_burst", x.accept_burst, 1, 1000);
  v.Int("time_sync_outstanding", x.time_sync_outstanding, 1, 1024);
  v.Num("report_period_s", x.report_period_s, 0.01, 3600);
}

template <class V>
void VisitParams(V& v, LogConfig& x) {
  v.Num("flush_period_s", x.flush_period_s, 0.01, 1.0);
  v.Num("fsync_period_s", x.fsync_period_s, 0.01, 60.0);
  v.Int("events_reserve_bytes", x.events_reserve_bytes, 0, 64 << 20);
}

/// The whole configuration file: one section per component.
template <class V>
void VisitParams(V& v, FswConfig& c) {
  v.Section("vehicle", [&] { VisitParams(v, c.vehicle); });
  v.Section("units", [&] {
    v.Section("debug", [&] { VisitParams(v, c.units.debug); });
    v.Section("extern_control", [&] { VisitParams(v, c.units.extern_control); });
  });
  v.Section("serial", [&] { VisitParams(v, c.serial); });
  v.Section("estimator", [&] { VisitParams(v, c.estimator); });
  v.Section("control", [&] { VisitParams(v, c.control); });
  v.Section("flight", [&] { VisitParams(v, c.flight); });
  v.Section("camera", [&] { VisitParams(v, c.camera); });
  v.Section("failsafe", [&] { VisitParams(v, c.failsafe); });
  v.Section("log", [&] { VisitParams(v, c.log); });
  v.Section("gs_link", [&] { VisitParams(v, c.gs_link); });
}

/// Loads `path`, then applies each `overrides` entry ("key.path=value", value in YAML
/// syntax) and checks every key, type and range. Keys that are absent keep the defaults
/// of the structs above. Throws ConfigError naming the file, line and key (or the
/// override) for the first problem found.
FswConfig LoadConfig(const std::string& path, const std::vector<std::string>& overrides = {});

/// Parses configuration text (for tests and tools). `name` is used in messages in place
/// of a file name. Throws ConfigError like LoadConfig.
FswConfig ParseConfig(const std::string& yaml_text, const std::string& name,
                      const std::vector<std::string>& overrides = {});

/// Reads the configuration from `root`, a YAML mapping whose one key `section` holds it
/// (a scenario's `fsw:` section merged into a base configuration), or that is the
/// configuration itself when `section` is empty, with every check of LoadConfig.
/// Messages name each key by its path in `root` ("fsw.estimator.R_cam_var")
/// and say where its value came from by `origins`: the longest key path in it that is
/// the key or one of its parents maps to the origin text (YamlReader's overrides), and a
/// key no entry covers is located at `name` and its node's line. Throws ConfigError.
FswConfig ReadConfigSection(const YAML::Node& root, const std::string& section, const std::string& name,
                            const std::map<std::string, std::string>& origins);

/// Writes the effective configuration, every value, as YAML that ParseConfig reads back
/// to the same values.
std::string DumpConfig(const FswConfig& config);

}  // namespace hexsim::fsw

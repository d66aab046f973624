// The flight's state machine and failsafes: wait for the estimator and the board's
// arming, spool up until the liftoff (thrust ramp; the accelerometers or the camera
// tell the liftoff), fly the configured trajectory, land until the floor takes the
// weight (touchdown), idle; camera loss -> hold position on dead reckoning (the plan's
// clock paused), then descend and land, or, when the fixes are fused again for
// failsafe.camera_regained_s, what failsafe.on_camera_regained says: rejoin the plan
// where it was paused (its clock restarted smoothly), land, or hold until
// failsafe.hold_max_s; a camera inconsistent with the estimate (a streak of gated
// fixes) -> hold on dead reckoning, then land; estimator loss -> level blind descent; battery low -> descend and
// land; any of them, or no liftoff, before the liftoff -> idle on the floor; a tumble
// (tilt beyond the limit in the air) -> motors off. Each IMU frame it picks the
// reference and evaluates the flatness + LQR law (fsw/control); it reads no clock and
// does no I/O.
#pragma once

#include <cmath>
#include <deque>
#include <memory>
#include <utility>
#include <string>

#include "fsw/config.h"
#include "fsw/control/controller.h"
#include "fsw/control/trajectories.h"
#include "fsw/estimation/estimator.h"

namespace hexsim::fsw {

/// Flight modes as written to control.csv.
enum class FlightMode { kWait, kTakeoff, kHover, kTrack, kLand, kIdle, kFailsafe };

/// Returns the control.csv name of `mode`: wait, takeoff, hover, track, land, idle, failsafe.
const char* ToString(FlightMode mode);

/// What to send for one IMU frame.
struct FlightStep {
  FlightMode mode = FlightMode::kWait;  ///< the mode after this step
  bool motors_on = false;               ///< false: send Gas 0 and neutral sticks
  AttitudeCommand command;              ///< the SI command when motors_on
  TrajectorySample reference;           ///< the reference tracked (the estimate while waiting)
  std::string event;                    ///< a mode change to log, empty when none
};

/// The flight state machine. Not copyable.
class FlightManager {
 public:
  /// Builds the controller from the config (solves the CARE). Throws
  /// std::invalid_argument naming the field on bad control parameters (the config
  /// loader has checked them, so this indicates a programming error upstream).
  explicit FlightManager(const FswConfig& config);

  /// Advances the state machine at vehicle time `t_s` with the newest estimate, the
  /// board's arming state and the vehicle time of the last camera fix the estimator
  /// fused (negative: none yet), and returns what to command.
  FlightStep Step(double t_s, const EstimatorOutput& estimate, bool armed,
                  double last_camera_fused_t_s);

  /// The current mode.
  FlightMode mode() const { return mode_; }
  /// True while the vehicle rests on the floor with the motors off: waiting, or idle
  /// after a landing (not after motors were stopped in the air by the attitude failure).
  bool resting() const { return phase_ == Phase::kWait || (phase_ == Phase::kIdle && !terminated_); }
  /// True while the vehicle is in the air, after the liftoff (NoteCameraFix or
  /// NoteSpecificForce) and before
  /// the motors go to idle: only then does its motion say what its thrust is, so only
  /// then may the estimator learn the thrust scale (Estimator::HoldOnFloor, ReleaseFloor).
  bool airborne() const {
    return (phase_ == Phase::kFlying && !awaiting_liftoff_) || phase_ == Phase::kHold ||
           phase_ == Phase::kRejoin || phase_ == Phase::kFailsafeLand || phase_ == Phase::kBlind;
  }

  /// Tells the state machine the board's battery voltage at `t_s` [V]; low-passed over
  /// failsafe.low_battery_filter_s, below low_battery_V for low_battery_s in the air, the
  /// next Step() lands. A reading <= 0 or not finite is ignored.
  void NoteBatteryVoltage(double t_s, double voltage_V);

  /// What a camera fix or an IMU sample told the state machine about the liftoff.
  struct LiftoffNote {
    std::string event;          ///< the event to log ("liftoff ..."), empty when none
    double liftoff_t_s = -1.0;  ///< when the vehicle left the floor (liftoff), else -1
  };
  /// Tells the state machine the image time and d of a camera fix [s, m NED]. While
  /// waiting, and during the takeoff those not liftoff_height_m above it, the fixes are
  /// averaged into the floor's height; during the takeoff, liftoff_fixes consecutive
  /// fixes liftoff_height_m above it are the liftoff, dated at the image time of the
  /// last fix before them (the vehicle was still on the floor).
  LiftoffNote NoteCameraFix(double t_img_s, double d_ned_m);
  /// Tells the state machine an IMU sample's time and body-z specific force [s, m/s^2,
  /// FRD: about -g at rest], and the one the motors' thrust alone gives
  /// (-s k_F sum omega^2 / m). While waiting the measured force is averaged; during the
  /// takeoff, liftoff_accel_samples samples whose mean is liftoff_accel_m_s2 beyond that
  /// average are the liftoff, dated at the sample before them; during a landing,
  /// touchdown_accel_samples samples whose mean is touchdown_accel_m_s2 beyond the
  /// thrust's are the touchdown: the next Step() sets the motors to idle. That detector
  /// is armed touchdown_arm_height_m above the floor by the estimate, and asks for
  /// touchdown_accel_stale_m_s2 with the camera stale (dead reckoning moves the learned
  /// thrust scale it relies on). In a
  /// slow descent (a landing's time out with no touchdown seen) the measured force
  /// alone drives the thrust and tells the floor (failsafe.slow_descent_*).
  LiftoffNote NoteSpecificForce(double t_s, double f_z_body_m_s2, double f_z_thrust_m_s2);

 private:
  // kHold: a failsafe hold; kRejoin: the way back from it onto the paused plan.
  enum class Phase { kWait, kFlying, kHold, kRejoin, kFailsafeLand, kBlind, kIdle };

  FlightStep Fly(double t_s, const EstimatorOutput& estimate, const TrajectorySample& reference,
                 FlightMode mode);
  bool Landed(double t_s, const EstimatorOutput& estimate, bool past_touchdown);
  // The landing's time is out with no touchdown seen: descend level at
  // failsafe.slow_descent_thrust_fraction of the weight until the floor's push
  // ("WHY, slow descent until the floor carries the vehicle").
  void StartSlowDescent(double t_s, const EstimatorOutput& estimate, const std::string& why,
                        FlightStep* step);
  // Sets the slow descent going from slow_descent_thrust_fraction of the weight (the
  // slow descent of a landing, and the blind descent with the estimator lost).
  void StartBlindDescent(double t_s, const EstimatorOutput& estimate);
  // One step of the slow descent: level (attitude 0 to the board), the thrust integrated
  // on the measured specific force's error; sets touchdown_ when the floor carries it.
  FlightStep SlowDescentStep(double t_s);
  // A failsafe landing from `start` ("WHY, failsafe landing"; true), or motors to idle
  // when it is already at the floor ("WHY at the floor, motors to idle"; false).
  bool LandFrom(const TrajectoryStart& start, double t_s, const std::string& why, FlightStep* step);
  // A streak of failsafe.camera_inconsistent_fixes gated fixes, and its words for events.log.
  bool CameraInconsistent(const EstimatorOutput& estimate) const;
  std::string InconsistentWhy(const EstimatorOutput& estimate) const;
  // A failsafe hold at the estimate; from the plan (kFlying) it pauses the plan's clock.
  void EnterHold(double t_s, const EstimatorOutput& estimate, const std::string& why, FlightStep* step);
  // In a hold: follows the run of fused fixes, and returns what ends the hold, if anything.
  void StepHold(double t_s, const EstimatorOutput& estimate, double camera_age_s,
                double last_camera_fused_t_s, FlightStep* step);
  void Enter(Phase phase, FlightMode mode, double t_s, const std::string& why, FlightStep* step);

  FswConfig config_;
  FlatnessLqrController controller_;
  ControllerState controller_state_;
  Phase phase_ = Phase::kWait;
  FlightMode mode_ = FlightMode::kWait;
  double armed_since_s_ = -1.0;
  double phase_t0_s_ = 0.0;       // start of the flight sequence / hold / failsafe landing
  double last_step_t_s_ = -1.0;
  double landed_since_s_ = -1.0;
  double touchdown_d_m_ = 0.0;    // d of the takeoff point
  double tilted_since_s_ = -1.0;  // start of the current over-tilt in the air, -1: none
  bool terminated_ = false;       // motors stopped in the air (attitude failure)
  bool awaiting_liftoff_ = false; // taking off, not yet seen above the floor
  double spool_start_s_ = 0.0;     // start of the takeoff's thrust ramp
  double last_estimate_d_m_ = -INFINITY;  // the estimate's d at the last Step()
  double battery_low_since_s_ = -1.0;  // start of the current low-voltage reading, -1: none
  double battery_V_ = 0.0;              // the low-passed reading, 0 before any
  double battery_t_s_ = 0.0;            // its time
  double rest_fix_d_sum_m_ = 0.0;  // sum and count of the fixes' d at the floor
  int rest_fixes_ = 0;
  int fixes_above_floor_ = 0;      // consecutive fixes above the floor during the takeoff
  double last_floor_fix_t_s_ = -1.0;  // image time of the last fix at the floor
  double rest_f_z_sum_m_s2_ = 0.0;    // sum and count of the body-z specific force while waiting
  int rest_f_z_samples_ = 0;
  std::deque<std::pair<double, double>> recent_f_z_;  // (t, f_z) of the latest samples
  double last_floor_imu_t_s_ = -1.0;  // time of the sample before the window
  std::deque<double> recent_floor_push_m_s2_;  // measured minus thrust specific force, landing
  std::string touchdown_;             // the touchdown seen by NoteSpecificForce, "" before
  std::unique_ptr<SequenceTrajectory> flight_;   // the configured trajectory
  std::unique_ptr<Trajectory> hold_;             // failsafe hold
  std::unique_ptr<LandingTrajectory> landing_;   // failsafe landing
  std::unique_ptr<RejoinTrajectory> rejoin_;     // from the hold point back onto the plan
  double plan_pause_s_ = 0.0;      // the plan's time where the current hold paused it
  double prev_fused_t_s_ = -1.0;   // image time of the newest fused fix seen in the hold
  double fix_run_start_s_ = -1.0;  // ... and of the first of its uninterrupted run, -1: none
  bool regained_noted_ = false;    // the camera's return in this hold was acted on
  bool inconsistent_ = false;      // this hold is for a camera inconsistent with the estimate
  int resumes_ = 0;                // rejoins in this flight
  bool landing_rebased_ = false;   // the failsafe landing started again where the vehicle is
  bool slow_descent_ = false;      // kFailsafeLand is a slow descent (its time ran out)
  TrajectorySample slow_hold_;     // the slow descent's horizontal point and heading
  double slow_thrust_N_ = 0.0;     // its thrust command
  double slow_last_t_s_ = 0.0;     // the time of its last step
  std::deque<double> recent_lift_m_s2_;  // measured upward body specific force (-f_z), slow descent
  bool camera_fresh_ = false;      // a fix fused within camera_lost_hold_s at the last Step()
};

}  // namespace hexsim::fsw

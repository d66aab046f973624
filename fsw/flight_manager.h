// The flight's state machine and failsafes: wait for the estimator and the board's
// arming, take off, fly the configured trajectory, land, idle; camera loss -> hold
// position on dead reckoning, then descend and land; estimator loss -> level blind
// descent; a tumble (tilt beyond the limit in the air) -> motors off. Each IMU
// frame it picks the reference and evaluates the flatness + LQR law
// (fsw/control); it reads no clock and does no I/O.
#pragma once

#include <memory>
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

 private:
  enum class Phase { kWait, kFlying, kHold, kFailsafeLand, kBlind, kIdle };

  FlightStep Fly(double t_s, const EstimatorOutput& estimate, const TrajectorySample& reference,
                 FlightMode mode);
  bool Landed(double t_s, const EstimatorOutput& estimate, bool past_touchdown);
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
  std::unique_ptr<SequenceTrajectory> flight_;   // the configured trajectory
  std::unique_ptr<Trajectory> hold_;             // failsafe hold
  std::unique_ptr<LandingTrajectory> landing_;   // failsafe landing
};

}  // namespace hexsim::fsw

// Ground-rest anchoring: what hexfsw does with its estimator while the vehicle rests
// on the floor with the motors off (waiting for takeoff, or idle after a landing).
//
// The process model knows no ground contact: with thrust below the weight it predicts a
// fall at nearly g, and between two camera fixes the estimate would sink through the
// floor. While the vehicle rests, therefore:
//   1. the estimate the flight state machine sees at a frame is held: the filter's
//      position (where it rests) and zero velocity, with the predicted attitude;
//   2. after each IMU step the filter restarts at that position with zero velocity,
//      keeping the attitude, biases and covariance it propagated, and that position's d
//      becomes the floor it cannot sink through (Estimator::SetFloor) once the motors
//      spin up;
//   3. each camera fix re-anchors: before the fix is fused the filter starts afresh
//      (same parameters, the floor kept) from the latest IMU samples, so that the fix
//      initialises it with attitude and gyro bias from the samples at rest.
// Each restart discards the filter's history; the fixes still in flight when the vehicle
// stops resting (imaged before the last restart) are fused at the restart, as the
// Estimator does for a vehicle held on the floor (estimator.h, fresh starts).
// Whether the vehicle rests at a frame is the flight state machine's word before its
// step at that frame (FlightManager::resting()), and holds for the whole frame.
//
// A pure policy, written as the controller is: the constant parameters live in the
// GroundAnchor, the changing state is the caller's GroundAnchorState, and the caller
// applies the decisions to its Estimator. No clock, no I/O.
#pragma once

#include <cstdint>
#include <deque>
#include <limits>
#include <optional>

#include <Eigen/Core>

#include "fsw/estimation/estimator.h"

namespace hexsim::fsw {

/// Everything the anchoring is configured with.
struct GroundAnchorParams {
  /// IMU samples kept to start a re-anchored filter from (>= 1); hexfsw uses the
  /// estimator's init_average_samples, the samples its initialisation averages.
  int imu_window_samples = 20;
};

/// Throws std::invalid_argument naming the field when a parameter is invalid.
void Validate(const GroundAnchorParams& params);

/// The anchoring's changing state, owned by the caller; default-constructed at start.
struct GroundAnchorState {
  bool resting = false;             ///< the vehicle rests on the floor at the current frame
  std::deque<ImuSample> recent_imu;  ///< the latest IMU samples, oldest first
  /// NED d [m] where the vehicle last rested: the floor the filter cannot sink
  /// through; +infinity before it has rested with an initialised filter.
  double floor_d_m = std::numeric_limits<double>::infinity();
  uint64_t anchors = 0;             ///< camera re-anchorings so far
};

/// The filter around the IMU step of one frame, as AfterImu looks at it.
struct ImuStepFilter {
  bool initialized_before = false;                           ///< initialised before the step
  Eigen::Vector3d p_before_ned_m = Eigen::Vector3d::Zero();  ///< position before it (meaningful when initialised)
  bool initialized_after = false;                            ///< initialised after the step
  StateVec x_after = StateVec::Zero();                       ///< state after it (meaningful when initialised)
};

/// Runs `estimator`'s IMU step with `sample` and returns the filter around it, for
/// GroundAnchor::AfterImu. Precondition: `estimator` not null.
ImuStepFilter AddImuObserved(Estimator* estimator, const ImuSample& sample);

/// A restart of the filter where the vehicle rests (rule 2 of the file comment).
struct RestRestart {
  StateVec x = StateVec::Zero();  ///< the state to restart from, at the sample's time
  double floor_d_m = 0.0;         ///< the floor to set: the resting position's d [m]
};

/// The ground-rest anchoring policy.
class GroundAnchor {
 public:
  /// Validates `params`; throws std::invalid_argument naming the field.
  explicit GroundAnchor(const GroundAnchorParams& params);

  /// Starts a frame: records `resting` (the flight state machine's word before its step)
  /// in `state` for the whole frame and returns the estimate to fly with: `predicted`,
  /// and when resting with `predicted` initialised, with the position of `x_posterior`
  /// (the filter's newest posterior: where it rests) and zero velocity (rule 1).
  /// Precondition: `state` not null.
  EstimatorOutput BeginFrame(bool resting, const EstimatorOutput& predicted,
                             const StateVec& x_posterior, GroundAnchorState* state) const;

  /// After the filter took the frame's IMU sample `sample`: keeps the sample among the
  /// latest imu_window_samples, and, when the frame rests and the filter was initialised
  /// before and after the step, returns the restart of rule 2 (filter.x_after with
  /// filter.p_before_ned_m as position and zero velocity; its d as the floor) and
  /// records that floor in `state`; otherwise nullopt. Precondition: `state` not null.
  std::optional<RestRestart> AfterImu(const ImuSample& sample, const ImuStepFilter& filter,
                                      GroundAnchorState* state) const;

  /// Before a camera fix is fused: when the frame rests and the filter is `initialized`,
  /// returns the re-anchored filter of rule 3 (a new Estimator with `params`, the
  /// floor of `state`, fed the kept IMU samples, so not initialised until the fix) and
  /// counts the anchoring; otherwise nullopt. Throws std::invalid_argument for bad
  /// `params` (as the Estimator constructor). Precondition: `state` not null.
  std::optional<Estimator> ReanchorForFix(const EstimatorParams& params, bool initialized,
                                          GroundAnchorState* state) const;

  /// The validated parameters.
  const GroundAnchorParams& params() const { return params_; }

 private:
  GroundAnchorParams params_;
};

}  // namespace hexsim::fsw

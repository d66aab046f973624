// hexfsw's state estimator (report Section II-C, eq. (11), (13)-(15), (17)-(23)): a
// continuous-discrete EKF driven by the IMU frames (gyros and motor values as the
// input, accelerometers as a measurement) and corrected by delayed camera fixes
// through a time-horizon buffer.
//
// Time rule: every time is vehicle time in seconds. The input of IMU sample k (gyros,
// motors) is held over [t_k, t_k+1) (zero-order hold), so the filter can stop at any
// instant between two samples using only what it has received. At one instant the
// order is: prediction, accelerometer update, then cameras stamped at that instant.
//
// Delayed cameras: a fix stamped t_img (already mapped to the vehicle clock) is
// inserted into the horizon buffer, the filter restarts from the stored posterior of
// the IMU sample at or before t_img, predicts to t_img, fuses, and replays the stored
// inputs, accelerometer updates and all other buffered fixes up to now. The result is
// the posterior an undelayed filter would have had. A fix stamped a little after the
// newest IMU sample waits (pending) and is fused at its own time when the next sample
// arrives. With delay_compensation off a fix is treated as taken on arrival (Fig. 4).
//
// IMU hiccup rule: an interval longer than imu_hiccup_threshold_s is counted and
// predicted in full with the held input, using substeps * ceil(dt / threshold)
// sub-steps; an interval longer than imu_gap_max_s returns the filter to
// uninitialised. Samples with non-increasing or non-finite values are rejected.
//
// Fresh starts: InitializeAt discards the history, so a fix imaged before the start has
// no record to be fused at. When the vehicle was held on the floor (HoldOnFloor) from
// before the fix's image time through the start, it stood where it stood at the image
// time, and the fix is fused at the start (a vehicle at rest is restarted often, and
// every fix in flight when it takes off is older than its last restart); otherwise the
// fix is dropped as kBeforeStart.
//
// Initialisation: after at least one IMU sample, the first init_camera_fixes camera
// fixes give position and heading; velocities start at zero; roll and pitch come from
// the mean of the latest accelerometer samples (vehicle at rest); gyro biases from the
// mean gyro (or the configured value); P = P0.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "fsw/estimation/estimator_params.h"
#include "fsw/estimation/history_buffer.h"
#include "fsw/estimation/measurement_models.h"
#include "fsw/estimation/state_model.h"

namespace hexsim::fsw {

/// One IMU frame converted to SI (hexfsw does the MikroKopter unit conversion).
struct ImuSample {
  double t_s = 0.0;                                       ///< vehicle time of the frame
  Eigen::Vector3d w_body_rad_s = Eigen::Vector3d::Zero();  ///< gyros p q r, body FRD
  RotorVec motors = RotorVec::Zero();                     ///< motor setpoints 1..6 [units]
  Eigen::Vector3d f_body_m_s2 = Eigen::Vector3d::Zero();  ///< specific force, body FRD
};

/// One camera (MoCap pseudo-camera) fix, eq. (23).
struct CameraFix {
  double t_img_s = 0.0;                               ///< image time, vehicle clock
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();  ///< measured n e d
  double psi_rad = 0.0;                               ///< measured heading
};

/// What AddImu did with a sample.
enum class ImuStatus {
  kProcessed,        ///< predicted to it and applied the accelerometer update
  kBuffered,         ///< not initialised yet: kept for the initial attitude and bias
  kGapReset,         ///< interval above imu_gap_max_s: filter reset, sample buffered
  kNonMonotonic,     ///< rejected: time not after the previous sample
  kInvalid,          ///< rejected: a non-finite value
  kNumericReset,     ///< processed, but the result was non-finite: filter reset
};

/// What AddCamera did with a fix.
enum class CameraStatus {
  kFused,         ///< fused (at its image time, or on arrival without compensation)
  kGated,         ///< rejected by the chi-square gate
  kPending,       ///< stamped after the newest IMU sample: fused when the IMU passes it
  kStale,         ///< older than the horizon (max_delay_s or the buffer): dropped
  kBeforeStart,   ///< inside max_delay_s but imaged before the filter's latest start,
                  ///< while the vehicle was not held on the floor: dropped (the camera
                  ///< delivered it in time; the filter cannot go back before its start)
  kDuplicate,     ///< a fix with the same image time is already held
  kFuture,        ///< stamped more than camera_future_tolerance_s after now
  kBufferFull,    ///< max_cameras_in_horizon reached
  kInvalid,       ///< a non-finite value
  kUsedForInit,   ///< consumed by the start-up initialisation
  kNoImuYet,      ///< no IMU sample yet, so no attitude to initialise with: ignored
  kSingular,      ///< singular innovation covariance, or a non-finite result that
                  ///< reset the filter: not fused
};

/// Short lower-case name of a camera status, as written to camera.csv.
const char* ToString(CameraStatus status);

/// True when a fix with `status` shows the camera working and in time: fused, used for
/// the initialisation, or imaged before the filter's latest start (kBeforeStart: the
/// filter, not the camera, could not use it). A gated, stale, future or invalid fix, or
/// one still pending, does not count.
bool CameraInTime(CameraStatus status);

/// Event counters, monotonic over the estimator's life.
struct EstimatorCounters {
  uint64_t imu_samples = 0;          ///< IMU samples received
  uint64_t imu_invalid = 0;          ///< rejected: non-finite
  uint64_t imu_non_monotonic = 0;    ///< rejected: time not increasing
  uint64_t imu_hiccups = 0;          ///< intervals above imu_hiccup_threshold_s
  uint64_t imu_gap_resets = 0;       ///< intervals above imu_gap_max_s (filter reset)
  uint64_t history_overwrites = 0;   ///< IMU records lost to a full ring before the horizon
  uint64_t acc_fused = 0;            ///< accelerometer updates applied
  uint64_t acc_gated = 0;            ///< accelerometer updates gated
  uint64_t acc_singular = 0;         ///< accelerometer updates numerically singular
  uint64_t camera_received = 0;      ///< camera fixes received
  uint64_t camera_fused = 0;         ///< fused at their first evaluation
  uint64_t camera_gated = 0;         ///< gated at their first evaluation
  uint64_t camera_singular = 0;      ///< singular at their first evaluation
  uint64_t camera_pending = 0;       ///< arrived before the IMU reached their time
  uint64_t camera_stale = 0;         ///< dropped: older than the horizon
  uint64_t camera_before_start = 0;  ///< dropped: imaged before the filter's start
  uint64_t camera_at_start = 0;      ///< imaged before the start on the floor: fused at it
  uint64_t camera_duplicate = 0;     ///< dropped: same image time already held
  uint64_t camera_future = 0;        ///< dropped: too far in the future
  uint64_t camera_buffer_full = 0;   ///< dropped: camera buffer full
  uint64_t camera_invalid = 0;       ///< dropped: non-finite
  uint64_t camera_init = 0;          ///< consumed by initialisation
  uint64_t camera_no_imu = 0;        ///< ignored: no IMU sample yet
  uint64_t replays = 0;              ///< rewinds for a camera stamped before now
  uint64_t numeric_resets = 0;       ///< non-finite state or covariance: filter reset
};

/// The estimate at the newest IMU instant.
struct EstimatorOutput {
  bool initialized = false;                    ///< false: x and P are meaningless
  double t_s = 0.0;                            ///< time of the newest IMU sample
  StateVec x = StateVec::Zero();               ///< state, order of StateIndex
  StateVec P_diag = StateVec::Zero();          ///< covariance diagonal, same order
  Eigen::Vector3d w_body_rad_s = Eigen::Vector3d::Zero();  ///< newest gyros minus bias
  /// Newest accelerometer innovation z - h [m/s^2] (z entry 0 for the rotor-drag model).
  Eigen::Vector3d innov_acc_m_s2 = Eigen::Vector3d::Zero();
  /// Innovation of the newest camera fix at its first evaluation (n e d [m], psi [rad]).
  Eigen::Vector4d innov_cam = Eigen::Vector4d::Zero();
  /// t_s minus the image time of the newest fused camera fix; -1 before any.
  double cam_age_s = -1.0;
  /// Camera fixes gated in a row at their first evaluation since the last fused one:
  /// a camera inconsistent with the estimate (never a reason to open the gate; the
  /// flight manager's failsafe.camera_inconsistent_fixes decides).
  int cam_gated_streak = 0;
  EstimatorCounters counters;                  ///< event counters
};

/// The EKF with its delayed-update buffer. Not thread-safe; allocates only in the
/// constructor (a copy may allocate once more while it refills its buffers).
class Estimator {
 public:
  /// Validates `params` (throws hexsim::InputError naming the field, see
  /// ValidateEstimatorParams) and sizes the buffer: ceil(max_delay_s / imu_period_min_s)
  /// + 2 IMU records and max_cameras_in_horizon camera records.
  explicit Estimator(const EstimatorParams& params);

  /// Feeds one IMU frame: predicts from the previous one with its held input, applies
  /// the accelerometer update and any pending camera fix passed on the way. Never
  /// throws; bad samples are rejected and counted.
  ImuStatus AddImu(const ImuSample& sample);

  /// The estimate AddImu(sample) is about to give, without the work that can follow
  /// a command (an output predictor, as PX4's EKF2 keeps one): the newest posterior's
  /// state predicted to the sample's time with the held input, the mean only (no
  /// covariance step, no accelerometer update, no pending camera fix), kept above the
  /// floor, with the sample's gyros. P_diag and the innovations are the posterior's.
  /// When AddImu would not predict (not initialised, a sample it rejects) this is
  /// Output(); for a gap that loses the filter or a prediction that is not finite
  /// (AddImu then resets the filter), not initialised. Changes nothing.
  EstimatorOutput PredictOutput(const ImuSample& sample) const;

  /// Feeds one camera fix (see the file comment for delay handling). Never throws; bad
  /// or unusable fixes are rejected and counted.
  CameraStatus AddCamera(const CameraFix& fix);

  /// Starts the filter at `x`, `P` at the time of `sample` (taken as the first IMU
  /// sample, with no update applied), discarding all history. Throws
  /// hexsim::InputError when a value is non-finite.
  void InitializeAt(const ImuSample& sample, const StateVec& x, const StateCov& P);

  /// Sets the floor the vehicle cannot sink through (the NED d of its reference point
  /// when it rests on the gear): after each IMU step the estimate is kept at d <= this,
  /// with no downward NED velocity while at it. The process model knows no ground
  /// contact, so without it a vehicle still on the floor while its thrust builds up (or
  /// after a touchdown) is predicted to fall through. +infinity (the default) turns the
  /// constraint off; it survives resets. Aborts on NaN (checked in every build).
  void SetFloor(double floor_d_m);

  /// Holds the vehicle on the floor from now on: after each IMU step its NED vertical
  /// velocity is zero (the floor carries what the rotors do not, so the thrust model of
  /// eq. (11) does not hold), and the thrust scale is a known constant (its covariance
  /// row and column are kept zero, so no measurement moves it). For a vehicle standing
  /// on the floor, also while its thrust builds up for the takeoff. No effect when
  /// already holding.
  void HoldOnFloor();
  /// Ends the hold: the vehicle left the floor at `t_liftoff_s`. The filter replays
  /// from the record at or before that time (the oldest when it is older) without the
  /// hold, the thrust scale's variance restarting at P0, so every camera fix since then
  /// is fused with the thrust model. No effect when not holding.
  void ReleaseFloor(double t_liftoff_s);

  /// True once initialised (and not reset since).
  bool initialized() const { return initialized_; }
  /// Time of the newest IMU sample [s]; meaningful when initialized().
  double time_s() const { return t_now_s_; }
  /// State at time_s(); meaningful when initialized().
  const StateVec& state() const { return x_; }
  /// Full covariance at time_s(); meaningful when initialized().
  const StateCov& covariance() const { return P_; }
  /// Event counters.
  const EstimatorCounters& counters() const { return counters_; }
  /// The validated parameters.
  const EstimatorParams& params() const { return params_; }
  /// IMU records the horizon buffer holds at most.
  std::size_t history_capacity() const { return history_.capacity(); }
  /// IMU records currently held.
  std::size_t history_size() const { return history_.size(); }
  /// Everything at the newest IMU instant.
  EstimatorOutput Output() const;

 private:
  void ResetToUninitialized();
  void BufferForInit(const ImuSample& sample);
  void InitializeFromFixes();
  // P null: the mean only.
  void PredictSpan(double dt_s, const InputVec& u, StateVec* x, StateCov* P,
                   RotorVec* omega) const;
  // The constraints on `x` at time `t_s`: the ground contact of SetFloor, the floor
  // hold's zero vertical velocity and the thrust-scale bounds.
  void Constrain(double t_s, StateVec* x) const;
  // True when a hold begun by HoldOnFloor has no end yet.
  bool HoldingOnFloor() const {
    return hold_until_s_ == std::numeric_limits<double>::infinity() &&
           hold_from_s_ != std::numeric_limits<double>::infinity();
  }
  // True when the floor hold applies at `t_s`.
  bool HeldAt(double t_s) const { return t_s >= hold_from_s_ && t_s < hold_until_s_; }
  UpdateResult FuseCamera(CameraRecord* cam, StateVec* x, StateCov* P,
                          Eigen::Vector4d* innovation) const;
  void ReplayFrom(std::size_t k, bool count_newest_imu);
  void NoteFirstCameraResult(CameraRecord* cam, const Eigen::Vector4d& innovation);

  EstimatorParams params_;
  StateModel model_;
  HistoryBuffer history_;

  bool initialized_ = false;
  double t_now_s_ = 0.0;
  double floor_d_m_ = std::numeric_limits<double>::infinity();  // see SetFloor
  // The floor hold (HoldOnFloor) applies in [hold_from_s_, hold_until_s_).
  double hold_from_s_ = std::numeric_limits<double>::infinity();
  double hold_until_s_ = std::numeric_limits<double>::infinity();
  StateVec x_ = StateVec::Zero();
  StateCov P_ = StateCov::Zero();
  Eigen::Vector3d innov_acc_ = Eigen::Vector3d::Zero();
  Eigen::Vector4d innov_cam_ = Eigen::Vector4d::Zero();
  double t_start_s_ = 0.0;  // time of the latest InitializeAt (the first record's)
  double last_fused_t_img_s_ = 0.0;
  bool any_camera_fused_ = false;
  int consecutive_cam_gated_ = 0;
  uint64_t next_arrival_ = 0;
  EstimatorCounters counters_;

  // Start-up: latest IMU samples and camera fixes collected before initialisation.
  std::vector<ImuSample> init_imu_;  // ring of init_average_samples
  std::size_t init_imu_next_ = 0;
  std::vector<CameraFix> init_fixes_;
  bool have_last_imu_ = false;
  ImuSample last_imu_;
};

}  // namespace hexsim::fsw

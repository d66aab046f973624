// The delayed-update buffer (report Section II-C3, STYLE.md item 5): a fixed-capacity
// ring of IMU records (input, accelerometer sample, motor-lag state, posterior state
// and covariance at each IMU instant) and the camera measurements inside the time
// horizon, kept sorted by image time so that they can be re-fused on replay.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "fsw/estimation/measurement_models.h"
#include "fsw/estimation/state_model.h"

namespace hexsim::fsw {

/// Everything needed to restart the filter at one IMU instant and replay from it.
struct ImuRecord {
  double t_s = 0.0;                 ///< vehicle time of the IMU sample
  InputVec u = InputVec::Zero();    ///< gyros and motors, held over [t_s, next t_s)
  Eigen::Vector3d f_body_m_s2 = Eigen::Vector3d::Zero();  ///< accelerometers, body FRD
  RotorVec omega_lag = RotorVec::Zero();  ///< eq. (15) motor-lag state at t_s
  StateVec x = StateVec::Zero();    ///< posterior after the IMU update at t_s, before
                                    ///< any camera stamped t_s
  StateCov P = StateCov::Zero();    ///< covariance matching x
};

/// One camera measurement kept for (re)fusion.
struct CameraRecord {
  double t_img_s = 0.0;                        ///< time it is fused at, vehicle clock
  double stamp_s = 0.0;                        ///< image time as received
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();  ///< measured position
  double psi_rad = 0.0;                        ///< measured heading
  uint64_t arrival = 0;                        ///< arrival order, breaks ties in t_img_s
  UpdateResult result = UpdateResult::kGated;  ///< outcome of its latest fusion
  bool evaluated = false;                      ///< fused at least once (not pending)
};

/// Fixed-capacity history; no allocation after construction (a copy re-reserves its
/// camera storage once, at its first camera).
class HistoryBuffer {
 public:
  /// Allocates room for `imu_capacity` >= 2 IMU records and `camera_capacity` >= 1
  /// camera records; aborts on smaller values (programmer error).
  HistoryBuffer(std::size_t imu_capacity, std::size_t camera_capacity);

  /// Removes every record.
  void Clear();

  /// Number of IMU records held.
  std::size_t size() const { return count_; }
  /// Maximum number of IMU records.
  std::size_t capacity() const { return imu_.size(); }
  /// IMU record `i`, 0 = oldest; precondition (checked, aborts): i < size().
  ImuRecord& at(std::size_t i);
  /// Const IMU record `i`, 0 = oldest; precondition (checked, aborts): i < size().
  const ImuRecord& at(std::size_t i) const;
  /// Newest IMU record; precondition: size() > 0.
  ImuRecord& back() { return at(count_ - 1); }
  /// Const newest IMU record; precondition: size() > 0.
  const ImuRecord& back() const { return at(count_ - 1); }

  /// Appends a record after the newest (its t_s must be larger: checked, aborts); when
  /// full the oldest is
  /// overwritten and true is returned, else false.
  bool PushBack(const ImuRecord& record);

  /// Index of the newest IMU record with t_s <= `t_s`, or -1 when all are later.
  long FindAtOrBefore(double t_s) const;

  /// Drops the oldest IMU records while the second oldest is at or before `t_s`, so
  /// that at(0) is the newest record at or before `t_s`; then drops cameras stamped
  /// before at(0).t_s, which can never be replayed.
  void PruneBefore(double t_s);

  /// Camera records, sorted by (t_img_s, arrival).
  const std::vector<CameraRecord>& cameras() const { return cameras_; }
  /// Mutable camera record `i`; precondition: i < cameras().size().
  CameraRecord& camera(std::size_t i) { return cameras_[i]; }
  /// True when no more cameras fit.
  bool cameras_full() const { return cameras_.size() >= camera_capacity_; }
  /// True when a camera with exactly this received image time (stamp_s) is held.
  bool HasCameraStamped(double stamp_s) const;
  /// Inserts `record` in (t_img_s, arrival) order and returns its index;
  /// precondition (checked, aborts): !cameras_full().
  std::size_t InsertCamera(const CameraRecord& record);
  /// Index of the first camera with t_img_s >= `t_s` (cameras().size() when none).
  std::size_t FirstCameraAtOrAfter(double t_s) const;

 private:
  std::vector<ImuRecord> imu_;  // ring storage
  std::size_t head_ = 0;        // index of the oldest record in imu_
  std::size_t count_ = 0;
  std::vector<CameraRecord> cameras_;
  std::size_t camera_capacity_;  // fixed limit (a copied vector loses its reserve)
};

}  // namespace hexsim::fsw

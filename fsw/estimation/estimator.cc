#include "fsw/estimation/estimator.h"

#include <algorithm>
#include <cmath>

#include "bridge/wire/check.h"

namespace hexsim::fsw {
namespace {

// IMU records needed to reach max_delay_s back at the fastest IMU rate, plus the
// record at or before the horizon and the newest one.
std::size_t HistoryCapacity(const EstimatorParams& p) {
  return static_cast<std::size_t>(std::ceil(p.max_delay_s / p.imu_period_min_s)) + 2;
}

// The thrust scale as a known constant: its covariance row and column zero.
void FixThrustScale(StateCov* P) {
  P->row(kThrustScale).setZero();
  P->col(kThrustScale).setZero();
}

const EstimatorParams& Validated(const EstimatorParams& p) {
  ValidateEstimatorParams(p);
  return p;
}

bool Finite(const ImuSample& s) {
  return std::isfinite(s.t_s) && s.w_body_rad_s.allFinite() && s.motors.allFinite() &&
         s.f_body_m_s2.allFinite();
}

bool Finite(const CameraFix& c) {
  return std::isfinite(c.t_img_s) && c.p_ned_m.allFinite() && std::isfinite(c.psi_rad);
}

CameraStatus ToCameraStatus(UpdateResult r) {
  switch (r) {
    case UpdateResult::kFused:
      return CameraStatus::kFused;
    case UpdateResult::kGated:
      return CameraStatus::kGated;
    case UpdateResult::kSingular:
      return CameraStatus::kSingular;
  }
  return CameraStatus::kSingular;
}

}  // namespace

const char* ToString(CameraStatus status) {
  switch (status) {
    case CameraStatus::kFused: return "fused";
    case CameraStatus::kGated: return "gated";
    case CameraStatus::kPending: return "pending";
    case CameraStatus::kStale: return "stale";
    case CameraStatus::kBeforeStart: return "before_start";
    case CameraStatus::kDuplicate: return "duplicate";
    case CameraStatus::kFuture: return "future";
    case CameraStatus::kBufferFull: return "buffer_full";
    case CameraStatus::kInvalid: return "invalid";
    case CameraStatus::kUsedForInit: return "init";
    case CameraStatus::kNoImuYet: return "no_imu";
    case CameraStatus::kSingular: return "singular";
  }
  return "unknown";
}

bool CameraInTime(CameraStatus status) {
  return status == CameraStatus::kFused || status == CameraStatus::kUsedForInit ||
         status == CameraStatus::kBeforeStart;
}

Estimator::Estimator(const EstimatorParams& params)
    : params_(Validated(params)),
      model_(params_),
      history_(HistoryCapacity(params_),
               static_cast<std::size_t>(params_.max_cameras_in_horizon)) {
  init_imu_.reserve(static_cast<std::size_t>(params_.init_average_samples));
  init_fixes_.reserve(static_cast<std::size_t>(params_.init_camera_fixes));
}

ImuStatus Estimator::AddImu(const ImuSample& sample) {
  ++counters_.imu_samples;
  // Reject what cannot be a new sample.
  if (!Finite(sample)) {
    ++counters_.imu_invalid;
    return ImuStatus::kInvalid;
  }
  if (have_last_imu_ && !(sample.t_s > last_imu_.t_s)) {
    ++counters_.imu_non_monotonic;
    return ImuStatus::kNonMonotonic;
  }
  if (!initialized_) {
    BufferForInit(sample);
    return ImuStatus::kBuffered;
  }

  // Hiccups are predicted through; a gap beyond imu_gap_max_s loses the filter.
  const double dt_s = sample.t_s - t_now_s_;
  if (dt_s > params_.imu_gap_max_s) {
    ++counters_.imu_gap_resets;
    ResetToUninitialized();
    BufferForInit(sample);
    return ImuStatus::kGapReset;
  }
  if (dt_s > params_.imu_hiccup_threshold_s) ++counters_.imu_hiccups;

  // Append the sample and run the newest interval through the common replay path.
  ImuRecord record;
  record.t_s = sample.t_s;
  record.u << sample.w_body_rad_s, sample.motors;
  record.f_body_m_s2 = sample.f_body_m_s2;
  if (history_.PushBack(record)) ++counters_.history_overwrites;
  last_imu_ = sample;
  ReplayFrom(history_.size() - 2, /*count_newest_imu=*/true);
  if (!initialized_) return ImuStatus::kNumericReset;
  history_.PruneBefore(t_now_s_ - params_.max_delay_s);
  return ImuStatus::kProcessed;
}

CameraStatus Estimator::AddCamera(const CameraFix& fix) {
  ++counters_.camera_received;
  if (!Finite(fix)) {
    ++counters_.camera_invalid;
    return CameraStatus::kInvalid;
  }

  // Start-up: collect fixes until there are enough to initialise.
  if (!initialized_) {
    if (!have_last_imu_) {
      ++counters_.camera_no_imu;
      return CameraStatus::kNoImuYet;
    }
    ++counters_.camera_init;
    init_fixes_.push_back(fix);
    if (init_fixes_.size() >= static_cast<std::size_t>(params_.init_camera_fixes)) {
      InitializeFromFixes();
    }
    return CameraStatus::kUsedForInit;
  }

  // The time it is fused at: its image time, or now when compensation is off (Fig. 4).
  CameraRecord record;
  record.stamp_s = fix.t_img_s;
  record.t_img_s = params_.delay_compensation ? fix.t_img_s : t_now_s_;
  record.p_ned_m = fix.p_ned_m;
  record.psi_rad = fix.psi_rad;

  // Horizon, duplicate and capacity checks.
  if (record.t_img_s > t_now_s_ + params_.camera_future_tolerance_s) {
    ++counters_.camera_future;
    return CameraStatus::kFuture;
  }
  const double t_oldest_s = history_.at(0).t_s;
  if (t_now_s_ - record.t_img_s > params_.max_delay_s ||
      (record.t_img_s < t_oldest_s && t_oldest_s > t_start_s_)) {
    ++counters_.camera_stale;
    return CameraStatus::kStale;
  }
  // Imaged before the filter's start (the oldest record is the start's): fused at the
  // start when the vehicle was held on the floor all along, else dropped.
  if (record.t_img_s < t_oldest_s) {
    if (!HeldAt(record.t_img_s) || !HeldAt(t_oldest_s)) {
      ++counters_.camera_before_start;
      return CameraStatus::kBeforeStart;
    }
    ++counters_.camera_at_start;
    record.t_img_s = t_oldest_s;
  }
  if (history_.HasCameraStamped(record.stamp_s)) {
    ++counters_.camera_duplicate;
    return CameraStatus::kDuplicate;
  }
  if (history_.cameras_full()) {
    ++counters_.camera_buffer_full;
    return CameraStatus::kBufferFull;
  }

  record.arrival = next_arrival_++;
  const std::size_t index = history_.InsertCamera(record);

  // Stamped after the newest IMU sample: fused when the IMU stream gets there.
  if (record.t_img_s > t_now_s_) {
    ++counters_.camera_pending;
    return CameraStatus::kPending;
  }

  // Rewind to the IMU record at or before t_img, fuse and replay to now.
  if (record.t_img_s < t_now_s_) ++counters_.replays;
  const long k = history_.FindAtOrBefore(record.t_img_s);
  ReplayFrom(static_cast<std::size_t>(k), /*count_newest_imu=*/false);
  if (!initialized_) return CameraStatus::kSingular;
  return ToCameraStatus(history_.cameras()[index].result);
}

void Estimator::InitializeAt(const ImuSample& sample, const StateVec& x, const StateCov& P) {
  HEXSIM_REQUIRE(Finite(sample) && x.allFinite() && P.allFinite(),
                 "Estimator::InitializeAt: non-finite sample, state or covariance");
  ResetToUninitialized();
  // The first record carries the initial state; no update is applied at its time.
  ImuRecord record;
  record.t_s = sample.t_s;
  record.u << sample.w_body_rad_s, sample.motors;
  record.f_body_m_s2 = sample.f_body_m_s2;
  record.omega_lag = sample.motors;
  record.x = x;
  record.x[kPsi] = WrapPi(x[kPsi]);
  record.P = 0.5 * (P + P.transpose());
  if (HeldAt(sample.t_s)) FixThrustScale(&record.P);
  history_.PushBack(record);

  x_ = record.x;
  P_ = record.P;
  t_now_s_ = sample.t_s;
  t_start_s_ = sample.t_s;
  last_imu_ = sample;
  have_last_imu_ = true;
  initialized_ = true;
}

void Estimator::HoldOnFloor() {
  if (HoldingOnFloor()) return;
  hold_from_s_ = initialized_ ? t_now_s_ : -std::numeric_limits<double>::infinity();
  hold_until_s_ = std::numeric_limits<double>::infinity();
  if (!initialized_) return;
  FixThrustScale(&P_);
  FixThrustScale(&history_.back().P);
}

void Estimator::ReleaseFloor(double t_liftoff_s) {
  if (!HoldingOnFloor()) return;
  if (!initialized_) {
    hold_from_s_ = hold_until_s_ = std::numeric_limits<double>::infinity();
    return;
  }
  const long found = history_.FindAtOrBefore(t_liftoff_s);
  const std::size_t k = found < 0 ? 0 : static_cast<std::size_t>(found);
  ImuRecord& start = history_.at(k);
  hold_until_s_ = start.t_s;
  FixThrustScale(&start.P);
  start.P(kThrustScale, kThrustScale) = params_.P0_diag[kThrustScale];
  ++counters_.replays;
  ReplayFrom(k, /*count_newest_imu=*/false);
}

void Estimator::SetFloor(double floor_d_m) {
  HEXSIM_CHECK(!std::isnan(floor_d_m));
  floor_d_m_ = floor_d_m;
}

EstimatorOutput Estimator::Output() const {
  EstimatorOutput out;
  out.initialized = initialized_;
  out.counters = counters_;
  if (!initialized_) return out;
  out.t_s = t_now_s_;
  out.x = x_;
  out.P_diag = P_.diagonal();
  out.w_body_rad_s = last_imu_.w_body_rad_s - x_.segment<3>(kBx);
  out.innov_acc_m_s2 = innov_acc_;
  out.innov_cam = innov_cam_;
  out.cam_age_s = any_camera_fused_ ? t_now_s_ - last_fused_t_img_s_ : -1.0;
  out.cam_gated_streak = consecutive_cam_gated_;
  return out;
}

void Estimator::ResetToUninitialized() {
  initialized_ = false;
  history_.Clear();
  innov_acc_.setZero();
  innov_cam_.setZero();
  any_camera_fused_ = false;
  consecutive_cam_gated_ = 0;
  init_imu_.clear();
  init_imu_next_ = 0;
  init_fixes_.clear();
}

void Estimator::BufferForInit(const ImuSample& sample) {
  // A ring of the latest init_average_samples samples.
  const std::size_t cap = static_cast<std::size_t>(params_.init_average_samples);
  if (init_imu_.size() < cap) {
    init_imu_.push_back(sample);
  } else {
    init_imu_[init_imu_next_] = sample;
  }
  init_imu_next_ = (init_imu_next_ + 1) % cap;
  last_imu_ = sample;
  have_last_imu_ = true;
}

void Estimator::InitializeFromFixes() {
  // Position: mean of the fixes; heading: their circular mean.
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();
  double sin_sum = 0.0, cos_sum = 0.0;
  for (const CameraFix& f : init_fixes_) {
    p_ned_m += f.p_ned_m;
    sin_sum += std::sin(f.psi_rad);
    cos_sum += std::cos(f.psi_rad);
  }
  p_ned_m /= static_cast<double>(init_fixes_.size());

  // Roll and pitch from the mean specific force of a vehicle at rest,
  // f_body = (g sin theta, -g cos theta sin phi, -g cos theta cos phi).
  Eigen::Vector3d f_mean = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_mean = Eigen::Vector3d::Zero();
  for (const ImuSample& s : init_imu_) {
    f_mean += s.f_body_m_s2;
    w_mean += s.w_body_rad_s;
  }
  f_mean /= static_cast<double>(init_imu_.size());
  w_mean /= static_cast<double>(init_imu_.size());

  StateVec x = ConfiguredVehicleAtRest();
  x.segment<3>(kN) = p_ned_m;
  x[kPhi] = std::atan2(-f_mean[1], -f_mean[2]);
  x[kTheta] = std::atan2(f_mean[0], std::hypot(f_mean[1], f_mean[2]));
  x[kPsi] = std::atan2(sin_sum, cos_sum);
  x.segment<3>(kBx) =
      params_.init_gyro_bias_from_mean ? w_mean : params_.gyro_bias_init_rad_s;
  const StateCov P = params_.P0_diag.asDiagonal();
  InitializeAt(last_imu_, x, P);
}

void Estimator::PredictSpan(double dt_s, const InputVec& u, StateVec* x, StateCov* P,
                            RotorVec* omega) const {
  // Hiccup rule: more sub-steps for a long interval, so none exceeds threshold/substeps.
  const int pieces = std::max(1, static_cast<int>(std::ceil(dt_s / params_.imu_hiccup_threshold_s)));
  model_.Predict(dt_s, params_.substeps * pieces, u, x, P, omega);
}

void Estimator::Constrain(double t_s, StateVec* x_io) const {
  StateVec& x = *x_io;
  x[kThrustScale] = std::clamp(x[kThrustScale], params_.thrust_scale_min, params_.thrust_scale_max);
  // NED down velocity = third row of eq. (14) times (u, v, w).
  const Eigen::Vector3d down_in_body(-std::sin(x[kTheta]), std::sin(x[kPhi]) * std::cos(x[kTheta]),
                                     std::cos(x[kPhi]) * std::cos(x[kTheta]));
  const double v_down_m_s = down_in_body.dot(x.segment<3>(kU));
  // Held on the floor: no vertical motion.
  if (HeldAt(t_s)) x.segment<3>(kU) -= v_down_m_s * down_in_body;
  // Ground contact: the vehicle cannot be below the floor nor move down into it.
  if (!(x[kD] > floor_d_m_)) return;
  x[kD] = floor_d_m_;
  if (v_down_m_s > 0.0 && !HeldAt(t_s)) x.segment<3>(kU) -= v_down_m_s * down_in_body;
}

EstimatorOutput Estimator::PredictOutput(const ImuSample& sample) const {
  EstimatorOutput out = Output();
  if (!initialized_ || !Finite(sample) || (have_last_imu_ && !(sample.t_s > last_imu_.t_s))) return out;
  EstimatorOutput lost;  // what Output() says after a gap or a numeric reset
  lost.counters = counters_;
  const double dt_s = sample.t_s - t_now_s_;
  if (dt_s > params_.imu_gap_max_s) return lost;
  // From the newest record with its held input, as ReplayFrom predicts the interval.
  const ImuRecord& newest = history_.back();
  StateVec x = x_;
  RotorVec omega = newest.omega_lag;
  PredictSpan(dt_s, newest.u, &x, nullptr, &omega);
  if (!x.allFinite()) return lost;
  Constrain(sample.t_s, &x);
  out.t_s = sample.t_s;
  out.x = x;
  out.w_body_rad_s = sample.w_body_rad_s - x.segment<3>(kBx);
  out.cam_age_s = any_camera_fused_ ? sample.t_s - last_fused_t_img_s_ : -1.0;
  return out;
}

UpdateResult Estimator::FuseCamera(CameraRecord* cam, StateVec* x, StateCov* P,
                                   Eigen::Vector4d* innovation) const {
  // Eq. (23).
  const Linearized<4> m = LinearizeCamera(*x, cam->p_ned_m, cam->psi_rad, params_.R_cam_var);
  *innovation = m.innovation;
  return KalmanUpdate(m, params_.cam_gate_chi2, x, P, nullptr);
}

void Estimator::NoteFirstCameraResult(CameraRecord* cam, const Eigen::Vector4d& innovation) {
  cam->evaluated = true;
  innov_cam_ = innovation;
  switch (cam->result) {
    case UpdateResult::kFused:
      ++counters_.camera_fused;
      consecutive_cam_gated_ = 0;
      break;
    case UpdateResult::kGated:
      ++counters_.camera_gated;
      ++consecutive_cam_gated_;
      break;
    case UpdateResult::kSingular:
      ++counters_.camera_singular;
      break;
  }
}

void Estimator::ReplayFrom(std::size_t k, bool count_newest_imu) {
  const std::size_t last = history_.size() - 1;
  const ImuRecord& start = history_.at(k);
  StateVec x = start.x;
  StateCov P = start.P;
  RotorVec omega = start.omega_lag;
  double t = start.t_s;
  std::size_t ci = history_.FirstCameraAtOrAfter(t);
  const std::size_t n_cam = history_.cameras().size();

  for (std::size_t j = k;; ++j) {
    const ImuRecord& rec = history_.at(j);
    const bool newest = (j == last);
    const double t_end = newest ? rec.t_s : history_.at(j + 1).t_s;

    // Cameras stamped in [t_j, t_j+1) (at exactly t_j for the newest record), in order.
    while (ci < n_cam) {
      CameraRecord& cam = history_.camera(ci);
      const bool inside = newest ? cam.t_img_s <= rec.t_s : cam.t_img_s < t_end;
      if (!inside) break;
      if (cam.t_img_s > t) PredictSpan(cam.t_img_s - t, rec.u, &x, &P, &omega);
      t = cam.t_img_s;
      if (HeldAt(t)) FixThrustScale(&P);
      Eigen::Vector4d innovation;
      cam.result = FuseCamera(&cam, &x, &P, &innovation);
      if (!cam.evaluated) NoteFirstCameraResult(&cam, innovation);
      // The camera's age counts from the image time as received (a fix fused at the
      // filter's start keeps its own); without compensation, from the arrival the fix
      // is taken at.
      const double t_image_s = params_.delay_compensation ? cam.stamp_s : cam.t_img_s;
      if (cam.result == UpdateResult::kFused &&
          (!any_camera_fused_ || t_image_s > last_fused_t_img_s_)) {
        last_fused_t_img_s_ = t_image_s;
        any_camera_fused_ = true;
      }
      ++ci;
    }
    if (newest) break;

    // Prediction to the next IMU instant with this record's held input.
    ImuRecord& next = history_.at(j + 1);
    PredictSpan(t_end - t, rec.u, &x, &P, &omega);
    t = t_end;
    // Held: the thrust scale is a known constant before each update (the prediction's
    // process noise on s would otherwise correlate it with the rest and let the update
    // move it).
    if (HeldAt(t)) FixThrustScale(&P);

    // Accelerometer update at t_j+1, eq. (21)-(22) or the traditional model.
    const RotorVec omega_now = model_.RotorSpeeds(omega, next.u.tail<6>());
    UpdateResult result;
    Eigen::Vector3d innovation = Eigen::Vector3d::Zero();
    if (params_.accel_model == AccelModel::kRotorDrag && HeldAt(t_end)) {
      const Linearized<2> m = LinearizeRotorDragAccel(params_, x, omega_now, next.f_body_m_s2);
      innovation.head<2>() = m.innovation;
      result = KalmanUpdate(m, params_.acc_gate_chi2, &x, &P, nullptr);
    } else if (params_.accel_model == AccelModel::kRotorDrag) {
      const Linearized<3> m = LinearizeRotorDragThrustAccel(params_, x, omega_now, next.f_body_m_s2);
      innovation = m.innovation;
      result = KalmanUpdate(m, params_.acc_gate_chi2, &x, &P, nullptr);
    } else {
      const Linearized<3> m = LinearizeGravityAccel(params_, x, next.f_body_m_s2);
      innovation = m.innovation;
      result = KalmanUpdate(m, params_.acc_gate_chi2, &x, &P, nullptr);
    }
    if (j + 1 == last) {
      innov_acc_ = innovation;
      if (count_newest_imu) {
        if (result == UpdateResult::kFused) ++counters_.acc_fused;
        if (result == UpdateResult::kGated) ++counters_.acc_gated;
        if (result == UpdateResult::kSingular) ++counters_.acc_singular;
      }
    }
    Constrain(t_end, &x);
    // Off the floor from here: the thrust scale is learned again, from its P0.
    if (HeldAt(rec.t_s) && !HeldAt(t_end)) {
      FixThrustScale(&P);
      P(kThrustScale, kThrustScale) = params_.P0_diag[kThrustScale];
    }
    next.x = x;
    next.P = P;
    next.omega_lag = omega;
  }

  // The newest posterior is the output; a non-finite one resets the filter.
  x_ = x;
  P_ = P;
  t_now_s_ = history_.back().t_s;
  if (!x_.allFinite() || !P_.allFinite()) {
    ++counters_.numeric_resets;
    ResetToUninitialized();
  }
}

}  // namespace hexsim::fsw

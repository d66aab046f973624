#include "fsw/flight_manager.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "bridge/wire/constants.h"

namespace hexsim::fsw {
namespace {

// Scales the commanded roll and pitch down so that the tilt (small angles: their root
// sum square) is at most `max_tilt_rad`.
void LimitTilt(double max_tilt_rad, AttitudeCommand* command) {
  const double tilt_rad = std::hypot(command->phi_rad, command->theta_rad);
  if (!(tilt_rad > max_tilt_rad)) return;
  const double scale = max_tilt_rad / tilt_rad;
  command->phi_rad *= scale;
  command->theta_rad *= scale;
}

// The reference that holds the estimated position and heading (used while waiting).
TrajectorySample HoldSample(const EstimatorOutput& estimate) {
  TrajectorySample sample;
  sample.p_ned_m = estimate.x.segment<3>(kN);
  sample.psi_rad = estimate.x[kPsi];
  return sample;
}

TrajectoryStart StartAt(const EstimatorOutput& estimate) {
  return TrajectoryStart{estimate.x.segment<3>(kN), WrapPi(estimate.x[kPsi])};
}

// The control.csv mode of a configured segment.
FlightMode ModeOf(const TrajectorySegment& segment) {
  if (std::holds_alternative<TakeoffParams>(segment)) return FlightMode::kTakeoff;
  if (std::holds_alternative<HoverParams>(segment)) return FlightMode::kHover;
  if (std::holds_alternative<LandingParams>(segment)) return FlightMode::kLand;
  return FlightMode::kTrack;
}

std::string Format(double value) {
  std::ostringstream out;
  out.precision(3);
  out << std::fixed << value;
  return out.str();
}

}  // namespace

const char* ToString(FlightMode mode) {
  switch (mode) {
    case FlightMode::kWait: return "wait";
    case FlightMode::kTakeoff: return "takeoff";
    case FlightMode::kHover: return "hover";
    case FlightMode::kTrack: return "track";
    case FlightMode::kLand: return "land";
    case FlightMode::kIdle: return "idle";
    case FlightMode::kFailsafe: return "failsafe";
  }
  return "?";
}

FlightManager::FlightManager(const FswConfig& config)
    : config_(config), controller_(config.control) {}

FlightManager::LiftoffNote FlightManager::NoteCameraFix(double t_img_s, double d_ned_m) {
  LiftoffNote note;
  if (!std::isfinite(d_ned_m) || !std::isfinite(t_img_s)) return note;
  if (phase_ == Phase::kWait) {
    rest_fix_d_sum_m_ += d_ned_m;
    ++rest_fixes_;
    last_floor_fix_t_s_ = t_img_s;
    return note;
  }
  if (!awaiting_liftoff_) return note;
  const double floor_d_m = rest_fixes_ > 0 ? rest_fix_d_sum_m_ / rest_fixes_ : touchdown_d_m_;
  const double height_m = floor_d_m - d_ned_m;
  if (height_m > config_.flight.liftoff_height_m) {
    ++fixes_above_floor_;
  } else {
    // Still at the floor: the fix joins the floor's mean, which a few fixes taken while
    // waiting (the camera's clock found late) leave uncertain by their noise.
    fixes_above_floor_ = 0;
    last_floor_fix_t_s_ = std::max(last_floor_fix_t_s_, t_img_s);
    rest_fix_d_sum_m_ += d_ned_m;
    ++rest_fixes_;
  }
  if (fixes_above_floor_ < config_.flight.liftoff_fixes) return note;
  awaiting_liftoff_ = false;
  note.liftoff_t_s = last_floor_fix_t_s_;
  note.event = "liftoff: camera " + Format(height_m) + " m above the floor (mean of " +
               std::to_string(rest_fixes_) + " fixes at the floor), left it after t=" +
               Format(note.liftoff_t_s);
  return note;
}

void FlightManager::NoteBatteryVoltage(double t_s, double voltage_V) {
  if (!std::isfinite(t_s) || !std::isfinite(voltage_V) || voltage_V <= 0.0) return;
  // First-order low-pass over low_battery_filter_s: load swings and the 0.1 V steps of
  // the reading do not reset the timer.
  const double dt_s = battery_V_ > 0.0 ? std::max(0.0, t_s - battery_t_s_) : 0.0;
  const double tau_s = config_.failsafe.low_battery_filter_s;
  battery_V_ = battery_V_ > 0.0 && tau_s > 0.0
                   ? battery_V_ + (1.0 - std::exp(-dt_s / tau_s)) * (voltage_V - battery_V_)
                   : voltage_V;
  battery_t_s_ = t_s;
  if (battery_V_ >= config_.failsafe.low_battery_V) {
    battery_low_since_s_ = -1.0;
  } else if (battery_low_since_s_ < 0.0) {
    battery_low_since_s_ = t_s;
  }
}

FlightManager::LiftoffNote FlightManager::NoteSpecificForce(double t_s, double f_z_body_m_s2,
                                                        double f_z_thrust_m_s2) {
  LiftoffNote note;
  if (!std::isfinite(f_z_body_m_s2) || !std::isfinite(t_s)) return note;
  // Landing: the floor pushes (body z down: a more negative f_z than the thrust's).
  // The slow descent: the measured force alone (SlowDescentStep).
  if ((phase_ == Phase::kFailsafeLand && slow_descent_) || phase_ == Phase::kBlind) {
    recent_lift_m_s2_.push_back(-f_z_body_m_s2);
    if (recent_lift_m_s2_.size() > static_cast<std::size_t>(config_.flight.touchdown_accel_samples)) {
      recent_lift_m_s2_.pop_front();
    }
    return note;
  }
  // Armed near the floor by the estimate. The thrust per mass compared with is the
  // learned thrust scale's, which dead reckoning moves (3.5 % in 6 s without the camera
  // in a turn, 0.31 m/s^2 of apparent push): with the camera stale a larger push counts.
  const bool landing = ((phase_ == Phase::kFlying && mode_ == FlightMode::kLand) ||
                        phase_ == Phase::kFailsafeLand) &&
                       last_estimate_d_m_ > touchdown_d_m_ - config_.flight.touchdown_arm_height_m;
  const double push_min_m_s2 =
      camera_fresh_ ? config_.flight.touchdown_accel_m_s2 : config_.flight.touchdown_accel_stale_m_s2;
  if (landing && std::isfinite(f_z_thrust_m_s2) && touchdown_.empty()) {
    const std::size_t window = static_cast<std::size_t>(config_.flight.touchdown_accel_samples);
    recent_floor_push_m_s2_.push_back(f_z_thrust_m_s2 - f_z_body_m_s2);
    if (recent_floor_push_m_s2_.size() > window) recent_floor_push_m_s2_.pop_front();
    double mean = 0.0;
    for (double push : recent_floor_push_m_s2_) mean += push / static_cast<double>(window);
    if (recent_floor_push_m_s2_.size() == window && mean >= push_min_m_s2) {
      touchdown_ = "touchdown: the floor carries " + Format(mean) + " m/s^2 over " +
                   std::to_string(window) + " IMU samples, motors to idle";
    }
    return note;
  }
  if (phase_ == Phase::kWait) {
    rest_f_z_sum_m_s2_ += f_z_body_m_s2;
    ++rest_f_z_samples_;
    return note;
  }
  if (!awaiting_liftoff_ || rest_f_z_samples_ == 0) return note;
  const std::size_t window = static_cast<std::size_t>(config_.flight.liftoff_accel_samples);
  recent_f_z_.emplace_back(t_s, f_z_body_m_s2);
  if (recent_f_z_.size() > window) {
    last_floor_imu_t_s_ = recent_f_z_.front().first;
    recent_f_z_.pop_front();
  }
  if (recent_f_z_.size() < window) return note;
  double mean = 0.0;
  for (const auto& sample : recent_f_z_) mean += sample.second / static_cast<double>(window);
  const double rest_mean = rest_f_z_sum_m_s2_ / rest_f_z_samples_;
  // Body z points down: more upward specific force is a more negative f_z.
  const double excess_m_s2 = rest_mean - mean;
  if (excess_m_s2 < config_.flight.liftoff_accel_m_s2) return note;
  awaiting_liftoff_ = false;
  note.liftoff_t_s = last_floor_imu_t_s_ >= 0.0 ? last_floor_imu_t_s_ : recent_f_z_.front().first;
  note.event = "liftoff: upward specific force " + Format(excess_m_s2) +
               " m/s^2 beyond the floor's over " + std::to_string(window) +
               " IMU samples, left it after t=" + Format(note.liftoff_t_s);
  return note;
}

bool FlightManager::LandFrom(const TrajectoryStart& start, double t_s, const std::string& why,
                             FlightStep* step) {
  const FailsafeConfig& fs = config_.failsafe;
  landing_rebased_ = false;
  LandingParams land;
  land.touchdown_d_m = touchdown_d_m_;
  land.descent_speed_m_s = fs.failsafe_descent_m_s;
  land.touchdown_speed_m_s = std::min(fs.failsafe_touchdown_m_s, fs.failsafe_descent_m_s);
  if (!(start.p_ned_m[2] < touchdown_d_m_ - land.sink_m)) {
    Enter(Phase::kIdle, FlightMode::kIdle, t_s, why + " at the floor, motors to idle", step);
    return false;
  }
  landing_ = std::make_unique<LandingTrajectory>(start, land);
  Enter(Phase::kFailsafeLand, FlightMode::kFailsafe, t_s, why + ", failsafe landing", step);
  return true;
}

void FlightManager::StartSlowDescent(double t_s, const EstimatorOutput& estimate,
                                     const std::string& why, FlightStep* step) {
  const FailsafeConfig& fs = config_.failsafe;
  Enter(Phase::kFailsafeLand, FlightMode::kFailsafe, t_s,
        why + ", slow descent at " + Format(fs.slow_descent_thrust_fraction) +
            " g of measured lift until the floor carries the vehicle",
        step);
  StartBlindDescent(t_s, estimate);
}

void FlightManager::StartBlindDescent(double t_s, const EstimatorOutput& estimate) {
  const FailsafeConfig& fs = config_.failsafe;
  slow_descent_ = true;
  slow_hold_ = HoldSample(estimate);
  slow_thrust_N_ = fs.slow_descent_thrust_fraction * config_.vehicle.mass_kg * config_.vehicle.g_m_s2;
  slow_last_t_s_ = t_s;
}

FlightStep FlightManager::SlowDescentStep(double t_s) {
  const FailsafeConfig& fs = config_.failsafe;
  const double m = config_.vehicle.mass_kg, g = config_.vehicle.g_m_s2;
  // Level, as the blind descent: the board holds the attitude on its own sensors. The
  // estimate a slow descent does not trust is not flown on (after 6 s of dead reckoning
  // in a turn it was 3 m/s and 5 deg off: holding a point on it flew the vehicle across
  // the room at 15-20 deg of tilt). The reference logged is the point it began at.
  FlightStep out;
  out.mode = FlightMode::kFailsafe;
  out.motors_on = true;
  out.reference = slow_hold_;
  // The lift the accelerometers measure is the thrust per mass in the air, whatever the
  // thrust scale: integrating the thrust on its error from fraction x g (vertical) holds
  // the descent's acceleration at (1 - fraction) g. On the floor the measured lift stays
  // g while the thrust keeps falling: the floor carries the difference.
  const double target_m_s2 = fs.slow_descent_thrust_fraction * g;
  const std::size_t window = static_cast<std::size_t>(config_.flight.touchdown_accel_samples);
  const double dt_s = std::max(0.0, t_s - slow_last_t_s_);
  slow_last_t_s_ = t_s;
  if (recent_lift_m_s2_.size() == window) {
    double lift_m_s2 = 0.0;
    for (double lift : recent_lift_m_s2_) lift_m_s2 += lift / static_cast<double>(window);
    slow_thrust_N_ = std::clamp(slow_thrust_N_ - fs.slow_descent_gain_per_s * m * (lift_m_s2 - target_m_s2) * dt_s,
                                0.0, m * g);
    if (slow_thrust_N_ < fs.slow_descent_touchdown_fraction * m * g && lift_m_s2 >= target_m_s2) {
      touchdown_ = "touchdown: thrust " + Format(slow_thrust_N_ / (m * g)) + " of the weight with " +
                   Format(lift_m_s2) + " m/s^2 of measured lift over " + std::to_string(window) +
                   " IMU samples (the floor carries the rest), motors to idle";
    }
  }
  out.command.thrust_N = slow_thrust_N_;
  return out;
}

bool FlightManager::CameraInconsistent(const EstimatorOutput& estimate) const {
  const int limit = config_.failsafe.camera_inconsistent_fixes;
  return limit > 0 && estimate.initialized && estimate.cam_gated_streak >= limit;
}

std::string FlightManager::InconsistentWhy(const EstimatorOutput& estimate) const {
  const Eigen::Vector4d& nu = estimate.innov_cam;
  return std::to_string(estimate.cam_gated_streak) + " fixes gated in a row (the last " +
         Format(nu.head<3>().norm()) + " m from the estimate: n=" + Format(nu[0]) + " e=" +
         Format(nu[1]) + " d=" + Format(nu[2]) + ")";
}

void FlightManager::EnterHold(double t_s, const EstimatorOutput& estimate, const std::string& why,
                              FlightStep* step) {
  // The plan's clock stops where the hold takes over (a hold from a rejoin keeps the
  // pause the rejoin was heading for).
  if (phase_ == Phase::kFlying) plan_pause_s_ = t_s - phase_t0_s_;
  hold_ = std::make_unique<HoverTrajectory>(StartAt(estimate), HoverParams{1e6});
  prev_fused_t_s_ = -1.0;
  fix_run_start_s_ = -1.0;
  regained_noted_ = false;
  inconsistent_ = false;
  Enter(Phase::kHold, FlightMode::kFailsafe, t_s, why, step);
}

void FlightManager::StepHold(double t_s, const EstimatorOutput& estimate, double camera_age_s,
                             double last_camera_fused_t_s, FlightStep* step) {
  const FailsafeConfig& fs = config_.failsafe;
  // A streak of gated fixes during a camera-lost hold: the hold is for an inconsistent
  // camera from now on.
  if (!inconsistent_ && CameraInconsistent(estimate)) {
    inconsistent_ = true;
    step->event = "camera inconsistent: " + InconsistentWhy(estimate) +
                  ", no resume: holding on dead reckoning, then landing";
  }
  // The run of fused fixes: it starts again at a fix more than the allowed gap after
  // the one before (the first fix after the loss always is).
  if (last_camera_fused_t_s > prev_fused_t_s_) {
    if (prev_fused_t_s_ < 0.0 || last_camera_fused_t_s - prev_fused_t_s_ > fs.camera_regained_max_gap_s) {
      fix_run_start_s_ = last_camera_fused_t_s;
    }
    prev_fused_t_s_ = last_camera_fused_t_s;
  }
  const double held_s = t_s - phase_t0_s_;
  if (held_s > fs.hold_max_s) {
    LandFrom(EndOf(*hold_), t_s, "failsafe hold for " + Format(held_s) + " s", step);
    return;
  }
  // Still lost: descend and land where the vehicle is.
  if (camera_age_s > fs.camera_lost_land_s) {
    LandFrom(EndOf(*hold_), t_s, "camera lost for " + Format(camera_age_s) + " s", step);
    return;
  }
  // Inconsistent: land after the hold a lost camera gets, whatever the camera does.
  if (inconsistent_) {
    if (held_s > fs.camera_lost_land_s - fs.camera_lost_hold_s) {
      LandFrom(EndOf(*hold_), t_s, "camera inconsistent, held " + Format(held_s) + " s", step);
    }
    return;
  }
  const bool regained = !regained_noted_ && fix_run_start_s_ >= 0.0 &&
                        camera_age_s <= fs.camera_lost_hold_s &&
                        prev_fused_t_s_ - fix_run_start_s_ >= fs.camera_regained_s;
  if (!regained) return;
  regained_noted_ = true;
  const std::string back = "camera back, fixes fused for " +
                           Format(prev_fused_t_s_ - fix_run_start_s_) + " s";
  using Regained = FailsafeConfig::OnCameraRegained;
  if (fs.on_camera_regained == Regained::kHold) {
    step->event = back + ", holding until the hold's " + Format(fs.hold_max_s) + " s are over";
    return;
  }
  if (fs.on_camera_regained == Regained::kLand) {
    LandFrom(EndOf(*hold_), t_s, back, step);
    return;
  }
  if (resumes_ >= fs.max_resumes) {
    LandFrom(EndOf(*hold_), t_s, back + " after " + std::to_string(resumes_) + " resumes", step);
    return;
  }
  // Resume: the plan's clock restarts where the hold paused it, the offset of where the
  // vehicle is from the plan fading out (RejoinTrajectory). From the estimate, not the
  // hold point: after dead reckoning the returning fixes may put the vehicle metres from
  // the point it held, and the rejoin then starts where it is, at rejoin_speed_m_s.
  const TrajectoryStart from = StartAt(estimate);
  const double duration_s =
      RejoinDuration(*flight_, plan_pause_s_, from, fs.rejoin_speed_m_s, fs.rejoin_min_s);
  rejoin_ = std::make_unique<RejoinTrajectory>(*flight_, plan_pause_s_, from, duration_s);
  ++resumes_;
  const Eigen::Vector3d to = flight_->At(plan_pause_s_).p_ned_m;
  Enter(Phase::kRejoin, FlightMode::kFailsafe, t_s,
        back + ", rejoining the plan at its t=" + Format(plan_pause_s_) + " s (n=" + Format(to[0]) +
            " e=" + Format(to[1]) + " d=" + Format(to[2]) + ", " + Format((to - from.p_ned_m).norm()) +
            " m from the vehicle) over " + Format(duration_s) + " s",
        step);
}

void FlightManager::Enter(Phase phase, FlightMode mode, double t_s, const std::string& why,
                          FlightStep* step) {
  // Any phase but the takeoff's own flying phase ends the wait for the liftoff. (The
  // floor averages are taken once, in the one waiting phase a flight has.)
  if (phase != Phase::kFlying) awaiting_liftoff_ = false;
  recent_f_z_.clear();
  last_floor_imu_t_s_ = -1.0;
  recent_floor_push_m_s2_.clear();
  touchdown_.clear();
  slow_descent_ = false;
  recent_lift_m_s2_.clear();
  fixes_above_floor_ = 0;
  phase_ = phase;
  phase_t0_s_ = t_s;
  landed_since_s_ = -1.0;
  if (mode != mode_ || !why.empty()) {
    step->event = std::string("mode ") + ToString(mode_) + " -> " + ToString(mode) +
                  (why.empty() ? "" : ": " + why);
  }
  mode_ = mode;
}

// Touched down: the reference is at or below the floor and the vertical speed is small
// for landed_hold_s.
bool FlightManager::Landed(double t_s, const EstimatorOutput& estimate, bool past_touchdown) {
  const double vd_m_s =
      (RotationBodyToNed(estimate.x[kPhi], estimate.x[kTheta], estimate.x[kPsi]) *
       estimate.x.segment<3>(kU))[2];
  if (!past_touchdown || std::abs(vd_m_s) > config_.flight.landed_speed_m_s) {
    landed_since_s_ = -1.0;
    return false;
  }
  if (landed_since_s_ < 0.0) landed_since_s_ = t_s;
  return t_s - landed_since_s_ >= config_.flight.landed_hold_s;
}

// One evaluation of the control law on `reference`.
FlightStep FlightManager::Fly(double t_s, const EstimatorOutput& estimate,
                              const TrajectorySample& reference, FlightMode mode) {
  ControlInput in;
  in.p_ned_m = estimate.x.segment<3>(kN);
  in.phi_rad = estimate.x[kPhi];
  in.theta_rad = estimate.x[kTheta];
  in.psi_rad = estimate.x[kPsi];
  in.v_ned_m_s = RotationBodyToNed(in.phi_rad, in.theta_rad, in.psi_rad) * estimate.x.segment<3>(kU);
  in.q_rad_s = estimate.w_body_rad_s[1];
  in.dt_s = last_step_t_s_ < 0.0 ? 0.0 : std::max(0.0, t_s - last_step_t_s_);
  // The law's preconditions: keep the attitude it inverts within its domain.
  const double kMaxAngle = 1.4;
  in.phi_rad = std::clamp(in.phi_rad, -kMaxAngle, kMaxAngle);
  in.theta_rad = std::clamp(in.theta_rad, -kMaxAngle, kMaxAngle);
  const ControlOutput out = controller_.Compute(in, reference, &controller_state_);
  FlightStep step;
  step.mode = mode;
  step.motors_on = true;
  step.command = out.command;
  step.reference = out.reference;
  return step;
}

FlightStep FlightManager::Step(double t_s, const EstimatorOutput& estimate, bool armed,
                               double last_camera_fused_t_s) {
  last_estimate_d_m_ = estimate.initialized ? estimate.x[kD] : -INFINITY;
  const double camera_age_s =
      last_camera_fused_t_s < 0.0 ? INFINITY : t_s - last_camera_fused_t_s;
  const FailsafeConfig& fs = config_.failsafe;
  // The camera vouches for the estimate's position (a fix fused lately).
  camera_fresh_ = camera_age_s <= fs.camera_lost_hold_s;
  FlightStep step;
  std::string event;

  // Attitude failure in the air (a tumble: a motor or propeller lost): no attitude the
  // controller can command brings the vehicle back, so stop the motors rather than drive
  // a vehicle on its side or back across the room (PX4's attitude failure detector does
  // the same). The tilt is the angle between body down and NED down.
  const bool motors_up_phase = phase_ == Phase::kFlying || phase_ == Phase::kHold ||
                              phase_ == Phase::kRejoin || phase_ == Phase::kFailsafeLand ||
                              phase_ == Phase::kBlind;
  if (motors_up_phase && estimate.initialized) {
    const double cos_tilt = std::cos(estimate.x[kPhi]) * std::cos(estimate.x[kTheta]);
    const double tilt_rad = std::acos(std::clamp(cos_tilt, -1.0, 1.0));
    if (tilt_rad > fs.tilt_failure_rad) {
      if (tilted_since_s_ < 0.0) tilted_since_s_ = t_s;
      if (t_s - tilted_since_s_ >= fs.tilt_failure_s) {
        terminated_ = true;
        Enter(Phase::kIdle, FlightMode::kIdle, t_s,
              "attitude failure: tilt " + Format(tilt_rad * 180.0 / kPi) + " deg for " +
                  Format(t_s - tilted_since_s_) + " s, motors off",
              &step);
        tilted_since_s_ = -1.0;
        step.reference = HoldSample(estimate);
        step.mode = mode_;
        last_step_t_s_ = t_s;
        return step;
      }
    } else {
      tilted_since_s_ = -1.0;
    }
  } else {
    tilted_since_s_ = -1.0;  // only a continuous tilt in the air counts
  }

  // Before the liftoff the vehicle is on the floor: a lost camera or estimator, or no
  // liftoff liftoff_timeout_s after the ramp reached its top, ends the takeoff there.
  if (awaiting_liftoff_) {
    const FlightConfig& f = config_.flight;
    const double ramp_top_s = spool_start_s_ + std::max(0.0, f.takeoff_thrust_max - f.takeoff_thrust_start) /
                                                   f.takeoff_thrust_ramp_per_s;
    std::string why;
    if (!estimate.initialized) why = "estimator lost before the liftoff";
    if (why.empty() && camera_age_s > fs.camera_lost_hold_s) {
      why = "camera lost for " + Format(camera_age_s) + " s before the liftoff";
    }
    if (why.empty() && t_s - ramp_top_s > f.liftoff_timeout_s) {
      why = "no liftoff " + Format(t_s - spool_start_s_) + " s after the spool-up began";
    }
    if (!why.empty()) {
      Enter(Phase::kIdle, FlightMode::kIdle, t_s, why + ", motors to idle", &step);
      step.reference = HoldSample(estimate);
      step.mode = mode_;
      last_step_t_s_ = t_s;
      return step;
    }
  }

  // The estimator lost in the air: level blind descent, whatever the phase: the slow
  // descent's, on the accelerometers alone, until the floor carries the vehicle.
  if (!estimate.initialized && (phase_ == Phase::kFlying || phase_ == Phase::kHold ||
                                phase_ == Phase::kRejoin || phase_ == Phase::kFailsafeLand)) {
    const bool descending = slow_descent_;
    const double thrust_N = slow_thrust_N_;
    Enter(Phase::kBlind, FlightMode::kFailsafe, t_s, "estimator lost, level blind descent", &step);
    event = step.event;
    StartBlindDescent(t_s, estimate);
    if (descending) slow_thrust_N_ = thrust_N;  // a slow descent goes on where it was
  }

  switch (phase_) {
    case Phase::kWait: {
      armed_since_s_ = armed ? (armed_since_s_ < 0.0 ? t_s : armed_since_s_) : -1.0;
      const bool ready = estimate.initialized && armed &&
                         t_s - armed_since_s_ >= config_.flight.armed_hold_s &&
                         camera_age_s <= fs.camera_lost_hold_s;
      if (ready) {
        // Build the configured flight from where the vehicle stands; land there too.
        const TrajectoryStart start = StartAt(estimate);
        touchdown_d_m_ = start.p_ned_m[2];
        std::vector<TrajectorySegment> segments = config_.flight.trajectory;
        std::get<LandingParams>(segments.back()).touchdown_d_m = touchdown_d_m_;
        flight_ = MakeSequence(start, segments);
        controller_state_ = ControllerState{};
        awaiting_liftoff_ = true;
        spool_start_s_ = t_s;
        Enter(Phase::kFlying, FlightMode::kTakeoff, t_s,
              "armed, takeoff from n=" + Format(start.p_ned_m[0]) + " e=" + Format(start.p_ned_m[1]) +
                  " d=" + Format(start.p_ned_m[2]),
              &step);
        event = step.event;
        break;
      }
      step.reference = HoldSample(estimate);
      step.mode = mode_;
      last_step_t_s_ = t_s;
      return step;
    }
    case Phase::kIdle: {
      step.reference = HoldSample(estimate);
      step.mode = mode_;
      last_step_t_s_ = t_s;
      return step;
    }
    default:
      break;
  }

  // A camera inconsistent with the estimate (a streak of gated fixes) during takeoff,
  // hover, tracking or a rejoin: hold on dead reckoning (then land, StepHold).
  if ((phase_ == Phase::kFlying || phase_ == Phase::kRejoin) && !awaiting_liftoff_ &&
      CameraInconsistent(estimate)) {
    const bool landing = phase_ == Phase::kFlying &&
                         flight_->PartAt(t_s - phase_t0_s_) + 1 >= flight_->size();
    if (!landing) {
      EnterHold(t_s, estimate, "camera inconsistent: " + InconsistentWhy(estimate) +
                                   ", holding on dead reckoning", &step);
      inconsistent_ = true;
      event = step.event;
    }
  }
  // Camera loss during takeoff, hover, tracking or a rejoin: hold on dead reckoning.
  if ((phase_ == Phase::kFlying || phase_ == Phase::kRejoin) && camera_age_s > fs.camera_lost_hold_s) {
    const bool landing = phase_ == Phase::kFlying &&
                         flight_->PartAt(t_s - phase_t0_s_) + 1 >= flight_->size();
    if (!landing) {
      EnterHold(t_s, estimate,
                "camera lost for " + Format(camera_age_s) + " s, holding on dead reckoning", &step);
      event = step.event;
    }
  }
  // In the hold: the camera back (resume, land or hold on), still lost (land), or a
  // hold too long (land).
  if (phase_ == Phase::kHold) {
    StepHold(t_s, estimate, camera_age_s, last_camera_fused_t_s, &step);
    if (!step.event.empty()) event = step.event;
  }
  // The rejoin done: the plan's clock runs again from where the hold paused it.
  if (phase_ == Phase::kRejoin && t_s - phase_t0_s_ >= rejoin_->duration_s()) {
    const double plan_s = rejoin_->end_plan_s() + (t_s - phase_t0_s_ - rejoin_->duration_s());
    const FlightMode mode = ModeOf(config_.flight.trajectory[flight_->PartAt(plan_s)]);
    Enter(Phase::kFlying, mode, t_s - plan_s, "rejoined the plan at its t=" + Format(plan_s) + " s",
          &step);
    event = step.event;
  }

  // Battery low in the air: descend and land where the vehicle is.
  const bool battery_low = config_.failsafe.low_battery_V > 0.0 && battery_low_since_s_ >= 0.0 &&
                           battery_t_s_ - battery_low_since_s_ >= fs.low_battery_s;
  if (battery_low && estimate.initialized &&
      (phase_ == Phase::kFlying || phase_ == Phase::kHold || phase_ == Phase::kRejoin) &&
      !(phase_ == Phase::kFlying && mode_ == FlightMode::kLand)) {
    LandFrom(StartAt(estimate), t_s,
             "battery low: " + Format(battery_V_) + " V for " +
                 Format(battery_t_s_ - battery_low_since_s_) + " s",
             &step);
    event = step.event;
  }

  const bool camera_fresh = camera_fresh_;
  FlightStep out;
  switch (phase_) {
    case Phase::kFlying: {
      // Spool-up: the trajectory waits at its start, the thrust ramps until the liftoff.
      if (awaiting_liftoff_) {
        phase_t0_s_ = t_s;
        out = Fly(t_s, estimate, flight_->At(0.0), FlightMode::kTakeoff);
        const FlightConfig& f = config_.flight;
        const double weight_N = config_.vehicle.mass_kg * config_.vehicle.g_m_s2;
        out.command.thrust_N =
            weight_N * std::min(f.takeoff_thrust_max,
                                f.takeoff_thrust_start + f.takeoff_thrust_ramp_per_s * (t_s - spool_start_s_));
        controller_state_ = ControllerState{};
        break;
      }
      const double t_rel = t_s - phase_t0_s_;
      const size_t part = flight_->PartAt(t_rel);
      const FlightMode mode = ModeOf(config_.flight.trajectory[part]);
      if (mode != mode_) {
        Enter(Phase::kFlying, mode, phase_t0_s_, "", &step);
        event = step.event;
      }
      out = Fly(t_s, estimate, flight_->At(t_rel), mode);
      const auto* land = dynamic_cast<const LandingTrajectory*>(&flight_->part(flight_->size() - 1));
      const bool past_touchdown =
          part + 1 == flight_->size() &&
          t_rel - flight_->part_start_s(part) >= (land ? land->touchdown_time_s() : 0.0);
      // Motors to idle only on evidence that the floor carries the vehicle: its push on
      // the accelerometers, or the estimate at rest there with the camera to vouch for it.
      if (!touchdown_.empty() || (camera_fresh && Landed(t_s, estimate, past_touchdown))) {
        Enter(Phase::kIdle, FlightMode::kIdle, t_s,
              touchdown_.empty() ? "landed, motors to idle" : touchdown_, &step);
        event = step.event;
        out = FlightStep{};
        out.reference = HoldSample(estimate);
      } else if (t_rel > flight_->duration_s() + config_.flight.landed_hold_s) {
        StartSlowDescent(t_s, estimate, "landing's time over with no touchdown seen", &step);
        event = step.event;
        out = SlowDescentStep(t_s);
      }
      break;
    }
    case Phase::kHold:
      out = Fly(t_s, estimate, hold_->At(t_s - phase_t0_s_), FlightMode::kFailsafe);
      break;
    case Phase::kRejoin:
      out = Fly(t_s, estimate, rejoin_->At(t_s - phase_t0_s_), FlightMode::kFailsafe);
      break;
    case Phase::kFailsafeLand: {
      if (slow_descent_) {
        out = SlowDescentStep(t_s);
        if (!touchdown_.empty() || (camera_fresh && Landed(t_s, estimate, true))) {
          Enter(Phase::kIdle, FlightMode::kIdle, t_s,
                "slow descent done, " + (touchdown_.empty() ? "landed, motors to idle" : touchdown_),
                &step);
          event = step.event;
          out = FlightStep{};
          out.reference = HoldSample(estimate);
        }
        break;
      }
      // The camera back during a landing on dead reckoning can move the estimate metres
      // from the landing's point: once the fixes are fused again, land where the vehicle
      // is instead of flying back there near the floor (once per landing; on dead
      // reckoning the landing keeps its point).
      const double off_m = (estimate.x.segment<2>(kN) - landing_->At(t_s - phase_t0_s_).p_ned_m.head<2>()).norm();
      if (!landing_rebased_ && estimate.initialized && camera_age_s <= fs.camera_lost_hold_s &&
          off_m > fs.land_rebase_m) {
        LandFrom(StartAt(estimate), t_s,
                 "camera back " + Format(off_m) + " m from the landing's point, landing where the vehicle is",
                 &step);
        landing_rebased_ = true;
        event = step.event;
        if (phase_ != Phase::kFailsafeLand) {
          out.reference = HoldSample(estimate);
          break;
        }
      }
      const double t_rel = t_s - phase_t0_s_;
      out = Fly(t_s, estimate, landing_->At(t_rel), FlightMode::kFailsafe);
      if (!camera_fresh) LimitTilt(fs.dead_reckoning_max_tilt_rad, &out.command);
      // As the plan's landing: idle on the floor's push, or at rest with the camera fresh;
      // the time out without either is a slow descent, never motors to idle in the air.
      if (!touchdown_.empty() ||
          (camera_fresh && Landed(t_s, estimate, t_rel >= landing_->touchdown_time_s()))) {
        Enter(Phase::kIdle, FlightMode::kIdle, t_s,
              "failsafe landing done" + (touchdown_.empty() ? ", motors to idle" : ", " + touchdown_),
              &step);
        event = step.event;
        out = FlightStep{};
        out.reference = HoldSample(estimate);
      } else if (t_rel > landing_->duration_s() + config_.flight.landed_hold_s) {
        StartSlowDescent(t_s, estimate, "failsafe landing's time over with no touchdown seen", &step);
        event = step.event;
        out = SlowDescentStep(t_s);
      }
      break;
    }
    case Phase::kBlind: {
      if (estimate.initialized) {
        // The estimator is back: land properly from where it says the vehicle is.
        if (LandFrom(StartAt(estimate), t_s, "estimator back", &step)) {
          out = Fly(t_s, estimate, landing_->At(0.0), FlightMode::kFailsafe);
        } else {
          out.reference = HoldSample(estimate);
        }
        event = step.event;
        break;
      }
      out = SlowDescentStep(t_s);
      if (!touchdown_.empty()) {
        Enter(Phase::kIdle, FlightMode::kIdle, t_s, "blind descent done, " + touchdown_, &step);
        event = step.event;
        out = FlightStep{};
      }
      break;
    }
    default:
      break;
  }
  out.mode = mode_;
  out.event = event;
  if (!out.motors_on) out.command = AttitudeCommand{};
  last_step_t_s_ = t_s;
  return out;
}

}  // namespace hexsim::fsw

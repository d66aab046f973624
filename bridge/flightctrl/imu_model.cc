#include "bridge/flightctrl/imu_model.h"

#include <cmath>

#include <Eigen/Geometry>

#include "bridge/wire/check.h"
#include "bridge/wire/constants.h"

namespace hexsim::flightctrl {
namespace {

// Smoothing factor of a first-order low-pass with cut-off `hz` sampled every dt_s
// (exact discretisation of tau dy/dt = x - y); 1 means no filtering.
double LowpassAlpha(double hz, double dt_s) {
  if (hz <= 0.0) return 1.0;
  return 1.0 - std::exp(-2.0 * kPi * hz * dt_s);
}

}  // namespace

void ValidateImuParams(const ImuParams& p) {
  RequireFiniteNonNegative(p.gyro_noise_density_rad_s_rt_hz, "ImuParams.gyro_noise_density_rad_s_rt_hz");
  RequireFiniteNonNegative(p.gyro_bias_turn_on_std_rad_s, "ImuParams.gyro_bias_turn_on_std_rad_s");
  RequireFiniteNonNegative(p.gyro_bias_random_walk_rad_s2_rt_hz, "ImuParams.gyro_bias_random_walk_rad_s2_rt_hz");
  RequireFiniteNonNegative(p.acc_noise_density_m_s2_rt_hz, "ImuParams.acc_noise_density_m_s2_rt_hz");
  RequireFiniteNonNegative(p.acc_bias_turn_on_std_m_s2, "ImuParams.acc_bias_turn_on_std_m_s2");
  RequireFiniteNonNegative(p.acc_bias_random_walk_m_s3_rt_hz, "ImuParams.acc_bias_random_walk_m_s3_rt_hz");
  RequireFiniteNonNegative(p.acc_vibration_m_s2_per_unit2, "ImuParams.acc_vibration_m_s2_per_unit2");
  RequireFinitePositive(p.gyro_range_rad_s, "ImuParams.gyro_range_rad_s");
  RequireFinitePositive(p.acc_range_m_s2, "ImuParams.acc_range_m_s2");
  RequireFiniteNonNegative(p.gyro_lsb_rad_s, "ImuParams.gyro_lsb_rad_s");
  RequireFiniteNonNegative(p.acc_lsb_m_s2, "ImuParams.acc_lsb_m_s2");
  RequireFiniteNonNegative(p.gyro_lowpass_hz, "ImuParams.gyro_lowpass_hz");
  RequireFiniteNonNegative(p.acc_lowpass_hz, "ImuParams.acc_lowpass_hz");
  RequireEach(p.acc_bias_frd_m_s2, "ImuParams.acc_bias_frd_m_s2", RequireFinite);
  RequireEach(p.mounting_rpy_rad, "ImuParams.mounting_rpy_rad",
              [](double v, const std::string& f) { RequireWithin(v, -0.5, 0.5, f); });
}

ImuParams NoiseFreeImuParams(const ImuParams& base) {
  ImuParams p = base;
  p.gyro_noise_density_rad_s_rt_hz = 0.0;
  p.gyro_bias_turn_on_std_rad_s = 0.0;
  p.gyro_bias_random_walk_rad_s2_rt_hz = 0.0;
  p.acc_noise_density_m_s2_rt_hz = 0.0;
  p.acc_bias_turn_on_std_m_s2 = 0.0;
  p.acc_bias_random_walk_m_s3_rt_hz = 0.0;
  p.acc_vibration_m_s2_per_unit2 = 0.0;
  p.gyro_lsb_rad_s = 0.0;
  p.acc_lsb_m_s2 = 0.0;
  return p;
}

ImuModel::ImuModel(const ImuParams& params, uint64_t seed) : params_(params), rng_(seed) {
  ValidateImuParams(params_);
  // Turn-on biases: what remains after the board's calibration at power-up, on top of
  // the build's fixed accelerometer residual.
  for (int i = 0; i < 3; ++i) gyro_bias_[i] = params_.gyro_bias_turn_on_std_rad_s * normal_(rng_);
  for (int i = 0; i < 3; ++i) {
    acc_bias_[i] = params_.acc_bias_frd_m_s2[i] + params_.acc_bias_turn_on_std_m_s2 * normal_(rng_);
  }
  // The board's axes from the body's: R_board_body = (Rz(yaw) Ry(pitch) Rx(roll))^T,
  // the transpose of the board's attitude in the body frame.
  const Eigen::Vector3d& rpy = params_.mounting_rpy_rad;
  const Eigen::Matrix3d R_body_board = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                                        Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                                        Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                                           .toRotationMatrix();
  R_board_body_ = R_body_board.transpose();
}

double ImuModel::Digitise(double value, double range, double lsb) {
  double v = std::fmin(std::fmax(value, -range), range);
  if (lsb > 0.0) v = lsb * std::nearbyint(v / lsb);
  return v;
}

const ImuReading& ImuModel::Update(const Eigen::Vector3d& w_body_frd_rad_s,
                                   const Eigen::Vector3d& f_body_frd_m_s2,
                                   const sim::RotorArray& omega_unit, double dt_s) {
  HEXSIM_CHECK(dt_s > 0.0);
  const ImuParams& p = params_;
  // The body's rate and specific force in the board's axes (its mounting).
  const Eigen::Vector3d w_frd_rad_s = R_board_body_ * w_body_frd_rad_s;
  const Eigen::Vector3d f_frd_m_s2 = R_board_body_ * f_body_frd_m_s2;
  const double sqrt_dt = std::sqrt(dt_s);

  // White noise of a density sampled over dt: std = density / sqrt(dt); vibration
  // grows with the mean squared motor speed.
  const double gyro_std = p.gyro_noise_density_rad_s_rt_hz / sqrt_dt;
  double mean_omega2 = 0.0;
  for (double w : omega_unit) mean_omega2 += w * w;
  mean_omega2 /= static_cast<double>(omega_unit.size());
  const double acc_white = p.acc_noise_density_m_s2_rt_hz / sqrt_dt;
  const double acc_vib = p.acc_vibration_m_s2_per_unit2 * mean_omega2;
  const double acc_std = std::sqrt(acc_white * acc_white + acc_vib * acc_vib);

  // Raw ADC sample: truth + bias + noise, saturated and quantised.
  Eigen::Vector3d gyro_raw, acc_raw;
  for (int i = 0; i < 3; ++i) {
    const double noise = gyro_std > 0.0 ? gyro_std * normal_(rng_) : 0.0;
    gyro_raw[i] = Digitise(w_frd_rad_s[i] + gyro_bias_[i] + noise, p.gyro_range_rad_s, p.gyro_lsb_rad_s);
  }
  for (int i = 0; i < 3; ++i) {
    const double noise = acc_std > 0.0 ? acc_std * normal_(rng_) : 0.0;
    acc_raw[i] = Digitise(f_frd_m_s2[i] + acc_bias_[i] + noise, p.acc_range_m_s2, p.acc_lsb_m_s2);
  }

  // Board low-pass. The board has been powered long before the first sample, so the
  // filter memory starts settled on the noise-free signal (truth plus bias).
  if (samples_ == 0) {
    for (int i = 0; i < 3; ++i) {
      out_.w_frd_rad_s[i] = Digitise(w_frd_rad_s[i] + gyro_bias_[i], p.gyro_range_rad_s, 0.0);
      out_.f_frd_m_s2[i] = Digitise(f_frd_m_s2[i] + acc_bias_[i], p.acc_range_m_s2, 0.0);
    }
  }
  // Smoothing factors cached per dt; sample intervals that differ only by the rounding
  // of sim times (1e-16 s) keep them.
  if (std::fabs(dt_s - alpha_dt_s_) > 1e-9 * dt_s) {
    gyro_alpha_ = LowpassAlpha(p.gyro_lowpass_hz, dt_s);
    acc_alpha_ = LowpassAlpha(p.acc_lowpass_hz, dt_s);
    alpha_dt_s_ = dt_s;
  }
  out_.w_frd_rad_s += gyro_alpha_ * (gyro_raw - out_.w_frd_rad_s);
  out_.f_frd_m_s2 += acc_alpha_ * (acc_raw - out_.f_frd_m_s2);

  // Bias random walks over the interval: increment std = density * sqrt(dt).
  if (p.gyro_bias_random_walk_rad_s2_rt_hz > 0.0) {
    for (int i = 0; i < 3; ++i) gyro_bias_[i] += p.gyro_bias_random_walk_rad_s2_rt_hz * sqrt_dt * normal_(rng_);
  }
  if (p.acc_bias_random_walk_m_s3_rt_hz > 0.0) {
    for (int i = 0; i < 3; ++i) acc_bias_[i] += p.acc_bias_random_walk_m_s3_rt_hz * sqrt_dt * normal_(rng_);
  }
  ++samples_;
  return out_;
}

}  // namespace hexsim::flightctrl

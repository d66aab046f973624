// The FlightCtrl board's inertial sensors as its ADCs and firmware see them: three
// gyros and three accelerometers in the board's axes (body FRD), with white noise,
// turn-on bias and bias random walk (Allan-variance style parameters), broadband
// motor vibration on the accelerometers, range limits, ADC quantisation and the
// board's first-order low-pass filtering. Outputs stay in SI; the scaling to the debug
// units (mk_debug_layout.h) happens when the `D` frame is encoded.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "bridge/schema/schema.h"

#include "sim/standard_normal.h"
#include "sim/vehicle_params.h"

namespace hexsim::flightctrl {

/// IMU error model. Densities are one-sided (the Allan deviation at 1 s equals the
/// density); every term can be switched off by setting it to 0.
struct ImuParams {
  double gyro_noise_density_rad_s_rt_hz = 8.7e-4;     ///< angle random walk (ADXRS610: 0.05 deg/s/rtHz)
  double gyro_bias_turn_on_std_rad_s = 0.005;         ///< residual bias after the board's power-up calibration
  double gyro_bias_random_walk_rad_s2_rt_hz = 5.0e-5;  ///< rate random walk
  double acc_noise_density_m_s2_rt_hz = 2.0e-3;       ///< velocity random walk
  double acc_bias_turn_on_std_m_s2 = 0.05;            ///< residual bias after calibration
  double acc_bias_random_walk_m_s3_rt_hz = 5.0e-4;    ///< acceleration bias random walk
  /// Broadband frame vibration on each accelerometer axis: its standard deviation per
  /// sample is this times the mean of omega_i^2 (about 0.3 m/s^2 at hover) [m/s^2 per unit^2].
  double acc_vibration_m_s2_per_unit2 = 1.5e-5;
  double gyro_range_rad_s = 5.236;   ///< +-300 deg/s, the gyro saturates beyond
  double acc_range_m_s2 = 19.62;     ///< +-2 g, the accelerometer saturates beyond
  double gyro_lsb_rad_s = 0.002;     ///< ADC step after the board's oversampling; 0 = no quantisation
  double acc_lsb_m_s2 = 0.02;        ///< ADC step after the board's oversampling; 0 = no quantisation
  double gyro_lowpass_hz = 100.0;    ///< board low-pass cut-off on the gyros; 0 = no filter
  double acc_lowpass_hz = 30.0;      ///< board low-pass cut-off on the accelerometers; 0 = no filter
  /// Accelerometer bias every board of this build has, on top of the turn-on draw: a
  /// calibration residual in board axes FRD x y z [m/s^2] (not random, so kept by
  /// NoiseFreeImuParams).
  Eigen::Vector3d acc_bias_frd_m_s2 = Eigen::Vector3d::Zero();
  /// How the board sits on the frame: roll, pitch, yaw [rad] (FRD, applied yaw, then
  /// pitch, then roll) of the board's axes against the body axes. The sensors measure
  /// the body's rate and specific force in the board's axes, so the board's attitude
  /// filter (and any estimator reading the board) levels the board, not the body.
  Eigen::Vector3d mounting_rpy_rad = Eigen::Vector3d::Zero();
};

/// Throws hexsim::InputError naming the first negative or non-finite field (or a zero
/// range, a non-finite fixed bias or a mounting angle outside [-0.5, 0.5] rad) and its value.
void ValidateImuParams(const ImuParams& params);

/// The schema of ImuParams (bridge/schema/schema.h): a scenario's `imu:` keys. The
/// sensor ranges are the board's and are not read.
template <class V>
void VisitParams(V& v, ImuParams& p) {
  constexpr double kBig = 1e300;
  v.Num("gyro_noise_density_rad_s_rt_hz", p.gyro_noise_density_rad_s_rt_hz, 0, kBig);
  v.Num("gyro_bias_turn_on_std_rad_s", p.gyro_bias_turn_on_std_rad_s, 0, kBig);
  v.Num("gyro_bias_random_walk_rad_s2_rt_hz", p.gyro_bias_random_walk_rad_s2_rt_hz, 0, kBig);
  v.Num("acc_noise_density_m_s2_rt_hz", p.acc_noise_density_m_s2_rt_hz, 0, kBig);
  v.Num("acc_bias_turn_on_std_m_s2", p.acc_bias_turn_on_std_m_s2, 0, kBig);
  v.Num("acc_bias_random_walk_m_s3_rt_hz", p.acc_bias_random_walk_m_s3_rt_hz, 0, kBig);
  v.Num("acc_vibration_m_s2_per_unit2", p.acc_vibration_m_s2_per_unit2, 0, kBig);
  v.Num("gyro_lsb_rad_s", p.gyro_lsb_rad_s, 0, kBig);
  v.Num("acc_lsb_m_s2", p.acc_lsb_m_s2, 0, kBig);
  v.Num("gyro_lowpass_hz", p.gyro_lowpass_hz, 0, kBig);
  v.Num("acc_lowpass_hz", p.acc_lowpass_hz, 0, kBig);
  v.Nums("acc_bias_frd_m_s2", p.acc_bias_frd_m_s2, -2.0, 2.0);
  v.Nums("mounting_rpy_rad", p.mounting_rpy_rad, -0.5, 0.5);
}

/// Returns `base` with every random or quantising error source off (noise, biases,
/// random walks, vibration, quantisation); ranges and filters are kept.
ImuParams NoiseFreeImuParams(const ImuParams& base = {});

/// One filtered IMU reading in the board's axes (body FRD), SI.
struct ImuReading {
  Eigen::Vector3d w_frd_rad_s = Eigen::Vector3d::Zero();  ///< gyros: p, q, r
  Eigen::Vector3d f_frd_m_s2 = Eigen::Vector3d::Zero();   ///< specific force (about (0, 0, -g) at rest)
};

/// The sensor model's state: biases, filter memory and its own seeded generator.
class ImuModel {
 public:
  /// Draws the turn-on biases from `seed`. Throws hexsim::InputError on bad params.
  ImuModel(const ImuParams& params, uint64_t seed);

  /// Samples the sensors once over an ADC interval `dt_s` > 0 (checked, aborts):
  /// true rate and specific force in body FRD (turned into the board's axes by
  /// params.mounting_rpy_rad), motor speeds in motor units (for the
  /// vibration). Advances the bias random walks by dt_s; returns the filtered reading.
  /// The board filter starts settled on the first sample's noise-free value.
  const ImuReading& Update(const Eigen::Vector3d& w_frd_rad_s, const Eigen::Vector3d& f_frd_m_s2,
                           const sim::RotorArray& omega_unit, double dt_s);

  /// The latest filtered reading (zero before the first Update).
  const ImuReading& reading() const { return out_; }
  /// The current gyro bias (turn-on plus random walk) [rad/s].
  const Eigen::Vector3d& gyro_bias_rad_s() const { return gyro_bias_; }
  /// The current accelerometer bias (fixed, turn-on and random walk) [m/s^2].
  const Eigen::Vector3d& acc_bias_m_s2() const { return acc_bias_; }
  /// Number of Update calls so far.
  uint64_t samples() const { return samples_; }
  /// The parameters in use.
  const ImuParams& params() const { return params_; }

 private:
  // Range limit then ADC quantisation of one axis.
  static double Digitise(double value, double range, double lsb);

  ImuParams params_;
  Eigen::Matrix3d R_board_body_ = Eigen::Matrix3d::Identity();  // body FRD -> board axes
  std::mt19937_64 rng_;
  sim::StandardNormal normal_;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_bias_ = Eigen::Vector3d::Zero();
  ImuReading out_;
  uint64_t samples_ = 0;
  double alpha_dt_s_ = -1.0;  // the dt the cached smoothing factors are for
  double gyro_alpha_ = 1.0;
  double acc_alpha_ = 1.0;
};

}  // namespace hexsim::flightctrl

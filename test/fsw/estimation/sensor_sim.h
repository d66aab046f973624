// A scripted sensor simulator for the estimator tests: it steps time, integrates a
// truth trajectory of the filter's own process model (setpoint motor model, inputs
// held between IMU samples) and produces IMU samples and delayed camera fixes with
// seeded noise that matches the filter's G, Q, R_acc and R_cam. No MuJoCo.
#pragma once

#include <cstdint>
#include <deque>
#include <random>
#include <vector>

#include "fsw/estimation/estimator.h"

namespace hexsim::fsw::testsupport {

/// The script: rates, delays, excitation and the noise model (taken from `model`).
struct SensorSimParams {
  EstimatorParams model;                ///< process/measurement model and its noise levels
  double imu_period_s = 0.025;          ///< IMU sample period (the report's 40 Hz)
  double camera_period_s = 0.1;         ///< camera image period
  double camera_phase_s = 0.0123;       ///< first image time (off the IMU grid on purpose)
  double camera_delay_mean_s = 0.29;    ///< image-to-arrival delay, mean
  double camera_delay_std_s = 0.0;      ///< its standard deviation (truncated at 0)
  double truth_step_s = 0.001;          ///< RK4 step of the truth integration
  double attitude_amp_rad = 0.08;       ///< roll/pitch excitation amplitude
  double attitude_freq_hz = 0.4;        ///< roll/pitch excitation frequency
  double yaw_rate_amp_rad_s = 0.3;      ///< yaw-rate excitation amplitude
  double motor_amp_units = 2.0;         ///< collective motor excitation amplitude
  double motor_freq_hz = 0.3;           ///< collective motor excitation frequency
  bool noise = true;                    ///< false: exact measurements, no process noise
  uint64_t seed = 1;                    ///< seed of every random draw
};

/// A camera fix together with the vehicle time at which it arrives.
struct DeliveredCamera {
  CameraFix fix;          ///< what the filter is given
  double arrival_s = 0;   ///< when it becomes available
  StateVec truth;         ///< true state at the image time
};

/// Steps the scripted world one IMU period at a time.
class SensorSim {
 public:
  /// Starts the truth at `x0_truth` at time 0; the first IMU sample is for t = 0. The
  /// motors oscillate about the hover speed of the truth's initial thrust scale
  /// x0_truth[kThrustScale] (> 0, checked, aborts), so a vehicle with less thrust than
  /// configured hovers too, on faster rotors.
  SensorSim(const SensorSimParams& params, const StateVec& x0_truth);

  /// The IMU sample at the current time.
  const ImuSample& imu() const { return imu_; }
  /// The true state at the current time.
  const StateVec& truth() const { return x_; }
  /// The current time [s].
  double time_s() const { return t_s_; }

  /// Advances to the next IMU instant, producing its sample and any camera images taken
  /// on the way (queued until their arrival time).
  void Step();

  /// Removes and returns the queued camera fixes that have arrived by now.
  std::vector<DeliveredCamera> TakeArrivedCameras();

 private:
  void MakeImuSample();
  void Integrate(double dt_s);
  double NextImageTime() const;

  SensorSimParams params_;
  StateModel model_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double t_s_ = 0.0;
  StateVec x_;
  double hover_thrust_scale_;  // the truth's initial thrust scale, for the hover speed
  Eigen::Vector3d rate_true_ = Eigen::Vector3d::Zero();  // held over the interval
  RotorVec omega_true_ = RotorVec::Zero();               // held over the interval
  ImuSample imu_;
  long images_taken_ = 0;
  std::deque<DeliveredCamera> in_flight_;
};

/// x_est - x_truth with the heading difference wrapped to [-pi, pi).
StateVec StateError(const StateVec& x_est, const StateVec& x_truth);

}  // namespace hexsim::fsw::testsupport

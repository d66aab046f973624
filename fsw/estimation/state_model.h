// The EKF's process model (report Section II-C1): the state of eq. (18) plus a thrust
// scale and the accelerometer x/y biases, the input of eq. (19), the nonlinear prediction of eq. (11), (13), (14), (20)
// with the gyros corrected by the bias states and the thrust of eq. (11) multiplied by
// the thrust scale, its analytic Jacobians, the covariance prediction of eq. (17)
// integrated over sub-steps, and the exact step of the motor lag of eq. (15).
#pragma once

#include <Eigen/Core>

#include "fsw/estimation/estimator_params.h"

namespace hexsim::fsw {

/// Number of states: the twelve of eq. (18), the thrust scale and two accelerometer biases.
inline constexpr int kStateDim = 15;
/// State eq. (18): [n e d] NED position [m], [u v w] body FRD velocity [m/s],
/// [phi theta psi] ZYX Euler angles of FRD w.r.t. NED [rad], [bx by bz] gyro biases
/// [rad/s]; then the thrust scale s [1]: the vehicle's thrust per omega^2 per mass is
/// s k_F / m (1 when the vehicle is the one configured; it absorbs a mass or propeller
/// difference and the thrust lost as the battery sags, as PX4's hover-thrust estimate does);
/// then the accelerometer biases [ax ay] body x/y [m/s^2], added to the predetermined
/// alpha_x, alpha_y of eq. (21) (random walks, as PX4 EKF2's delta-velocity biases: the
/// rotor-drag term is small, so an accelerometer error left out of the model reads as a
/// large velocity once the camera is gone; docs/estimator.md).
using StateVec = Eigen::Matrix<double, kStateDim, 1>;
/// State covariance.
using StateCov = Eigen::Matrix<double, kStateDim, kStateDim>;
/// Input eq. (19): gyros [p q r] FRD [rad/s] and six motor values [motor units].
using InputVec = Eigen::Matrix<double, 9, 1>;
/// Rotor speeds omega_1..omega_6 in motor units.
using RotorVec = Eigen::Matrix<double, 6, 1>;
/// df/dx.
using JacobianA = Eigen::Matrix<double, kStateDim, kStateDim>;
/// df/du (motor columns: with respect to the rotor speeds omega used by the model).
using JacobianB = Eigen::Matrix<double, kStateDim, 9>;

/// Indices into StateVec.
enum StateIndex : int {
  kN = 0, kE, kD, kU, kV, kW, kPhi, kTheta, kPsi, kBx, kBy, kBz, kThrustScale,
  kAccBiasX, kAccBiasY,
};
/// The last state the process model's derivative depends on: the accelerometer biases
/// enter the measurement only, so A = df/dx is zero in their columns (and rows).
inline constexpr int kLastDynamicState = kThrustScale;
/// Indices into InputVec.
enum InputIndex : int { kP = 0, kQ, kR, kM1 };

/// The state of the configured vehicle at rest at the NED origin, level, heading
/// north, no gyro or accelerometer bias: every state 0 but the thrust scale, which is 1.
StateVec ConfiguredVehicleAtRest();

/// Wraps an angle to [-pi, pi); `angle_rad` must be finite.
double WrapPi(double angle_rad);

/// The rotor speeds `h_s` seconds after `omega` under the first-order motor lag of
/// eq. (15), omega_dot = k_m (omega_des - omega), with the setpoints `omega_des` held over
/// the interval: the exact solution omega_des + (omega - omega_des) e^{-k_m h}, so h = 0
/// leaves `omega` and a long interval reaches `omega_des` (motor units throughout).
/// The one discretisation of eq. (15), for the EKF's prediction and for the flight
/// software's thrust at the speeds the motors have reached. Preconditions: `k_m_per_s`
/// > 0 and `h_s` >= 0, both finite.
RotorVec RotorSpeedsAfterLag(const RotorVec& omega, const RotorVec& omega_des, double k_m_per_s,
                             double h_s);

/// The continuous process model f(x, u) and its Jacobians, eq. (11), (13), (14), (20),
/// with the thrust term of eq. (11) multiplied by the thrust-scale state, which (like the
/// biases of eq. (20) and the accelerometer biases) is constant in the model and moves
/// only by its process noise.
/// Pure functions of const parameters; the motor-lag state lives with the caller.
class StateModel {
 public:
  /// Keeps a copy of `params`; precondition: they passed ValidateEstimatorParams.
  explicit StateModel(const EstimatorParams& params);

  /// x_dot = f(x, w_meas, omega): `w_meas_body_rad_s` are the raw gyros (the bias states
  /// are subtracted here), `omega` the rotor speeds in motor units.
  StateVec Derivative(const StateVec& x, const Eigen::Vector3d& w_meas_body_rad_s,
                      const RotorVec& omega) const;

  /// Analytic A = df/dx and B = df/d[p q r omega_1..6] at (x, w_meas, omega).
  void Jacobians(const StateVec& x, const Eigen::Vector3d& w_meas_body_rad_s,
                 const RotorVec& omega, JacobianA* A, JacobianB* B) const;

  /// Rotor speeds at the start of an interval when `omega_lag` is the lag state and
  /// `motors` the setpoints: `motors` themselves for kSetpointIsSpeed, else `omega_lag`.
  RotorVec RotorSpeeds(const RotorVec& omega_lag, const RotorVec& motors) const;

  /// Predicts (x, P, omega_lag) over `dt_s` >= 0 with input `u` held, in `substeps` >= 1
  /// Euler steps of x += h f and eq. (17) P += h (A P + P A^T + B G B^T + Q); the motor lag
  /// (eq. (15)) is stepped exactly per sub-step by RotorSpeedsAfterLag (for
  /// kSetpointIsSpeed `omega_lag` becomes the setpoints). psi stays wrapped to [-pi, pi) and P
  /// symmetric. With P null only x and omega_lag are predicted (the same x).
  void Predict(double dt_s, int substeps, const InputVec& u, StateVec* x, StateCov* P,
               RotorVec* omega_lag) const;

  /// The parameters in use.
  const EstimatorParams& params() const { return params_; }

 private:
  EstimatorParams params_;
  Eigen::Matrix<double, 9, 1> G_psd_;
  StateVec Q_psd_;
};

}  // namespace hexsim::fsw

// The EKF's measurement models (report Section II-C2 and II-C3) and the gated
// Joseph-form Kalman update they share.
#pragma once

#include <Eigen/Core>

#include "fsw/estimation/estimator_params.h"
#include "fsw/estimation/state_model.h"

namespace hexsim::fsw {

/// One linearised measurement of dimension M: innovation y = z - h(x), Jacobian H = dh/dx
/// and the diagonal noise variances R.
template <int M>
struct Linearized {
  Eigen::Matrix<double, M, 1> innovation;  ///< z - h(x), angles wrapped
  Eigen::Matrix<double, M, kStateDim> H;         ///< dh/dx at x
  Eigen::Matrix<double, M, 1> R_var;       ///< measurement noise variances (diagonal R)
};

/// What a Kalman update did.
enum class UpdateResult {
  kFused,     ///< applied
  kGated,     ///< rejected: Mahalanobis distance above the chi-square gate
  kSingular,  ///< rejected: innovation covariance not positive definite (numerical)
};

/// Applies the EKF update with measurement `m` to (x, P): S = H P H^T + R, gate on
/// y^T S^-1 y > `gate_chi2` (gate_chi2 <= 0 disables), K = P H^T S^-1, x += K y, and the
/// Joseph form P = (I - K H) P (I - K H)^T + K R K^T, symmetrised. Writes the squared
/// Mahalanobis distance to `*nis` (may be null). psi stays wrapped. Leaves x and P
/// untouched unless the result is kFused. Instantiated for M = 2, 3 and 4.
template <int M>
UpdateResult KalmanUpdate(const Linearized<M>& m, double gate_chi2, StateVec* x, StateCov* P,
                          double* nis);

/// Rotor-drag accelerometer model, eq. (21)-(22): predicted body x/y specific force
/// [-lambda1_x/m (sum omega) u + alpha_x + ax, -lambda1_y/m (sum omega) v + alpha_y + ay]
/// (alpha: the predetermined biases, ax, ay: the bias states), linearised
/// at (x, omega) against the measured x/y specific force `f_body_m_s2` [m/s^2, FRD].
Linearized<2> LinearizeRotorDragAccel(const EstimatorParams& params, const StateVec& x,
                                      const RotorVec& omega,
                                      const Eigen::Vector3d& f_body_m_s2);

/// The rotor-drag model of LinearizeRotorDragAccel with the body z axis added: in the
/// air the z accelerometer measures the thrust per mass, -s k_F (sum omega^2) / m, with s
/// the thrust-scale state; this row is what makes s observable without waiting for the
/// camera to see the position drift. Only for a vehicle off the floor (on it, the floor
/// carries part of the weight and z reads about -g whatever the thrust).
Linearized<3> LinearizeRotorDragThrustAccel(const EstimatorParams& params, const StateVec& x,
                                            const RotorVec& omega,
                                            const Eigen::Vector3d& f_body_m_s2);

/// Traditional accelerometer model (AccelModel::kTraditional): zero linear acceleration,
/// so f_body = (g sin theta + alpha_x + ax, -g cos theta sin phi + alpha_y + ay,
/// -g cos theta cos phi),
/// linearised at x against the measured three-axis `f_body_m_s2` [m/s^2, FRD].
Linearized<3> LinearizeGravityAccel(const EstimatorParams& params, const StateVec& x,
                                    const Eigen::Vector3d& f_body_m_s2);

/// Camera measurement eq. (23): h_cam(x) = [n e d psi], the heading innovation wrapped
/// to [-pi, pi).
Linearized<4> LinearizeCamera(const StateVec& x, const Eigen::Vector3d& p_ned_m,
                              double psi_rad, const Eigen::Vector4d& R_cam_var);

}  // namespace hexsim::fsw

#include "fsw/estimation/measurement_models.h"

#include <cmath>

#include <Eigen/Cholesky>

namespace hexsim::fsw {

template <int M>
UpdateResult KalmanUpdate(const Linearized<M>& m, double gate_chi2, StateVec* x_io,
                          StateCov* P_io, double* nis) {
  StateVec& x = *x_io;
  StateCov& P = *P_io;
  using MatM = Eigen::Matrix<double, M, M>;
  using MatNM = Eigen::Matrix<double, kStateDim, M>;

  // Innovation covariance S = H P H^T + R.
  // Every product below is small and fixed-size: lazyProduct keeps Eigen off its blocked
  // GEMM path, which costs several times more at these sizes.
  const MatNM PHt = P.lazyProduct(m.H.transpose());
  MatM S = m.H.lazyProduct(PHt);
  S.diagonal() += m.R_var;
  const Eigen::LLT<MatM> llt(S);
  if (llt.info() != Eigen::Success) return UpdateResult::kSingular;

  // Chi-square gate on the squared Mahalanobis distance y^T S^-1 y.
  const double d2 = m.innovation.dot(llt.solve(m.innovation));
  if (nis != nullptr) *nis = d2;
  if (!std::isfinite(d2)) return UpdateResult::kSingular;
  if (gate_chi2 > 0.0 && d2 > gate_chi2) return UpdateResult::kGated;

  // Gain K = P H^T S^-1 and the state correction.
  const MatNM K = llt.solve(PHt.transpose()).transpose();
  x += K * m.innovation;
  x[kPsi] = WrapPi(x[kPsi]);

  // Joseph form, expanded so that every product is N x M:
  // (I - K H) P (I - K H)^T = Mj - (Mj H^T) K^T with Mj = P - K (H P), H P = PHt^T.
  const StateCov Mj = P - K.lazyProduct(PHt.transpose());
  const MatNM MjHt = Mj.lazyProduct(m.H.transpose());
  const MatNM KR = K * m.R_var.asDiagonal();
  P = Mj - MjHt.lazyProduct(K.transpose()) + KR.lazyProduct(K.transpose());
  P = 0.5 * (P + P.transpose()).eval();
  return UpdateResult::kFused;
}

template UpdateResult KalmanUpdate<2>(const Linearized<2>&, double, StateVec*, StateCov*,
                                      double*);
template UpdateResult KalmanUpdate<3>(const Linearized<3>&, double, StateVec*, StateCov*,
                                      double*);
template UpdateResult KalmanUpdate<4>(const Linearized<4>&, double, StateVec*, StateCov*,
                                      double*);

Linearized<2> LinearizeRotorDragAccel(const EstimatorParams& params, const StateVec& x,
                                      const RotorVec& omega,
                                      const Eigen::Vector3d& f_body_m_s2) {
  // Eq. (22), plus the predetermined biases of eq. (21) and the bias states.
  const double sum_omega = omega.sum();
  const double cx = -params.lambda1_x_N_per_unit_m_s / params.mass_kg * sum_omega;
  const double cy = -params.lambda1_y_N_per_unit_m_s / params.mass_kg * sum_omega;
  Linearized<2> m;
  m.innovation << f_body_m_s2[0] - (cx * x[kU] + params.alpha_x_m_s2 + x[kAccBiasX]),
      f_body_m_s2[1] - (cy * x[kV] + params.alpha_y_m_s2 + x[kAccBiasY]);
  m.H.setZero();
  m.H(0, kU) = cx;
  m.H(1, kV) = cy;
  m.H(0, kAccBiasX) = 1.0;
  m.H(1, kAccBiasY) = 1.0;
  m.R_var = params.R_acc_var_m2_s4.head<2>();
  return m;
}

Linearized<3> LinearizeRotorDragThrustAccel(const EstimatorParams& params, const StateVec& x,
                                            const RotorVec& omega,
                                            const Eigen::Vector3d& f_body_m_s2) {
  const Linearized<2> xy = LinearizeRotorDragAccel(params, x, omega, f_body_m_s2);
  // Thrust of eq. (1) scaled by s, per mass, along body -z.
  const double thrust_per_scale_m_s2 = params.k_F_N_per_unit2 / params.mass_kg * omega.squaredNorm();
  Linearized<3> m;
  m.innovation << xy.innovation, f_body_m_s2[2] + x[kThrustScale] * thrust_per_scale_m_s2;
  m.H.setZero();
  m.H.topRows<2>() = xy.H;
  m.H(2, kThrustScale) = -thrust_per_scale_m_s2;
  m.R_var << xy.R_var, params.R_acc_var_m2_s4[2];
  return m;
}

Linearized<3> LinearizeGravityAccel(const EstimatorParams& params, const StateVec& x,
                                    const Eigen::Vector3d& f_body_m_s2) {
  // Rotated gravity with zero linear acceleration: f_body = -R_body_ned [0 0 g].
  const double g = params.gravity_m_s2;
  const double sphi = std::sin(x[kPhi]), cphi = std::cos(x[kPhi]);
  const double sth = std::sin(x[kTheta]), cth = std::cos(x[kTheta]);
  const Eigen::Vector3d h(g * sth + params.alpha_x_m_s2 + x[kAccBiasX],
                          -g * cth * sphi + params.alpha_y_m_s2 + x[kAccBiasY], -g * cth * cphi);
  Linearized<3> m;
  m.innovation = f_body_m_s2 - h;
  m.H.setZero();
  m.H(0, kTheta) = g * cth;
  m.H(1, kPhi) = -g * cth * cphi;
  m.H(1, kTheta) = g * sth * sphi;
  m.H(2, kPhi) = g * cth * sphi;
  m.H(2, kTheta) = g * sth * cphi;
  m.H(0, kAccBiasX) = 1.0;
  m.H(1, kAccBiasY) = 1.0;
  m.R_var = params.R_acc_var_m2_s4;
  return m;
}

Linearized<4> LinearizeCamera(const StateVec& x, const Eigen::Vector3d& p_ned_m,
                              double psi_rad, const Eigen::Vector4d& R_cam_var) {
  // Eq. (23): position and heading observed directly.
  Linearized<4> m;
  m.innovation.head<3>() = p_ned_m - x.segment<3>(kN);
  m.innovation[3] = WrapPi(psi_rad - x[kPsi]);
  m.H.setZero();
  m.H(0, kN) = 1.0;
  m.H(1, kE) = 1.0;
  m.H(2, kD) = 1.0;
  m.H(3, kPsi) = 1.0;
  m.R_var = R_cam_var;
  return m;
}

}  // namespace hexsim::fsw

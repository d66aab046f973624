#include "fsw/estimation/state_model.h"

#include <cmath>

#include "bridge/wire/constants.h"

namespace hexsim::fsw {
namespace {

// Quantities shared by f, A and B at one (x, u): bias-corrected rates, trig of the
// Euler angles, rotor sums.
struct Point {
  double u, v, w, p, q, r;
  double sphi, cphi, sth, cth, tth, spsi, cpsi;
  double sum_omega, sum_omega2;
  double thrust_scale;
};

Point MakePoint(const StateVec& x, const Eigen::Vector3d& w_meas, const RotorVec& omega) {
  Point pt;
  pt.u = x[kU];
  pt.v = x[kV];
  pt.w = x[kW];
  // Gyros minus the bias states (report Section II-C1).
  pt.p = w_meas[0] - x[kBx];
  pt.q = w_meas[1] - x[kBy];
  pt.r = w_meas[2] - x[kBz];
  pt.sphi = std::sin(x[kPhi]);
  pt.cphi = std::cos(x[kPhi]);
  pt.sth = std::sin(x[kTheta]);
  pt.cth = std::cos(x[kTheta]);
  pt.tth = pt.sth / pt.cth;
  pt.spsi = std::sin(x[kPsi]);
  pt.cpsi = std::cos(x[kPsi]);
  pt.sum_omega = omega.sum();
  pt.sum_omega2 = omega.squaredNorm();
  pt.thrust_scale = x[kThrustScale];
  return pt;
}

// Eq. (14): body-to-NED rotation.
Eigen::Matrix3d RotationNedBody(const Point& t) {
  Eigen::Matrix3d R;
  R << t.cth * t.cpsi, t.sphi * t.sth * t.cpsi - t.cphi * t.spsi,
      t.cphi * t.sth * t.cpsi + t.sphi * t.spsi,  //
      t.cth * t.spsi, t.sphi * t.sth * t.spsi + t.cphi * t.cpsi,
      t.cphi * t.sth * t.spsi - t.sphi * t.cpsi,  //
      -t.sth, t.sphi * t.cth, t.cphi * t.cth;
  return R;
}

// f(x, u) at the point `t`, eq. (11), (13), (14), (20).
StateVec DerivativeAt(const EstimatorParams& params, const Point& t) {
  const double m = params.mass_kg;
  const double g = params.gravity_m_s2;
  StateVec f;
  // Eq. (14): position kinematics.
  f.segment<3>(kN) = RotationNedBody(t) * Eigen::Vector3d(t.u, t.v, t.w);
  // Eq. (11): translational dynamics with rotor drag and thrust.
  f[kU] = t.r * t.v - t.q * t.w - g * t.sth -
          params.lambda1_x_N_per_unit_m_s / m * t.sum_omega * t.u;
  f[kV] = t.p * t.w - t.r * t.u + g * t.sphi * t.cth -
          params.lambda1_y_N_per_unit_m_s / m * t.sum_omega * t.v;
  f[kW] = t.q * t.u - t.p * t.v + g * t.cphi * t.cth -
          t.thrust_scale * params.k_F_N_per_unit2 / m * t.sum_omega2;
  // Eq. (13): Euler-angle kinematics.
  f[kPhi] = t.p + (t.sphi * t.q + t.cphi * t.r) * t.tth;
  f[kTheta] = t.cphi * t.q - t.sphi * t.r;
  f[kPsi] = (t.sphi * t.q + t.cphi * t.r) / t.cth;
  // Eq. (20): constant gyro biases; the thrust scale and accelerometer biases too.
  f.segment<3>(kBx).setZero();
  f[kThrustScale] = 0.0;
  f[kAccBiasX] = 0.0;
  f[kAccBiasY] = 0.0;
  return f;
}

// A and B at the point `t` with rotor speeds `omega`, written into matrices that are
// zero outside the structural nonzeros (the same entries are written every time).
void JacobiansAt(const EstimatorParams& params, const Point& t, const RotorVec& omega,
                 JacobianA* A_out, JacobianB* B_out) {
  const double m = params.mass_kg;
  const double g = params.gravity_m_s2;
  const double kx = params.lambda1_x_N_per_unit_m_s / m;
  const double ky = params.lambda1_y_N_per_unit_m_s / m;
  // Every entry outside the structural zeros is written below: the caller zeroes A and
  // B once, and a loop may reuse them.
  JacobianA& A = *A_out;
  JacobianB& B = *B_out;

  // Position rows, eq. (14): d(R v)/dv = R and the derivatives of R in phi, theta, psi.
  const Eigen::Vector3d vb(t.u, t.v, t.w);
  A.block<3, 3>(kN, kU) = RotationNedBody(t);
  Eigen::Matrix3d dR;
  dR << 0, t.cphi * t.sth * t.cpsi + t.sphi * t.spsi, -t.sphi * t.sth * t.cpsi + t.cphi * t.spsi,
      0, t.cphi * t.sth * t.spsi - t.sphi * t.cpsi, -t.sphi * t.sth * t.spsi - t.cphi * t.cpsi,
      0, t.cphi * t.cth, -t.sphi * t.cth;
  A.block<3, 1>(kN, kPhi) = dR * vb;
  dR << -t.sth * t.cpsi, t.sphi * t.cth * t.cpsi, t.cphi * t.cth * t.cpsi,  //
      -t.sth * t.spsi, t.sphi * t.cth * t.spsi, t.cphi * t.cth * t.spsi,    //
      -t.cth, -t.sphi * t.sth, -t.cphi * t.sth;
  A.block<3, 1>(kN, kTheta) = dR * vb;
  dR << -t.cth * t.spsi, -t.sphi * t.sth * t.spsi - t.cphi * t.cpsi,
      -t.cphi * t.sth * t.spsi + t.sphi * t.cpsi,  //
      t.cth * t.cpsi, t.sphi * t.sth * t.cpsi - t.cphi * t.spsi,
      t.cphi * t.sth * t.cpsi + t.sphi * t.spsi,  //
      0, 0, 0;
  A.block<3, 1>(kN, kPsi) = dR * vb;

  // Velocity rows, eq. (11); p = p_meas - bx etc., so d/db = -d/d(rate).
  A(kU, kU) = -kx * t.sum_omega;
  A(kU, kV) = t.r;
  A(kU, kW) = -t.q;
  A(kU, kTheta) = -g * t.cth;
  A(kU, kBy) = t.w;
  A(kU, kBz) = -t.v;
  A(kV, kU) = -t.r;
  A(kV, kV) = -ky * t.sum_omega;
  A(kV, kW) = t.p;
  A(kV, kPhi) = g * t.cphi * t.cth;
  A(kV, kTheta) = -g * t.sphi * t.sth;
  A(kV, kBx) = -t.w;
  A(kV, kBz) = t.u;
  A(kW, kU) = t.q;
  A(kW, kV) = -t.p;
  A(kW, kPhi) = -g * t.sphi * t.cth;
  A(kW, kTheta) = -g * t.cphi * t.sth;
  A(kW, kBx) = t.v;
  A(kW, kBy) = -t.u;
  A(kW, kThrustScale) = -params.k_F_N_per_unit2 / m * t.sum_omega2;

  // Euler-angle rows, eq. (13).
  const double qs_rc = t.sphi * t.q + t.cphi * t.r;  // q sin(phi) + r cos(phi)
  const double qc_rs = t.cphi * t.q - t.sphi * t.r;  // q cos(phi) - r sin(phi)
  const double inv_c2 = 1.0 / (t.cth * t.cth);
  A(kPhi, kPhi) = qc_rs * t.tth;
  A(kPhi, kTheta) = qs_rc * inv_c2;
  A(kPhi, kBx) = -1.0;
  A(kPhi, kBy) = -t.sphi * t.tth;
  A(kPhi, kBz) = -t.cphi * t.tth;
  A(kTheta, kPhi) = -qs_rc;
  A(kTheta, kBy) = -t.cphi;
  A(kTheta, kBz) = t.sphi;
  A(kPsi, kPhi) = qc_rs / t.cth;
  A(kPsi, kTheta) = qs_rc * t.sth * inv_c2;
  A(kPsi, kBy) = -t.sphi / t.cth;
  A(kPsi, kBz) = -t.cphi / t.cth;

  // Input columns: the gyros enter exactly opposite to the biases...
  B.block<kStateDim, 3>(0, kP) = -A.block<kStateDim, 3>(0, kBx);
  // ...and the rotor speeds through the drag and thrust terms of eq. (11).
  for (int i = 0; i < 6; ++i) {
    B(kU, kM1 + i) = -kx * t.u;
    B(kV, kM1 + i) = -ky * t.v;
    B(kW, kM1 + i) = -2.0 * t.thrust_scale * params.k_F_N_per_unit2 / m * omega[i];
  }
}

}  // namespace

StateVec ConfiguredVehicleAtRest() {
  StateVec x = StateVec::Zero();
  x[kThrustScale] = 1.0;
  return x;
}

double WrapPi(double angle_rad) {
  const double two_pi = 2.0 * kPi;
  double wrapped = angle_rad - two_pi * std::floor((angle_rad + kPi) / two_pi);
  // Rounding can land exactly on +pi; the range is half open.
  if (wrapped >= kPi) wrapped -= two_pi;
  if (wrapped < -kPi) wrapped += two_pi;
  return wrapped;
}

// Eq. (15) solved over the interval with `omega_des` constant.
RotorVec RotorSpeedsAfterLag(const RotorVec& omega, const RotorVec& omega_des, double k_m_per_s,
                             double h_s) {
  return omega_des + (omega - omega_des) * std::exp(-k_m_per_s * h_s);
}

StateModel::StateModel(const EstimatorParams& params)
    : params_(params), G_psd_(params.G_diag_psd), Q_psd_(params.Q_diag_psd) {}

RotorVec StateModel::RotorSpeeds(const RotorVec& omega_lag, const RotorVec& motors) const {
  return params_.motor_model == MotorModel::kFirstOrderLag ? omega_lag : motors;
}

StateVec StateModel::Derivative(const StateVec& x, const Eigen::Vector3d& w_meas,
                                const RotorVec& omega) const {
  return DerivativeAt(params_, MakePoint(x, w_meas, omega));
}

void StateModel::Jacobians(const StateVec& x, const Eigen::Vector3d& w_meas,
                           const RotorVec& omega, JacobianA* A_out,
                           JacobianB* B_out) const {
  A_out->setZero();
  B_out->setZero();
  JacobiansAt(params_, MakePoint(x, w_meas, omega), omega, A_out, B_out);
}

void StateModel::Predict(double dt_s, int substeps, const InputVec& u, StateVec* x_io,
                         StateCov* P_io, RotorVec* omega_lag_io) const {
  StateVec& x = *x_io;
  RotorVec& omega_lag = *omega_lag_io;
  const Eigen::Vector3d w_meas = u.head<3>();
  const RotorVec motors = u.tail<6>();
  const double h = dt_s / substeps;
  const bool lag = params_.motor_model == MotorModel::kFirstOrderLag;
  if (!lag) omega_lag = motors;

  JacobianA A = JacobianA::Zero();  // JacobiansAt writes the same entries every time
  JacobianB B = JacobianB::Zero();
  for (int s = 0; s < substeps; ++s) {
    const RotorVec omega = lag ? omega_lag : motors;
    // Euler step of the state with f and A, B at the sub-step start (one point: the
    // trigonometry is shared).
    const Point t = MakePoint(x, w_meas, omega);
    const StateVec f = DerivativeAt(params_, t);
    x += h * f;

    // Eq. (17): P += h (A P + P A^T + B G B^T + Q). A is zero outside rows 0-8 and
    // columns 3 to kLastDynamicState, and B outside rows 3-8, so only those blocks are
    // multiplied. A P is formed as (P A^T) with P symmetric: column i is the sum of a_ik
    // times column k of P, contiguous state vectors, over the nonzero a_ik only (about
    // 55 % of the block).
    if (P_io != nullptr) {
      JacobiansAt(params_, t, omega, &A, &B);
      StateCov& P = *P_io;
      Eigen::Matrix<double, kStateDim, 9> PAt;
      for (int i = 0; i < 9; ++i) {
        StateVec column = StateVec::Zero();  // summed in registers, stored once
        for (int k = 0; k <= kLastDynamicState - kU; ++k) {
          const double a = A(i, kU + k);
          if (a != 0.0) column += a * P.col(kU + k);
        }
        PAt.col(i) = column;
      }
      const Eigen::Matrix<double, 6, 9> BsG = B.block<6, 9>(kU, 0) * G_psd_.asDiagonal();
      const Eigen::Matrix<double, 6, 6> BGBt = BsG.lazyProduct(B.block<6, 9>(kU, 0).transpose());
      P.topRows<9>() += h * PAt.transpose();
      P.leftCols<9>() += h * PAt;
      P.block<6, 6>(kU, kU) += h * BGBt;
      P.diagonal() += h * Q_psd_;
    }

    // Eq. (15), exact for a held setpoint over the sub-step.
    if (lag) omega_lag = RotorSpeedsAfterLag(omega_lag, motors, params_.k_m_per_s, h);
  }
  x[kPsi] = WrapPi(x[kPsi]);
  if (P_io != nullptr) *P_io = 0.5 * (*P_io + P_io->transpose()).eval();
}

}  // namespace hexsim::fsw

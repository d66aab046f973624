#include "fsw/estimation/measurement_models.h"

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "bridge/wire/constants.h"

namespace hexsim::fsw {
namespace {

StateVec RandomState(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  StateVec x;
  for (int i = 0; i < kStateDim; ++i) x[i] = U(rng);
  x.segment<2>(kPhi) *= 0.6;
  x[kPsi] *= kPi;
  return x;
}

StateCov RandomCovariance(std::mt19937_64& rng) {
  std::normal_distribution<double> N(0.0, 0.1);
  StateCov L;
  for (int i = 0; i < L.size(); ++i) L(i) = N(rng);
  return L * L.transpose() + StateCov::Identity() * 1e-3;
}

// Numerical dh/dx from innovations: y(x) = z - h(x), so H = -dy/dx.
template <typename F>
Eigen::MatrixXd NumericH(F innovation_of, const StateVec& x, int rows) {
  Eigen::MatrixXd H(rows, kStateDim);
  const double h = 1e-6;
  for (int j = 0; j < kStateDim; ++j) {
    StateVec xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    H.col(j) = -(innovation_of(xp) - innovation_of(xm)) / (2 * h);
  }
  return H;
}

TEST(RotorDragAccel, MatchesEq22AndItsJacobian) {
  // GIVEN a state with body velocity and accelerometer-bias states, hover rotors and
  // predetermined biases alpha
  EstimatorParams p;
  p.lambda1_y_N_per_unit_m_s = 0.00012;
  p.alpha_x_m_s2 = 0.05;
  p.alpha_y_m_s2 = -0.03;
  std::mt19937_64 rng(3);
  const StateVec x = RandomState(rng);
  const RotorVec omega = RotorVec::Constant(139.0);
  const Eigen::Vector3d z(0.1, -0.2, -9.8);
  // WHEN linearised
  const Linearized<2> m = LinearizeRotorDragAccel(p, x, omega, z);
  // THEN the innovation is z - (-lambda1/m sum(omega) [u v] + alpha + [ax ay]), eq. (21)-(22)
  ASSERT_NE(x[kAccBiasX], 0.0);
  EXPECT_NEAR(m.innovation[0], 0.1 - (-0.0001 / 2.0 * 834.0 * x[kU] + 0.05 + x[kAccBiasX]), 1e-12);
  EXPECT_NEAR(m.innovation[1], -0.2 - (-0.00012 / 2.0 * 834.0 * x[kV] - 0.03 + x[kAccBiasY]), 1e-12);
  // AND the bias states enter with unit gain
  EXPECT_EQ(m.H(0, kAccBiasX), 1.0);
  EXPECT_EQ(m.H(1, kAccBiasY), 1.0);
  // AND H matches numerical differentiation
  const Eigen::MatrixXd Hn = NumericH(
      [&](const StateVec& xx) -> Eigen::VectorXd {
        return LinearizeRotorDragAccel(p, xx, omega, z).innovation;
      },
      x, 2);
  EXPECT_LT((m.H - Hn).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_EQ(m.R_var, p.R_acc_var_m2_s4.head<2>());
}

TEST(RotorDragThrustAccel, ZRowIsTheScaledThrustPerMassAndXyRowsAreEq22) {
  // GIVEN random states (thrust scale 0.5..1.5) and unequal rotors
  EstimatorParams p;
  p.lambda1_y_N_per_unit_m_s = 0.00012;
  p.alpha_x_m_s2 = 0.05;
  p.alpha_y_m_s2 = -0.03;
  p.R_acc_var_m2_s4 << 0.05, 0.06, 0.07;
  std::mt19937_64 rng(6);
  RotorVec omega;
  omega << 130, 135, 140, 145, 150, 155;
  const double sum_omega2 = omega.squaredNorm();  // 122375
  const Eigen::Vector3d z(0.1, -0.2, -9.3);
  for (int trial = 0; trial < 20; ++trial) {
    StateVec x = RandomState(rng);
    x[kThrustScale] = 1.0 + 0.5 * x[kThrustScale];
    // WHEN linearised with the z row and without it
    const Linearized<3> m = LinearizeRotorDragThrustAccel(p, x, omega, z);
    const Linearized<2> xy = LinearizeRotorDragAccel(p, x, omega, z);
    // THEN rows 0-1 are the rotor-drag model's
    EXPECT_EQ(m.innovation.head<2>(), xy.innovation);
    EXPECT_EQ(m.H.topRows<2>(), xy.H);
    EXPECT_EQ(m.R_var.head<2>(), xy.R_var);
    // AND the z innovation is z - (-s k_F sum(omega^2) / m), by hand, with variance R[2]
    EXPECT_NEAR(m.innovation[2], -9.3 + x[kThrustScale] * 0.00017 / 2.0 * sum_omega2, 1e-12);
    EXPECT_EQ(m.R_var[2], 0.07);
    // AND H row 2 is -k_F sum(omega^2) / m in the s column, zero elsewhere
    EXPECT_NEAR(m.H(2, kThrustScale), -0.00017 / 2.0 * sum_omega2, 1e-12);
    Eigen::RowVectorXd rest = m.H.row(2);
    rest[kThrustScale] = 0.0;
    EXPECT_EQ(rest, Eigen::RowVectorXd::Zero(kStateDim));
    // AND H matches numerical differentiation of the innovation
    const Eigen::MatrixXd Hn = NumericH(
        [&](const StateVec& xx) -> Eigen::VectorXd {
          return LinearizeRotorDragThrustAccel(p, xx, omega, z).innovation;
        },
        x, 3);
    ASSERT_LT((m.H - Hn).cwiseAbs().maxCoeff(), 1e-7) << "trial " << trial;
  }
}

TEST(GravityAccel, MatchesRotatedGravityAndItsJacobian) {
  // GIVEN random attitudes
  EstimatorParams p;
  std::mt19937_64 rng(4);
  for (int trial = 0; trial < 50; ++trial) {
    StateVec x = RandomState(rng);
    const Eigen::Vector3d z(0.3, 0.1, -9.7);
    // WHEN linearised
    const Linearized<3> m = LinearizeGravityAccel(p, x, z);
    // THEN h is -R_body_ned g k_i (norm g) plus the bias states on x and y, and H matches
    // numerical differentiation
    const Eigen::Vector3d h = z - m.innovation;
    const Eigen::Vector3d bias(x[kAccBiasX], x[kAccBiasY], 0.0);
    EXPECT_NEAR((h - bias).norm(), 9.81, 1e-12);
    const Eigen::MatrixXd Hn = NumericH(
        [&](const StateVec& xx) -> Eigen::VectorXd {
          return LinearizeGravityAccel(p, xx, z).innovation;
        },
        x, 3);
    ASSERT_LT((m.H - Hn).cwiseAbs().maxCoeff(), 1e-7) << "trial " << trial;
  }
}

TEST(Camera, HeadingInnovationIsWrapped) {
  // GIVEN a heading estimate just below +pi and a measurement just above -pi
  StateVec x = ConfiguredVehicleAtRest();
  x[kPsi] = kPi - 0.01;
  // WHEN linearised
  const Linearized<4> m =
      LinearizeCamera(x, Eigen::Vector3d(1, 2, 3), -kPi + 0.01, Eigen::Vector4d::Ones());
  // THEN the innovation is the short way round (+0.02 rad), and positions are direct
  EXPECT_NEAR(m.innovation[3], 0.02, 1e-12);
  EXPECT_EQ(m.innovation.head<3>(), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(m.H(0, kN) + m.H(1, kE) + m.H(2, kD) + m.H(3, kPsi), 4.0);
  EXPECT_EQ(m.H.cwiseAbs().sum(), 4.0);
}

TEST(KalmanUpdate, JosephFormEqualsStandardFormAndStaysSymmetricPositiveDefinite) {
  // GIVEN a random state, covariance and camera measurement
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    StateVec x = RandomState(rng);
    StateCov P = RandomCovariance(rng);
    const StateVec x0 = x;
    const StateCov P0 = P;
    const Linearized<4> m = LinearizeCamera(x, Eigen::Vector3d(0.1, -0.1, 0.05),
                                            x[kPsi] + 0.02, Eigen::Vector4d::Constant(0.01));
    // WHEN updated without a gate
    double nis = -1;
    ASSERT_EQ(KalmanUpdate(m, 0.0, &x, &P, &nis), UpdateResult::kFused);
    // THEN x and P equal the textbook K = P H^T S^-1, P = (I - K H) P
    const Eigen::Matrix4d S = m.H * P0 * m.H.transpose() + Eigen::Matrix4d(m.R_var.asDiagonal());
    const Eigen::Matrix<double, kStateDim, 4> K = P0 * m.H.transpose() * S.inverse();
    StateVec x_ref = x0 + K * m.innovation;
    x_ref[kPsi] = WrapPi(x_ref[kPsi]);
    const StateCov P_ref = (StateCov::Identity() - K * m.H) * P0;
    EXPECT_LT((x - x_ref).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_LT((P - P_ref).cwiseAbs().maxCoeff(), 1e-10);
    EXPECT_NEAR(nis, m.innovation.dot(S.inverse() * m.innovation), 1e-9);
    EXPECT_EQ(P, P.transpose());
    EXPECT_EQ(Eigen::LLT<StateCov>(P).info(), Eigen::Success);
  }
}

TEST(KalmanUpdate, GateRejectsOutlierAndLeavesStateUntouched) {
  // GIVEN a confident estimate and a camera fix 1 m away (sigma 0.02 m)
  StateVec x = ConfiguredVehicleAtRest();
  StateCov P = StateCov::Identity() * 1e-4;
  const Linearized<4> m = LinearizeCamera(x, Eigen::Vector3d(1.0, 0, 0), 0.0,
                                          Eigen::Vector4d::Constant(4e-4));
  const StateVec x0 = x;
  const StateCov P0 = P;
  // WHEN updated with the 4-dof p = 1e-4 gate
  double nis = 0;
  const UpdateResult r = KalmanUpdate(m, 23.5, &x, &P, &nis);
  // THEN it is gated, its distance reported, and nothing changed
  EXPECT_EQ(r, UpdateResult::kGated);
  EXPECT_NEAR(nis, 1.0 / 5e-4, 1e-6);
  EXPECT_EQ(x, x0);
  EXPECT_EQ(P, P0);
  // AND with the gate disabled the same measurement is fused
  EXPECT_EQ(KalmanUpdate(m, 0.0, &x, &P, nullptr), UpdateResult::kFused);
  EXPECT_NEAR(x[kN], 0.2, 1e-12);
}

}  // namespace
}  // namespace hexsim::fsw

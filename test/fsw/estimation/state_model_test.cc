#include "fsw/estimation/state_model.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "bridge/wire/constants.h"

namespace hexsim::fsw {
namespace {

struct Point {
  StateVec x;
  Eigen::Vector3d w;
  RotorVec omega;
};

// A random but physically plausible linearisation point.
Point RandomPoint(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Point pt;
  for (int i = 0; i < kStateDim; ++i) pt.x[i] = U(rng);
  pt.x.segment<3>(kU) *= 2.0;           // m/s
  pt.x.segment<2>(kPhi) *= 0.6;         // roll, pitch within +-0.6 rad
  pt.x[kPsi] *= kPi;
  pt.x.segment<3>(kBx) *= 0.05;         // rad/s
  pt.x[kThrustScale] = 1.0 + 0.5 * pt.x[kThrustScale];  // 0.5..1.5, off the configured 1
  for (int i = 0; i < 3; ++i) pt.w[i] = 1.5 * U(rng);
  for (int i = 0; i < 6; ++i) pt.omega[i] = 139.0 + 40.0 * U(rng);
  return pt;
}

// Central differences of Derivative in each state and input entry.
void NumericJacobians(const StateModel& model, const Point& pt, JacobianA* A, JacobianB* B) {
  const double h = 1e-6;
  for (int j = 0; j < kStateDim; ++j) {
    StateVec xp = pt.x, xm = pt.x;
    xp[j] += h;
    xm[j] -= h;
    A->col(j) = (model.Derivative(xp, pt.w, pt.omega) - model.Derivative(xm, pt.w, pt.omega)) /
                (2 * h);
  }
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d wp = pt.w, wm = pt.w;
    wp[j] += h;
    wm[j] -= h;
    B->col(j) =
        (model.Derivative(pt.x, wp, pt.omega) - model.Derivative(pt.x, wm, pt.omega)) / (2 * h);
  }
  for (int j = 0; j < 6; ++j) {
    RotorVec op = pt.omega, om = pt.omega;
    op[j] += h;
    om[j] -= h;
    B->col(3 + j) = (model.Derivative(pt.x, pt.w, op) - model.Derivative(pt.x, pt.w, om)) / (2 * h);
  }
}

TEST(WrapPi, MapsIntoHalfOpenRange) {
  // GIVEN angles around and far outside [-pi, pi)
  // THEN they wrap to the same direction inside the half-open range
  EXPECT_NEAR(WrapPi(0.3), 0.3, 1e-15);
  EXPECT_NEAR(WrapPi(kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(WrapPi(-kPi - 0.1), kPi - 0.1, 1e-12);
  EXPECT_NEAR(WrapPi(7 * kPi + 0.2), -kPi + 0.2, 1e-12);
  EXPECT_DOUBLE_EQ(WrapPi(kPi), -kPi);
  EXPECT_DOUBLE_EQ(WrapPi(-kPi), -kPi);
}

TEST(StateModel, AnalyticJacobiansMatchNumericalDifferentiation) {
  // GIVEN 200 random states, gyro readings and rotor speeds, with different drag in x, y
  EstimatorParams params;
  params.lambda1_y_N_per_unit_m_s = 0.00013;
  const StateModel model(params);
  std::mt19937_64 rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    const Point pt = RandomPoint(rng);
    // WHEN A and B are computed analytically and by central differences
    JacobianA A, An;
    JacobianB B, Bn;
    model.Jacobians(pt.x, pt.w, pt.omega, &A, &B);
    NumericJacobians(model, pt, &An, &Bn);
    // THEN they agree entry by entry
    for (int r = 0; r < kStateDim; ++r) {
      for (int c = 0; c < kStateDim; ++c) {
        ASSERT_NEAR(A(r, c), An(r, c), 1e-6 * (1.0 + std::abs(An(r, c))))
            << "A(" << r << "," << c << ") trial " << trial;
      }
      for (int c = 0; c < 9; ++c) {
        ASSERT_NEAR(B(r, c), Bn(r, c), 1e-6 * (1.0 + std::abs(Bn(r, c))))
            << "B(" << r << "," << c << ") trial " << trial;
      }
    }
  }
}

TEST(StateModel, DerivativeMatchesReportEquationsAtAKnownPoint) {
  // GIVEN a level vehicle moving forward at 2 m/s with a pure yaw rate
  EstimatorParams params;
  const StateModel model(params);
  StateVec x = ConfiguredVehicleAtRest();
  x[kU] = 2.0;
  x[kPsi] = kPi / 2;  // heading east
  x[kBz] = 0.1;
  const Eigen::Vector3d w(0.0, 0.0, 0.6);
  RotorVec omega = RotorVec::Constant(139.0);
  // WHEN f is evaluated
  const StateVec f = model.Derivative(x, w, omega);
  // THEN north-east motion follows eq. (14), rotor drag and the Coriolis terms eq. (11),
  // and the yaw rate is the gyro minus its bias, eq. (13)
  EXPECT_NEAR(f[kN], 0.0, 1e-12);
  EXPECT_NEAR(f[kE], 2.0, 1e-12);
  EXPECT_NEAR(f[kU], -0.0001 / 2.0 * 6 * 139.0 * 2.0, 1e-12);
  EXPECT_NEAR(f[kV], -(0.6 - 0.1) * 2.0, 1e-12);
  EXPECT_NEAR(f[kW], 9.81 - 0.00017 / 2.0 * 6 * 139.0 * 139.0, 1e-12);
  EXPECT_NEAR(f[kPsi], 0.5, 1e-12);
  EXPECT_EQ(f.segment<3>(kBx), Eigen::Vector3d::Zero());
}

TEST(StateModel, ThrustScaleScalesTheThrustTermOfEq11Only) {
  // GIVEN a tilted, moving, rotating vehicle with unequal rotors, as configured (s = 1)
  // and with 15 % less thrust per mass (s = 0.85)
  EstimatorParams params;
  const StateModel model(params);
  StateVec x1 = ConfiguredVehicleAtRest();
  x1.segment<3>(kU) << 0.4, -0.3, 0.2;
  x1[kPhi] = 0.1;
  x1[kTheta] = -0.2;
  x1[kPsi] = 0.7;
  StateVec x085 = x1;
  x085[kThrustScale] = 0.85;
  const Eigen::Vector3d w(0.1, -0.2, 0.3);
  RotorVec omega;
  omega << 130, 135, 140, 145, 150, 155;
  const double thrust_per_mass_m_s2 = params.k_F_N_per_unit2 / params.mass_kg * omega.squaredNorm();
  // WHEN f and its Jacobians are evaluated at both
  const StateVec f1 = model.Derivative(x1, w, omega);
  const StateVec f085 = model.Derivative(x085, w, omega);
  JacobianA A;
  JacobianB B;
  model.Jacobians(x085, w, omega, &A, &B);
  // THEN only w' differs, by 0.15 of the thrust per mass (the rest of w' is the same)
  StateVec diff = f085 - f1;
  EXPECT_NEAR(diff[kW], 0.15 * thrust_per_mass_m_s2, 1e-12);
  diff[kW] = 0.0;
  EXPECT_EQ(diff, StateVec::Zero());
  // AND s itself is constant in the model
  EXPECT_EQ(f085[kThrustScale], 0.0);
  EXPECT_EQ(A.row(kThrustScale), Eigen::RowVectorXd::Zero(kStateDim));
  EXPECT_EQ(B.row(kThrustScale), Eigen::RowVectorXd::Zero(9));
  // AND dw'/ds is minus the thrust per mass, the only entry of s's column, and dw'/domega_i
  // is -2 s k_F omega_i / m
  EXPECT_NEAR(A(kW, kThrustScale), -thrust_per_mass_m_s2, 1e-12);
  StateVec column = A.col(kThrustScale);
  column[kW] = 0.0;
  EXPECT_EQ(column, StateVec::Zero());
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(B(kW, kM1 + i),
                -2.0 * 0.85 * params.k_F_N_per_unit2 / params.mass_kg * omega[i], 1e-12);
  }
}

TEST(StateModel, ThrustScaledHoverIsAnEquilibrium) {
  // GIVEN a level vehicle at rest with s = 0.85 and every rotor at its hover speed
  // sqrt(m g / (6 s k_F)), faster than the configured vehicle's
  EstimatorParams params;
  const StateModel model(params);
  const double omega_h = std::sqrt(params.mass_kg * params.gravity_m_s2 /
                                   (6 * 0.85 * params.k_F_N_per_unit2));
  InputVec u = InputVec::Zero();
  u.tail<6>().setConstant(omega_h);
  StateVec x = ConfiguredVehicleAtRest();
  x[kThrustScale] = 0.85;
  const StateVec x0 = x;
  RotorVec omega = RotorVec::Zero();
  // WHEN predicted for 1 s
  model.Predict(1.0, 40, u, &x, nullptr, &omega);
  // THEN it stays put, while at the configured vehicle's hover speed it would sink
  EXPECT_LT((x - x0).norm(), 1e-9);
  u.tail<6>().setConstant(std::sqrt(params.mass_kg * params.gravity_m_s2 /
                                    (6 * params.k_F_N_per_unit2)));
  x = x0;
  model.Predict(1.0, 40, u, &x, nullptr, &omega);
  EXPECT_NEAR(x[kW], 0.15 * params.gravity_m_s2, 1e-9);  // down, at 0.15 g for 1 s
}

TEST(StateModel, HoverIsAnEquilibrium) {
  // GIVEN a level vehicle at rest with all rotors at hover speed and zero rates
  EstimatorParams params;
  const StateModel model(params);
  const double omega_h = std::sqrt(params.mass_kg * params.gravity_m_s2 /
                                   (6 * params.k_F_N_per_unit2));
  InputVec u = InputVec::Zero();
  u.tail<6>().setConstant(omega_h);
  StateVec x = ConfiguredVehicleAtRest();
  x[kN] = 1.5;
  x[kPsi] = 0.3;
  StateVec x0 = x;
  StateCov P = StateCov::Identity() * 0.01;
  RotorVec omega = RotorVec::Zero();
  // WHEN predicted for 1 s
  model.Predict(1.0, 40, u, &x, &P, &omega);
  // THEN the state stays put and the covariance grows but stays symmetric
  EXPECT_LT((x - x0).norm(), 1e-9);
  EXPECT_GT(P(kN, kN), 0.01);
  EXPECT_EQ(P, P.transpose());
}

TEST(StateModel, PredictOneSubstepIsOneEulerStepOfEq17) {
  // GIVEN a random point and covariance
  EstimatorParams params;
  const StateModel model(params);
  std::mt19937_64 rng(7);
  const Point pt = RandomPoint(rng);
  StateCov L = StateCov::Random() * 0.1;
  const StateCov P0 = L * L.transpose() + StateCov::Identity() * 1e-3;
  InputVec u;
  u << pt.w, pt.omega;
  // WHEN predicted in one sub-step of 0.01 s
  StateVec x = pt.x;
  StateCov P = P0;
  RotorVec omega_lag;
  model.Predict(0.01, 1, u, &x, &P, &omega_lag);
  // THEN x = x0 + h f and P = P0 + h (A P0 + P0 A^T + B G B^T + Q), computed densely here
  JacobianA A;
  JacobianB B;
  model.Jacobians(pt.x, pt.w, pt.omega, &A, &B);
  StateVec x_ref = pt.x + 0.01 * model.Derivative(pt.x, pt.w, pt.omega);
  x_ref[kPsi] = WrapPi(x_ref[kPsi]);
  const StateCov P_ref =
      P0 + 0.01 * (A * P0 + P0 * A.transpose() +
                   B * params.G_diag_psd.asDiagonal() * B.transpose() +
                   StateCov(params.Q_diag_psd.asDiagonal()));
  EXPECT_LT((x - x_ref).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((P - P_ref).cwiseAbs().maxCoeff(), 1e-14);
}

TEST(StateModel, MotorLagFollowsEq15) {
  // GIVEN the first-order motor model with k_m = 20/s, omega starting at 100, setpoint 150
  EstimatorParams params;
  params.motor_model = MotorModel::kFirstOrderLag;
  params.k_m_per_s = 20.0;
  const StateModel model(params);
  InputVec u = InputVec::Zero();
  u.tail<6>().setConstant(150.0);
  StateVec x = ConfiguredVehicleAtRest();
  StateCov P = StateCov::Identity();
  RotorVec omega = RotorVec::Constant(100.0);
  // WHEN predicted over one time constant 1/k_m
  model.Predict(0.05, 10, u, &x, &P, &omega);
  // THEN omega has covered 1 - 1/e of the step, exactly
  EXPECT_NEAR(omega[0], 150.0 - 50.0 * std::exp(-1.0), 1e-9);
  // AND the rotor speeds the model uses are the lag state, not the setpoints
  EXPECT_EQ(model.RotorSpeeds(omega, u.tail<6>()), omega);
}

// Euler integration of eq. (15), omega_dot = k_m (omega_des - omega), over `h_s` in `steps`.
RotorVec EulerIntegratedLag(RotorVec omega, const RotorVec& omega_des, double k_m_per_s,
                            double h_s, int steps) {
  const double dt = h_s / steps;
  for (int s = 0; s < steps; ++s) omega += dt * k_m_per_s * (omega_des - omega);
  return omega;
}

TEST(RotorSpeedsAfterLag, MatchesTheClosedFormOfEq15) {
  // GIVEN rotors rising, falling, at their setpoint, from rest and towards zero, each with
  // its own setpoint, k_m and interval, and omega_des + (omega0 - omega_des) e^{-k_m h}
  // evaluated beforehand (motor units)
  struct Case {
    double omega0, omega_des, k_m_per_s, h_s, closed_form;
  };
  const Case cases[] = {
      {100.0, 150.0, 20.0, 0.05, 131.6060279414279},   // one time constant: 1 - 1/e of the step
      {160.0, 120.0, 20.0, 0.025, 144.26122638850535},
      {139.0, 139.0, 20.0, 0.3, 139.0},
      {0.0, 140.0, 5.0, 0.1, 55.08570764023132},
      {180.0, 0.0, 50.0, 0.01, 109.17551874827402},
  };
  for (const Case& c : cases) {
    // WHEN one rotor is stepped over the interval
    const RotorVec omega = RotorSpeedsAfterLag(RotorVec::Constant(c.omega0), RotorVec::Constant(c.omega_des),
                                               c.k_m_per_s, c.h_s);
    // THEN every entry is the closed form
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(omega[i], c.closed_form, 1e-12) << "omega0 " << c.omega0;
  }
}

TEST(RotorSpeedsAfterLag, NoTimeLeavesTheSpeedsAndALongTimeReachesTheSetpoints) {
  // GIVEN six rotors away from six different setpoints
  RotorVec omega0, omega_des;
  omega0 << 100.0, 180.0, 139.0, 0.0, 150.0, 120.0;
  omega_des << 150.0, 120.0, 139.0, 140.0, 0.0, 121.0;
  // WHEN no time passes THEN the speeds are unchanged, exactly
  EXPECT_EQ(RotorSpeedsAfterLag(omega0, omega_des, 20.0, 0.0), omega0);
  // WHEN 10 s pass, 200 time constants THEN the speeds are the setpoints
  EXPECT_LT((RotorSpeedsAfterLag(omega0, omega_des, 20.0, 10.0) - omega_des).cwiseAbs().maxCoeff(), 1e-12);
  // AND after 5 time constants 1 - e^-5 (99.3 %) of each step is covered, no more
  const RotorVec omega5 = RotorSpeedsAfterLag(omega0, omega_des, 20.0, 0.25);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(omega5[i] - omega0[i], (omega_des[i] - omega0[i]) * (1.0 - std::exp(-5.0)), 1e-12) << i;
  }
}

TEST(RotorSpeedsAfterLag, AgreesWithAFineEulerIntegrationOfEq15) {
  // GIVEN seeded random rotor speeds, setpoints, rates k_m and intervals
  std::mt19937_64 rng(15);
  std::uniform_real_distribution<double> speed(0.0, 200.0), rate(5.0, 50.0), interval(0.0, 0.2);
  for (int trial = 0; trial < 20; ++trial) {
    RotorVec omega0, omega_des;
    for (int i = 0; i < 6; ++i) {
      omega0[i] = speed(rng);
      omega_des[i] = speed(rng);
    }
    const double k_m = rate(rng);
    const double h = interval(rng);
    // WHEN stepped exactly and integrated in 10^5 Euler steps
    const RotorVec exact = RotorSpeedsAfterLag(omega0, omega_des, k_m, h);
    const RotorVec euler = EulerIntegratedLag(omega0, omega_des, k_m, h, 100000);
    // THEN they agree to the Euler error, (k_m h)^2 e^{-k_m h} / (2 steps) of the step,
    // at most 2 e^-2 / steps = 2.7e-6 of it
    const double step = (omega_des - omega0).cwiseAbs().maxCoeff();
    EXPECT_LT((exact - euler).cwiseAbs().maxCoeff(), 5e-6 * step) << "trial " << trial;
    // AND halving the interval twice is the same as stepping it once (eq. (15) is
    // time invariant for a held setpoint)
    const RotorVec half = RotorSpeedsAfterLag(omega0, omega_des, k_m, 0.5 * h);
    EXPECT_LT((RotorSpeedsAfterLag(half, omega_des, k_m, 0.5 * h) - exact).cwiseAbs().maxCoeff(), 1e-11)
        << "trial " << trial;
  }
}

TEST(StateModel, SetpointModelUsesSetpointsAsSpeeds) {
  // GIVEN the report's setpoint-is-speed model
  EstimatorParams params;
  const StateModel model(params);
  const RotorVec lag = RotorVec::Constant(1.0);
  const RotorVec motors = RotorVec::Constant(140.0);
  // THEN the rotor speeds are the setpoints
  EXPECT_EQ(model.RotorSpeeds(lag, motors), motors);
}

}  // namespace
}  // namespace hexsim::fsw

// Tests of the board's inner loop: the mixer against eq. (16), the signs of the
// attitude and yaw loops against eq. (12), clamping, motors off, the integrator rule
// and the complementary attitude filter.
#include "bridge/flightctrl/inner_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace hexsim::flightctrl {
namespace {

// The 1 g the board is calibrated to.
const double kG = FlightCtrlParams{}.gravity_m_s2;
constexpr double kLoopDt_s = 0.002048;

ImuReading Level() {
  ImuReading r;
  r.f_frd_m_s2 = Eigen::Vector3d(0.0, 0.0, -kG);
  return r;
}

// Specific force at rest with roll phi and nick theta (body FRD).
ImuReading Tilted(double phi, double theta) {
  ImuReading r;
  r.f_frd_m_s2 = Eigen::Vector3d(kG * std::sin(theta), -kG * std::sin(phi) * std::cos(theta),
                                 -kG * std::cos(phi) * std::cos(theta));
  return r;
}

TEST(MixHexaTest, MatchesEquation16Matrix) {
  // Eq. (16), rows motor 1..6, columns (base, delta_phi, delta_theta, delta_psi).
  const double M[6][4] = {{1, 0, 1, -1}, {1, -1, 1, 1}, {1, -1, -1, -1},
                          {1, 0, -1, 1}, {1, 1, -1, -1}, {1, 1, 1, 1}};
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int k = 0; k < 100; ++k) {
    const double x[4] = {u(rng) + 140.0, u(rng), u(rng), u(rng)};
    const sim::RotorArray m = MixHexa(x[0], x[1], x[2], x[3]);
    for (int i = 0; i < 6; ++i) {
      EXPECT_DOUBLE_EQ(m[i], M[i][0] * x[0] + M[i][1] * x[1] + M[i][2] * x[2] + M[i][3] * x[3]);
    }
  }
}

// Eq. (12) right-hand side without drag terms, per unit k_F, l, k_M, for sign checks.
Eigen::Vector3d TorqueSigns(const sim::RotorArray& w) {
  auto sq = [&](int i) { return w[i - 1] * w[i - 1]; };
  const double L = -(sq(2) + sq(3) - sq(5) - sq(6));
  const double M = -(sq(4) - sq(1)) - 0.5 * (sq(3) + sq(5) - sq(2) - sq(6));
  const double N = -(sq(1) - sq(2) + sq(3) - sq(4) + sq(5) - sq(6));
  return {L, M, N};
}

TEST(InnerLoopTest, AngleSetpointsProduceTorquesOfTheRightSign) {
  const FlightCtrlParams p;
  for (int axis = 0; axis < 3; ++axis) {
    InnerLoop loop(p);
    StickSetpoint sp;
    sp.gas_unit = 140.0;
    if (axis == 0) sp.roll_stick = 20.0;  // phi_sp > 0: right side down
    if (axis == 1) sp.nick_stick = 20.0;  // theta_sp > 0: nose up
    if (axis == 2) sp.yaw_stick = 20.0;   // r_sp > 0: clockwise from above
    const sim::RotorArray m = loop.Step(Level(), sp, true, kLoopDt_s);
    const Eigen::Vector3d tau = TorqueSigns(m);
    EXPECT_GT(tau[axis], 0.0) << "axis " << axis;
    for (int other = 0; other < 3; ++other) {
      // Eq. (16)'s pitch column is not balanced in epsilon (motors 1, 2, 6 vs 3, 4, 5),
      // so a pitch command also yaws; the yaw-rate loop takes that out.
      if (axis == 1 && other == 2) continue;
      if (other != axis) {
        EXPECT_NEAR(tau[other], 0.0, 1e-9) << "axis " << axis << " other " << other;
      }
    }
  }
}

TEST(InnerLoopTest, GyroRateIsDamped) {
  InnerLoop loop(FlightCtrlParams{});
  ImuReading r = Level();
  r.w_frd_rad_s = Eigen::Vector3d(0.5, 0.0, 0.0);  // rolling right
  StickSetpoint sp;
  sp.gas_unit = 140.0;
  loop.Step(r, sp, true, kLoopDt_s);
  EXPECT_LT(loop.delta_phi_unit(), 0.0);
}

TEST(InnerLoopTest, MotorsOffGiveZeroAndClearIntegrators) {
  InnerLoop loop(FlightCtrlParams{});
  StickSetpoint sp;
  sp.gas_unit = 200.0;
  sp.roll_stick = 50.0;
  for (int i = 0; i < 100; ++i) loop.Step(Level(), sp, true, kLoopDt_s);
  const sim::RotorArray& off = loop.Step(Level(), sp, false, kLoopDt_s);
  for (double m : off) EXPECT_EQ(m, 0.0);
  EXPECT_EQ(loop.gas_in_use_unit(), 0.0);
  // Back on with no error: no integral left over.
  sp.roll_stick = 0.0;
  loop.Step(Level(), sp, true, kLoopDt_s);
  EXPECT_NEAR(loop.delta_phi_unit(), 0.0, 1e-12);
}

TEST(InnerLoopTest, ClampsToGasMinGasMaxInStepsOfTheMotorResolution) {
  FlightCtrlParams p;
  InnerLoop loop(p);
  StickSetpoint sp;
  sp.gas_unit = 228.3;
  sp.roll_stick = 127.0;  // large roll demand saturates motors 5, 6 at Gas_Max
  const sim::RotorArray m = loop.Step(Level(), sp, true, kLoopDt_s);
  for (double v : m) {
    EXPECT_GE(v, p.gas_min_unit);
    EXPECT_LE(v, p.gas_max_unit);
    EXPECT_EQ(v / p.motor_resolution_unit, std::round(v / p.motor_resolution_unit));
  }
  EXPECT_EQ(m[4], p.gas_max_unit);
  // With 8-bit speed controllers the setpoints are whole units.
  FlightCtrlParams p8 = p;
  p8.motor_resolution_unit = 1.0;
  InnerLoop loop8(p8);
  for (double v : loop8.Step(Level(), sp, true, kLoopDt_s)) EXPECT_EQ(v, std::round(v));
  // Throttle below Gas_Min runs at idle.
  sp = StickSetpoint{};
  sp.gas_unit = 0.0;
  for (double v : loop.Step(Level(), sp, true, kLoopDt_s)) EXPECT_EQ(v, p.gas_min_unit);
}

TEST(InnerLoopTest, AxisControlIsLimitedToDynamicStabilityOver64OfTheGas) {
  // GIVEN a vehicle tilted 34 deg nose down and rolled 34 deg right (as the floor can
  // hold a landed one) with level setpoints
  const FlightCtrlParams p;
  const ImuReading tilted = Tilted(0.6, -0.6);
  for (double gas : {p.gas_min_unit, 20.0, 140.0}) {
    InnerLoop loop(p);
    StickSetpoint sp;
    sp.gas_unit = gas;
    // WHEN the loop has settled on the tilt (its attitude filter converged)
    for (int i = 0; i < 5000; ++i) loop.Step(tilted, sp, true, kLoopDt_s);
    // THEN each correction is at most dynamic_stability / 64 of the gas (and the fixed
    // limit), and reaches it: the error asks for more
    const double limit = std::min(p.attitude_limit_unit, p.dynamic_stability / 64.0 * gas);
    EXPECT_NEAR(std::abs(loop.delta_phi_unit()), limit, 1e-9) << "gas " << gas;
    EXPECT_NEAR(std::abs(loop.delta_theta_unit()), limit, 1e-9) << "gas " << gas;
  }
}

TEST(InnerLoopTest, IntegratorsHeldBelowTheMinimumGas) {
  FlightCtrlParams p;
  p.angle_gain_unit_per_rad = 0.0;
  p.rate_gain_unit_per_rad_s = 0.0;
  InnerLoop loop(p);
  StickSetpoint sp;
  sp.roll_stick = 30.0;
  sp.gas_unit = p.integrator_min_gas_unit - 1.0;
  for (int i = 0; i < 200; ++i) loop.Step(Level(), sp, true, kLoopDt_s);
  EXPECT_EQ(loop.delta_phi_unit(), 0.0);
  sp.gas_unit = 140.0;
  for (int i = 0; i < 200; ++i) loop.Step(Level(), sp, true, kLoopDt_s);
  EXPECT_GT(loop.delta_phi_unit(), 0.0);
  EXPECT_LE(loop.delta_phi_unit(), p.angle_integral_limit_unit + 1e-12);
}

TEST(AttitudeFilterTest, StartsLevelAndConvergesToTheAccelerometerTilt) {
  FlightCtrlParams p;
  p.acc_correction_tau_s = 0.5;
  AttitudeFilter f(p);
  f.Update(Tilted(0.1, -0.2), kLoopDt_s);
  EXPECT_NEAR(f.roll_rad(), 0.1 * kLoopDt_s / 0.5, 1e-9);
  for (int i = 0; i < 5000; ++i) f.Update(Tilted(0.1, -0.2), 0.001);  // 10 tau
  EXPECT_NEAR(f.roll_rad(), 0.1, 1e-4);
  EXPECT_NEAR(f.nick_rad(), -0.2, 1e-4);
}

TEST(AttitudeFilterTest, IntegratesGyrosByEquation13) {
  FlightCtrlParams p;
  p.acc_correction_tau_s = 0.0;  // pure gyro integration
  AttitudeFilter f(p);
  ImuReading r = Level();
  f.Update(r, kLoopDt_s);
  r.w_frd_rad_s = Eigen::Vector3d(0.2, -0.1, 0.3);
  const int n = 500;
  for (int i = 0; i < n; ++i) f.Update(r, 0.001);
  // Reference: eq. (13) integrated with a fine step.
  double phi = 0, th = 0, psi = 0;
  for (int i = 0; i < n * 100; ++i) {
    const double dt = 1e-5, P = 0.2, Q = -0.1, R = 0.3;
    const double dphi = P + std::sin(phi) * std::tan(th) * Q + std::cos(phi) * std::tan(th) * R;
    const double dth = std::cos(phi) * Q - std::sin(phi) * R;
    const double dpsi = (std::sin(phi) * Q + std::cos(phi) * R) / std::cos(th);
    phi += dphi * dt;
    th += dth * dt;
    psi += dpsi * dt;
  }
  EXPECT_NEAR(f.roll_rad(), phi, 2e-3);
  EXPECT_NEAR(f.nick_rad(), th, 2e-3);
  EXPECT_NEAR(f.heading_rad(), psi, 2e-3);
}

TEST(AttitudeFilterTest, AccelerometerCorrectionRemovesDriftWithItsTimeConstant) {
  // GIVEN a filter started at level whose gyros read a constant 0.01 rad/s roll bias.
  FlightCtrlParams p;
  p.acc_correction_tau_s = 1.0;
  AttitudeFilter f(p);
  ImuReading r = Level();
  f.Update(r, kLoopDt_s);
  r.w_frd_rad_s.x() = 0.01;
  for (int i = 0; i < 10000; ++i) f.Update(r, 0.001);
  // THEN the roll error settles at bias x tau instead of growing without bound.
  EXPECT_NEAR(f.roll_rad(), 0.01 * 1.0, 1e-3);
}

TEST(AttitudeFilterTest, IgnoresAccelerometerFarFromOneG) {
  FlightCtrlParams p;
  p.acc_correction_tau_s = 0.01;
  AttitudeFilter f(p);
  f.Update(Level(), kLoopDt_s);
  ImuReading r = Tilted(0.3, 0.0);
  r.f_frd_m_s2 *= 0.3;  // free fall-ish: not a tilt measurement
  for (int i = 0; i < 100; ++i) f.Update(r, 0.001);
  EXPECT_NEAR(f.roll_rad(), 0.0, 1e-12);
}

TEST(InnerLoopTest, RejectsInvalidParams) {
  FlightCtrlParams p;
  p.gas_min_unit = 240.0;
  EXPECT_THROW(InnerLoop{p}, std::invalid_argument);
  p = FlightCtrlParams{};
  p.baud = 12345;
  EXPECT_THROW(InnerLoop{p}, std::invalid_argument);
}

}  // namespace
}  // namespace hexsim::flightctrl

// Tests sim/motor_model.cc: the setpoint clamp and the exact solution of eq. (15).
#include "sim/motor_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace hexsim::sim {
namespace {

VehicleParams Params() {
  VehicleParams p;
  p.k_m_per_s = 20.0;
  p.motor_min = 8.0;
  p.motor_max = 230.0;
  return p;
}

TEST(ClampSetpoint, ZeroOrBelowMeansOffOthersAreClamped) {
  const VehicleParams p = Params();
  EXPECT_EQ(ClampSetpoint(0.0, p), 0.0);
  EXPECT_EQ(ClampSetpoint(-3.0, p), 0.0);
  EXPECT_EQ(ClampSetpoint(std::nan(""), p), 0.0);
  EXPECT_EQ(ClampSetpoint(1.0, p), 8.0);
  EXPECT_EQ(ClampSetpoint(138.7, p), 138.7);
  EXPECT_EQ(ClampSetpoint(255.0, p), 230.0);
}

TEST(AdvanceMotors, MatchesTheExactSolutionOfEq15) {
  // GIVEN a motor at 100 with setpoint 200, WHEN stepped n times at 1 ms,
  // THEN omega(t) = 200 - 100 exp(-k_m t) to rounding.
  const VehicleParams p = Params();
  const double dt = 0.001;
  MotorState s;
  s.omega.fill(100.0);
  s.omega_des.fill(200.0);
  const double decay = MotorDecay(p, dt);
  for (int n = 1; n <= 200; ++n) {
    AdvanceMotors(decay, 1.0, &s);
    EXPECT_NEAR(s.omega[0], 200.0 - 100.0 * std::exp(-p.k_m_per_s * n * dt), 1e-9) << n;
  }
}

TEST(AdvanceMotors, StepResponseReaches63PercentAtOneOverKm) {
  const VehicleParams p = Params();
  const double dt = 0.001;
  MotorState s;
  s.omega.fill(50.0);
  s.omega_des.fill(180.0);
  const int steps = static_cast<int>(std::lround(1.0 / (p.k_m_per_s * dt)));
  const double decay = MotorDecay(p, dt);
  for (int n = 0; n < steps; ++n) AdvanceMotors(decay, 1.0, &s);
  const double fraction = (s.omega[3] - 50.0) / (180.0 - 50.0);
  EXPECT_NEAR(fraction, 1.0 - std::exp(-1.0), 0.02 * (1.0 - std::exp(-1.0)));
}

TEST(AdvanceMotors, FailedMotorSpinsDownOthersUnaffected) {
  const VehicleParams p = Params();
  MotorState s;
  s.omega.fill(150.0);
  s.omega_des.fill(150.0);
  s.failed[2] = true;
  const double decay = MotorDecay(p, 0.001);
  for (int n = 0; n < 1000; ++n) AdvanceMotors(decay, 1.0, &s);
  EXPECT_NEAR(s.omega[2], 150.0 * std::exp(-20.0), 1e-9);
  EXPECT_DOUBLE_EQ(s.omega[1], 150.0);
}

TEST(RotorMechanicalPower, TorqueTimesShaftSpeedPerRunningRotorScaledLikeItsThrust) {
  // GIVEN six rotors at 140 units, motor 6 weak (0.85) and motor 3 failed
  VehicleParams p = Params();
  p.k_M = 2.72e-6;
  p.omega_rad_s_per_unit = 4.0;
  p.motor_thrust_scale[5] = 0.85;
  MotorState s;
  s.omega.fill(140.0);
  s.failed[2] = true;
  // THEN the power is k_M omega^3 x rad/s per unit for four full rotors and 0.85 of one
  const double one_W = 2.72e-6 * 140.0 * 140.0 * 140.0 * 4.0;
  EXPECT_NEAR(RotorMechanicalPower_W(p, s), (4.0 + 0.85) * one_W, 1e-9);
}

}  // namespace
}  // namespace hexsim::sim

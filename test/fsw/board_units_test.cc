// Tests of fsw/board_units.cc: the D-frame conversion per debug index and the SI ->
// ExternControl mapping with its rounding and clamps.
#include "bridge/wire/constants.h"
#include "fsw/board_units.h"

#include <gtest/gtest.h>

#include <cmath>

#include "bridge/wire/mk_debug_layout.h"

namespace hexsim::fsw {
namespace {

namespace layout = wire::mk::layout;

TEST(BoardUnitsTest, DebugFrameIndicesMapToBodyFrdSi) {
  wire::mk::DebugOut debug;
  debug.analog[layout::kAngleNick] = 50;    // 5.0 deg
  debug.analog[layout::kAngleRoll] = -100;  // -10.0 deg
  debug.analog[layout::kAccNick] = 12;
  debug.analog[layout::kAccRoll] = -34;
  debug.analog[layout::kAccZ] = -981;
  debug.analog[layout::kYawGyro] = 250;
  debug.analog[layout::kGyroNick] = -120;
  debug.analog[layout::kGyroRoll] = 75;
  debug.analog[layout::kGas] = 140;
  debug.analog[layout::kVoltage] = 162;
  debug.analog[layout::kImuSample] = 32767;
  for (int i = 0; i < 6; ++i) debug.analog[layout::kMotorIndex[i]] = 130 + i;
  const BoardSample s = FromDebugOut(debug, 12.5, DebugUnits{});
  EXPECT_DOUBLE_EQ(s.imu.t_s, 12.5);
  EXPECT_NEAR(s.theta_board_rad, 5.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(s.phi_board_rad, -10.0 * kPi / 180.0, 1e-12);
  EXPECT_NEAR(s.imu.f_body_m_s2.x(), 0.12, 1e-12);
  EXPECT_NEAR(s.imu.f_body_m_s2.y(), -0.34, 1e-12);
  EXPECT_NEAR(s.imu.f_body_m_s2.z(), -9.81, 1e-12);
  // p from GyroRoll, q from GyroNick, r from YawGyro.
  EXPECT_NEAR(s.imu.w_body_rad_s.x(), 0.075, 1e-12);
  EXPECT_NEAR(s.imu.w_body_rad_s.y(), -0.120, 1e-12);
  EXPECT_NEAR(s.imu.w_body_rad_s.z(), 0.250, 1e-12);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(s.imu.motors[i], 130 + i);
  EXPECT_DOUBLE_EQ(s.gas_unit, 140);
  EXPECT_NEAR(s.voltage_V, 16.2, 1e-12);
  EXPECT_EQ(s.imu_sample, 32767);
}

TEST(BoardUnitsTest, HoverThrustGivesHoverGas) {
  // T = m g shared by six rotors: omega_h = sqrt(m g / (6 k_F)) = 138.7 -> 139.
  const VehicleConfig vehicle;
  AttitudeCommand command;
  command.thrust_N = vehicle.mass_kg * vehicle.g_m_s2;
  const ExternControlFields f = ToExternControl(command, vehicle, ExternControlUnits{}, 1.0);
  EXPECT_EQ(f.gas, 139);
  EXPECT_EQ(f.nick, 0);
  EXPECT_EQ(f.roll, 0);
  EXPECT_EQ(f.yaw, 0);
}

TEST(BoardUnitsTest, AnglesAndRatesRoundAndClamp) {
  ExternControlUnits units;
  units.nick_rad_per_unit = 0.01;
  units.roll_rad_per_unit = 0.02;
  units.yaw_rad_s_per_unit = 0.05;
  units.nick_max_unit = 100;
  units.gas_max_unit = 200;
  AttitudeCommand command;
  command.theta_rad = 0.234;   // 23.4 -> 23
  command.phi_rad = -0.031;    // -1.55 -> -2
  command.r_rad_s = 0.1;       // 2
  command.thrust_N = 1e4;      // far above gas_max
  ExternControlFields f = ToExternControl(command, VehicleConfig{}, units, 1.0);
  EXPECT_EQ(f.nick, 23);
  EXPECT_EQ(f.roll, -2);
  EXPECT_EQ(f.yaw, 2);
  EXPECT_EQ(f.gas, 200);
  command.theta_rad = -5.0;
  command.thrust_N = -1.0;  // never a negative gas
  f = ToExternControl(command, VehicleConfig{}, units, 1.0);
  EXPECT_EQ(f.nick, -100);
  EXPECT_EQ(f.gas, 0);
  const wire::mk::ExternControl b = MakeExternControl(f, 42, true);
  EXPECT_EQ(b.nick, -100);
  EXPECT_EQ(b.frame, 42);
  EXPECT_EQ(b.config & 1, 1);
  EXPECT_EQ(MakeExternControl(f, 1, false).config & 1, 0);
}

TEST(BoardUnitsTest, GasUsesTheThrustScale) {
  // GIVEN thrusts from 2 N to twice the hover thrust
  const VehicleConfig vehicle;
  const ExternControlUnits units;
  AttitudeCommand command;
  for (const double thrust_N : {2.0, 10.0, vehicle.mass_kg * vehicle.g_m_s2, 30.0, 39.0}) {
    command.thrust_N = thrust_N;
    // WHEN mapped for the configured vehicle (s = 1) and one with 19 % less thrust per
    // omega^2 (s = 0.81)
    const ExternControlFields configured = ToExternControl(command, vehicle, units, 1.0);
    const ExternControlFields weaker = ToExternControl(command, vehicle, units, 0.81);
    // THEN the weaker vehicle's gas is the configured one's omega times 1 / sqrt(0.81) =
    // 1 / 0.9, rounded
    const double omega = std::sqrt(thrust_N / (6.0 * vehicle.k_F_N_per_unit2));
    EXPECT_EQ(configured.gas, std::lround(omega)) << thrust_N;
    EXPECT_EQ(weaker.gas, std::lround(omega / 0.9)) << thrust_N;
    // AND the sticks do not depend on it
    EXPECT_EQ(weaker.nick, configured.nick);
    EXPECT_EQ(weaker.roll, configured.roll);
    EXPECT_EQ(weaker.yaw, configured.yaw);
  }
  // AND at the hover thrust: 139 (omega 138.7) for the configured vehicle, 154 for it
  command.thrust_N = vehicle.mass_kg * vehicle.g_m_s2;
  EXPECT_EQ(ToExternControl(command, vehicle, units, 0.81).gas, 154);
}

TEST(BoardUnitsDeathTest, NonPositiveThrustScaleAborts) {
  // GIVEN a command for the hover thrust
  AttitudeCommand command;
  command.thrust_N = 19.62;
  // WHEN mapped with a thrust scale of 0 or below THEN the check aborts
  EXPECT_DEATH(ToExternControl(command, VehicleConfig{}, ExternControlUnits{}, 0.0),
               "check failed: thrust_scale > 0.0");
  EXPECT_DEATH(ToExternControl(command, VehicleConfig{}, ExternControlUnits{}, -0.5),
               "check failed: thrust_scale > 0.0");
}

}  // namespace
}  // namespace hexsim::fsw

#include "fsw/board_units.h"

#include <algorithm>
#include <cmath>

#include "bridge/wire/check.h"
#include "bridge/wire/mk_debug_layout.h"

namespace hexsim::fsw {
namespace {

namespace layout = wire::mk::layout;

// Rounds to the nearest integer and clamps to [lo, hi].
int RoundClamp(double value, int lo, int hi) {
  const double rounded = std::nearbyint(value);
  return static_cast<int>(std::clamp(rounded, static_cast<double>(lo), static_cast<double>(hi)));
}

}  // namespace

BoardSample FromDebugOut(const wire::mk::DebugOut& debug, double t_s, const DebugUnits& units) {
  const auto& a = debug.analog;
  BoardSample out;
  out.imu.t_s = t_s;
  // Body FRD rates: p from GyroRoll, q from GyroNick, r from YawGyro.
  out.imu.w_body_rad_s = Eigen::Vector3d(a[layout::kGyroRoll] * units.gyro_roll_rad_s,
                                         a[layout::kGyroNick] * units.gyro_nick_rad_s,
                                         a[layout::kYawGyro] * units.yaw_gyro_rad_s);
  out.imu.f_body_m_s2 = Eigen::Vector3d(a[layout::kAccNick] * units.acc_nick_m_s2,
                                        a[layout::kAccRoll] * units.acc_roll_m_s2,
                                        a[layout::kAccZ] * units.acc_z_m_s2);
  for (int i = 0; i < 6; ++i) out.imu.motors[i] = a[layout::kMotorIndex[i]] * units.motor_unit;
  out.phi_board_rad = a[layout::kAngleRoll] * units.angle_roll_rad;
  out.theta_board_rad = a[layout::kAngleNick] * units.angle_nick_rad;
  out.gas_unit = a[layout::kGas] * units.gas_unit;
  out.voltage_V = a[layout::kVoltage] * units.voltage_V;
  out.imu_sample = a[layout::kImuSample];
  return out;
}

ExternControlFields ToExternControl(const AttitudeCommand& command, const VehicleConfig& vehicle,
                                    const ExternControlUnits& units, double thrust_scale) {
  HEXSIM_CHECK(vehicle.k_F_N_per_unit2 > 0.0);
  HEXSIM_CHECK(thrust_scale > 0.0);
  ExternControlFields out;
  // Thrust shared by six equal rotors, T = 6 s k_F omega^2 (eq. (1), thrust scale s).
  const double omega = std::sqrt(std::max(command.thrust_N, 0.0) /
                                 (6.0 * thrust_scale * vehicle.k_F_N_per_unit2));
  out.gas = RoundClamp(omega, units.gas_min_unit, units.gas_max_unit);
  out.nick = RoundClamp(command.theta_rad / units.nick_rad_per_unit, -units.nick_max_unit,
                        units.nick_max_unit);
  out.roll = RoundClamp(command.phi_rad / units.roll_rad_per_unit, -units.roll_max_unit,
                        units.roll_max_unit);
  out.yaw = RoundClamp(command.r_rad_s / units.yaw_rad_s_per_unit, -units.yaw_max_unit,
                       units.yaw_max_unit);
  return out;
}

wire::mk::ExternControl MakeExternControl(const ExternControlFields& fields, uint8_t frame,
                                          bool enable) {
  wire::mk::ExternControl out;
  out.nick = static_cast<int8_t>(fields.nick);
  out.roll = static_cast<int8_t>(fields.roll);
  out.yaw = static_cast<int8_t>(fields.yaw);
  out.gas = static_cast<uint8_t>(std::clamp(fields.gas, 0, 255));
  out.frame = frame;
  out.config = enable ? 1 : 0;
  return out;
}

}  // namespace hexsim::fsw

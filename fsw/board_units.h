// The one conversion between MikroKopter board values and SI in hexfsw, driven by the
// config's `units` table: `D` debug frames become an IMU sample for the estimator, and
// the controller's SI command becomes the fields of an ExternControl frame.
#pragma once

#include "bridge/wire/mk_messages.h"
#include "fsw/config.h"
#include "fsw/control/flatness.h"
#include "fsw/estimation/estimator.h"

namespace hexsim::fsw {

/// Everything hexfsw reads from one `D` frame, in SI.
struct BoardSample {
  ImuSample imu;               ///< gyros, motors, specific force (body FRD) at the frame's time
  double phi_board_rad = 0.0;   ///< the board's own roll angle (AngleRoll)
  double theta_board_rad = 0.0; ///< the board's own pitch angle (AngleNick)
  double gas_unit = 0.0;        ///< throttle the board uses (Gas)
  double voltage_V = 0.0;       ///< battery voltage
  int imu_sample = 0;           ///< the board's IMU sample counter (mod 32768)
};

/// Converts `debug` received at vehicle time `t_s` with the scales in `units`
/// (mk_debug_layout.h indices). Never throws.
BoardSample FromDebugOut(const wire::mk::DebugOut& debug, double t_s, const DebugUnits& units);

/// The four ExternControl fields hexfsw commands.
struct ExternControlFields {
  int nick = 0;  ///< pitch setpoint units
  int roll = 0;  ///< roll setpoint units
  int yaw = 0;   ///< yaw-rate setpoint units
  int gas = 0;   ///< base motor value, motor units
};

/// Maps an SI command to ExternControl units: gas = omega = sqrt(T / (6 s k_F)) (eq. (1)
/// with equal rotors, s = `thrust_scale`, the estimator's thrust per omega^2 relative to
/// the configured vehicle's, so that T is the thrust of the configured mass), nick =
/// theta / nick_rad_per_unit, roll = phi / roll_rad_per_unit, yaw = r / yaw_rad_s_per_unit,
/// each rounded to the nearest unit and clamped to the table's limits. Preconditions:
/// finite command, k_F > 0 and thrust_scale > 0 (checked, aborts), non-zero scales (the
/// config loader guarantees them).
ExternControlFields ToExternControl(const AttitudeCommand& command, const VehicleConfig& vehicle,
                                    const ExternControlUnits& units, double thrust_scale);

/// The ExternControl frame carrying `fields`, with frame counter `frame` and external
/// control enabled (Config bit 0) when `enable` is true.
wire::mk::ExternControl MakeExternControl(const ExternControlFields& fields, uint8_t frame,
                                          bool enable);

}  // namespace hexsim::fsw

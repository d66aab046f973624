// Parameters of the emulated MikroKopter FlightCtrl board (firmware V0.84a behaviour):
// serial link and protocol timing, the stick scales that ExternControl relies on, and
// the gains of the board's own attitude loop, each with the MikroKopter setting it
// stands for. Motor values are MikroKopter motor units (0-255), angles radians.
#pragma once

#include <cstdint>
#include <map>
#include <string>

#include "bridge/wire/constants.h"
#include "bridge/wire/mk_messages.h"
#include "bridge/schema/schema.h"

namespace hexsim::flightctrl {

/// Everything the emulated board is configured with; one plain struct, SI except where
/// a name says otherwise. The defaults are those hexfsw's default config assumes.
struct FlightCtrlParams {
  // --- Serial link and protocol timing --------------------------------------------
  int baud = 57600;                    ///< UART rate, 8N1 (10 bits per byte on the line).
  double loop_period_s = 0.002048;     ///< Inner loop period: 2 firmware ms of 1.024 ms (488 Hz).
  double debug_lapse_s = 4.0;          ///< A `d`/`c` subscription lapses this long after its last renewal (ABO_TIMEOUT).
  double external_timeout_s = 5.1;     ///< External control drops this long after the last PC frame (PcZugriff 255 x 20 ms).
  double motor_test_timeout_s = 0.5;   ///< `t` values stop driving the motors this long after the last `t`.
  wire::mk::Version version{};         ///< The `V` answer (V0.84a, protocol 11.0, no errors).
  /// Replaces the `A` label of an analog index (0-31, at most 16 characters), e.g. to
  /// play a board with another debug layout; empty = the layout of mk_debug_layout.h.
  std::map<int, std::string> label_overrides;

  // --- Settings in MikroKopter names ----------------------------------------------
  /// ExternalControl: 0-247 is a fixed value, 248-255 selects Poti1..Poti8 (an RC
  /// channel; Poti1 is the transmitter's external-control switch). External control is
  /// honoured only while the value in effect is > 128.
  int external_control = 248;
  /// Stick_P: ExternControl Nick/Roll are multiplied by this before being added to the
  /// RC nick/roll sticks (stick units).
  double stick_p = 1.0;
  /// Nick/roll stick sum -> angle setpoint: theta_sp = nick x this, phi_sp = roll x this.
  /// Positive nick is nose up (theta > 0), positive roll is right side down (phi > 0).
  double angle_rad_per_stick_unit = 0.2 * kPi / 180.0;
  /// Yaw stick sum -> yaw rate setpoint r_sp (body FRD, positive clockwise from above).
  double yaw_rate_rad_s_per_stick_unit = 0.01;
  double gas_min_unit = 8.0;    ///< Gas_Min: lowest motor setpoint while the motors run.
  double gas_max_unit = 230.0;  ///< Gas_Max: highest motor setpoint.
  /// Step of the motor setpoints sent to the speed controllers [motor units]: BL-Ctrl
  /// 2.0 takes 11-bit setpoints, 8 steps per unit of the 0-255 scale; 1 = 8-bit BL-Ctrl.
  double motor_resolution_unit = 0.125;

  // --- Attitude loop (the board's PID on nick/roll angle and yaw rate) -------------
  /// Gyro_I: gain on the angle error. On the board the "I" of the gyro loop acts on the
  /// integrated gyro, i.e. on the angle [motor units per rad].
  double angle_gain_unit_per_rad = 60.0;
  /// Gyro_P: gain on the measured nick/roll rate (damping) [motor units per rad/s].
  double rate_gain_unit_per_rad_s = 10.0;
  /// I_Faktor: gain on the time integral of the angle error [motor units per rad s].
  double angle_integral_gain_unit_per_rad_s = 30.0;
  /// Limit of each nick/roll integral term [motor units].
  double angle_integral_limit_unit = 10.0;
  /// Limit of each of delta_phi and delta_theta of eq. (16) [motor units].
  double attitude_limit_unit = 40.0;
  /// Dynamic_Stability: delta_phi and delta_theta are also limited to this / 64 times
  /// the gas in use, so that the axis control never has more thrust than the throttle
  /// gives it (64: as much as the gas; MikroKopter wiki MK-Parameter/Gyro: "Sport" 100,
  /// "Normal" 75, "Beginner" 50). At idle gas the board cannot tip a landed vehicle over
  /// by fighting a tilt the floor imposes.
  double dynamic_stability = 75.0;
  /// Gyro_Gier_P: gain on the yaw-rate error [motor units per rad/s].
  double yaw_rate_gain_unit_per_rad_s = 60.0;
  /// Gyro_Gier_I: gain on the integral of the yaw-rate error (heading hold) [units per rad].
  double yaw_rate_integral_gain_unit_per_rad = 30.0;
  /// Limit of delta_psi of eq. (16) and of its integral term [motor units].
  double yaw_limit_unit = 25.0;
  /// Integral terms are held at zero while the throttle in use is below this (on the ground).
  double integrator_min_gas_unit = 40.0;
  /// Time constant of the accelerometer correction of the gyro-integrated angles
  /// (the board's drift compensation) [s]; <= 0 turns the correction off.
  double acc_correction_tau_s = 2.0;
  /// The correction is applied only while |specific force| is within this fraction of g.
  double acc_correction_window = 0.25;
  /// The g the accelerometer reads at rest, its 1 g calibration [m/s^2]: the room's
  /// gravity, which hexsim sets from the world model (sim::World::gravity_m_s2()); the
  /// default is that model's value.
  double gravity_m_s2 = 9.81;

  /// UnterspannungsWarnung, the low-voltage warning threshold in the firmware's 0.1 V
  /// units: below 50 it is per cell and the board counts the cells at start (the
  /// firmware's LipoDetection: the fewest of 2-6 cells of at most 4.3 V each that
  /// explain the first voltage it measures), from 50 on it is the pack voltage. The
  /// default, 33, is the firmware's: 3.3 V per cell, 13.2 V for a 4S pack.
  int low_voltage_warning_0p1V = 33;
};

/// Throws hexsim::InputError naming the first field that is out of range (baud not
/// a standard rate, a non-positive period or timeout, Gas_Min >= Gas_Max, a negative or
/// non-finite gain, ExternalControl outside 0-255, UnterspannungsWarnung outside 0-247,
/// a label override outside 0-31 or longer than 16 characters).
void ValidateFlightCtrlParams(const FlightCtrlParams& params);

/// The schema of FlightCtrlParams (bridge/schema/schema.h): a scenario's `flightctrl:`
/// keys, the board settings a user may change. Firmware timings and the version answer
/// are the firmware's and are not read.
template <class V>
void VisitParams(V& v, FlightCtrlParams& p) {
  constexpr double kBig = 1e300;
  v.Int("baud", p.baud, 50, 4000000);
  v.Int("external_control", p.external_control, 0, 255);
  v.Num("stick_p", p.stick_p, 0, 100);
  v.Num("angle_rad_per_stick_unit", p.angle_rad_per_stick_unit, 0, 1);
  v.Num("yaw_rate_rad_s_per_stick_unit", p.yaw_rate_rad_s_per_stick_unit, 0, 1);
  v.Num("gas_min_unit", p.gas_min_unit, 0, 255);
  v.Num("gas_max_unit", p.gas_max_unit, 0, 255);
  v.Num("angle_gain_unit_per_rad", p.angle_gain_unit_per_rad, 0, kBig);
  v.Num("rate_gain_unit_per_rad_s", p.rate_gain_unit_per_rad_s, 0, kBig);
  v.Num("angle_integral_gain_unit_per_rad_s", p.angle_integral_gain_unit_per_rad_s, 0, kBig);
  v.Num("angle_integral_limit_unit", p.angle_integral_limit_unit, 0, 255);
  v.Num("attitude_limit_unit", p.attitude_limit_unit, 0, 255);
  v.Num("dynamic_stability", p.dynamic_stability, 0, 255);
  v.Num("yaw_rate_gain_unit_per_rad_s", p.yaw_rate_gain_unit_per_rad_s, 0, kBig);
  v.Num("yaw_rate_integral_gain_unit_per_rad", p.yaw_rate_integral_gain_unit_per_rad, 0, kBig);
  v.Num("yaw_limit_unit", p.yaw_limit_unit, 0, 255);
  v.Num("acc_correction_tau_s", p.acc_correction_tau_s, -1, kBig);
  v.Int("low_voltage_warning_0p1V", p.low_voltage_warning_0p1V, 0, 247);
}

}  // namespace hexsim::flightctrl

// The FlightCtrl board's own inner loop (about 488 Hz): attitude from integrated gyros
// corrected by the accelerometers, PID on nick/roll angle against the stick setpoint,
// yaw-rate control, the hexa mixer of eq. (16) and the Gas_Min/Gas_Max clamp.
// Angles are the report's ZYX Euler angles of body FRD w.r.t. NED (phi = roll,
// theta = nick); motor values are MikroKopter motor units.
#pragma once

#include "bridge/flightctrl/flightctrl_params.h"
#include "bridge/flightctrl/imu_model.h"
#include "sim/vehicle_params.h"

namespace hexsim::flightctrl {

/// Eq. (16): motor setpoints from base (delta_omega + omega_h) and the roll, pitch and
/// yaw differentials, columns (base, delta_phi, delta_theta, delta_psi); no clamping.
/// Index 0 is motor 1 (front), then clockwise seen from above.
sim::RotorArray MixHexa(double base_unit, double delta_phi_unit, double delta_theta_unit,
                        double delta_psi_unit);

/// The board's attitude estimate: Euler angles integrated from the gyros by eq. (13),
/// with roll and nick pulled slowly toward the accelerometer tilt (complementary filter).
class AttitudeFilter {
 public:
  /// Uses params.acc_correction_tau_s, acc_correction_window and gravity_m_s2. The estimate starts
  /// level, as the board's accelerometer calibration defines level at power-up.
  explicit AttitudeFilter(const FlightCtrlParams& params);

  /// Integrates one loop period `dt_s` > 0 (checked, aborts) with reading `imu`.
  void Update(const ImuReading& imu, double dt_s);

  /// Board roll angle phi [rad].
  double roll_rad() const { return roll_rad_; }
  /// Board nick angle theta [rad].
  double nick_rad() const { return nick_rad_; }
  /// Board heading psi integrated from the gyros (no compass), wrapped to [0, 2 pi) [rad].
  double heading_rad() const { return heading_rad_; }

 private:
  double tau_s_;
  double window_;
  double gravity_m_s2_;
  double roll_rad_ = 0.0;
  double nick_rad_ = 0.0;
  double heading_rad_ = 0.0;
};

/// Setpoints reaching the attitude loop, already summed from RC and ExternControl.
struct StickSetpoint {
  double nick_stick = 0.0;  ///< RC nick + Stick_P x ExternControl nick [stick units]
  double roll_stick = 0.0;  ///< RC roll + Stick_P x ExternControl roll [stick units]
  double yaw_stick = 0.0;   ///< RC yaw + ExternControl yaw [stick units]
  double gas_unit = 0.0;    ///< throttle in use, the mixer's base [motor units]
};

/// The attitude PID, yaw-rate loop and mixer; holds the integrators and the filter.
class InnerLoop {
 public:
  /// Throws std::invalid_argument when `params` fail ValidateFlightCtrlParams.
  explicit InnerLoop(const FlightCtrlParams& params);

  /// Runs one loop cycle of `dt_s` > 0 (checked, aborts): updates the attitude
  /// estimate from `imu`, and when `motors_on` computes the mixer output clamped to
  /// [Gas_Min, Gas_Max] and rounded to the motor resolution; with motors off all six
  /// setpoints are 0 and the integrators are cleared. Returns the setpoints.
  const sim::RotorArray& Step(const ImuReading& imu, const StickSetpoint& setpoint, bool motors_on,
                              double dt_s);

  /// The board's attitude estimate.
  const AttitudeFilter& attitude() const { return attitude_; }
  /// Motor setpoints of the last Step [motor units, multiples of the motor resolution].
  const sim::RotorArray& motor_unit() const { return motor_unit_; }
  /// Base of the mixer in the last Step (0 with motors off) [motor units].
  double gas_in_use_unit() const { return gas_in_use_unit_; }
  /// Roll differential delta_phi of eq. (16) in the last Step [motor units].
  double delta_phi_unit() const { return delta_phi_unit_; }
  /// Pitch differential delta_theta of eq. (16) in the last Step [motor units].
  double delta_theta_unit() const { return delta_theta_unit_; }
  /// Yaw differential delta_psi of eq. (16) in the last Step [motor units].
  double delta_psi_unit() const { return delta_psi_unit_; }

 private:
  FlightCtrlParams params_;
  AttitudeFilter attitude_;
  double roll_integral_unit_ = 0.0;
  double nick_integral_unit_ = 0.0;
  double yaw_integral_unit_ = 0.0;
  double gas_in_use_unit_ = 0.0;
  double delta_phi_unit_ = 0.0;
  double delta_theta_unit_ = 0.0;
  double delta_psi_unit_ = 0.0;
  sim::RotorArray motor_unit_{};
};

}  // namespace hexsim::flightctrl

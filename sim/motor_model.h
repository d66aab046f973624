// The motor model of eq. (15): each motor speed follows its setpoint at first order.
#pragma once

#include <array>

#include "sim/vehicle_params.h"

namespace hexsim::sim {

/// The changing state of the six motors.
struct MotorState {
  RotorArray omega{};                   ///< motor speeds [unit]
  RotorArray omega_des{};               ///< clamped setpoints in force [unit]
  std::array<bool, kNumRotors> failed{};  ///< a failed motor gives no force and spins down
};

/// Clamps one setpoint as the FlightCtrl does: a setpoint <= 0 means the motor is off
/// (disarmed, 0); anything else is clamped to [motor_min, motor_max]. NaN counts as off.
double ClampSetpoint(double omega_des, const VehicleParams& params);

/// The exact one-step decay factor exp(-k_m dt) of eq. (15). Precondition (checked,
/// aborts): dt_s > 0.
double MotorDecay(const VehicleParams& params, double dt_s);

/// Advances every motor by one step of eq. (15) solved exactly for a setpoint held over the
/// step: omega <- target + (omega - target) * decay, with target = omega_des * supply_ratio.
/// supply_ratio is the battery's terminal voltage over its nominal voltage: the BL-Ctrl
/// turns the setpoint into a PWM duty, so a rotor's speed scales with the supply (1 for
/// the ideal supply). A failed motor's target is 0.
void AdvanceMotors(double decay, double supply_ratio, MotorState* state);

/// The rotors' mechanical power [W]: sum over running rotors of the aerodynamic torque
/// motor_thrust_scale_i k_M omega_i^2 times the shaft speed omega_i *
/// omega_rad_s_per_unit. A failed rotor gives no torque and draws nothing.
double RotorMechanicalPower_W(const VehicleParams& params, const MotorState& state);

}  // namespace hexsim::sim

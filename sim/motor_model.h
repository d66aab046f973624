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
/// step: omega <- omega_des + (omega - omega_des) * decay. A failed motor's target is 0.
void AdvanceMotors(double decay, MotorState* state);

}  // namespace hexsim::sim

#include "sim/motor_model.h"

#include <algorithm>
#include <cmath>

#include "bridge/wire/check.h"

namespace hexsim::sim {

double ClampSetpoint(double omega_des, const VehicleParams& params) {
  // Off (and NaN) stay off; running motors are held in [Gas_Min, Gas_Max].
  if (!(omega_des > 0.0)) return 0.0;
  return std::clamp(omega_des, params.motor_min, params.motor_max);
}

double MotorDecay(const VehicleParams& params, double dt_s) {
  HEXSIM_CHECK(dt_s > 0.0);
  return std::exp(-params.k_m_per_s * dt_s);
}

void AdvanceMotors(double decay, double supply_ratio, MotorState* state) {
  // eq. (15) integrated exactly over one step with the setpoint and the supply held.
  for (int i = 0; i < kNumRotors; ++i) {
    const double target = state->failed[i] ? 0.0 : state->omega_des[i] * supply_ratio;
    state->omega[i] = target + (state->omega[i] - target) * decay;
  }
}

double RotorMechanicalPower_W(const VehicleParams& params, const MotorState& state) {
  // Torque k_M omega^2 [N m] (scaled like the rotor's thrust) times shaft speed
  // [rad/s], per running rotor.
  double power_W = 0.0;
  for (int i = 0; i < kNumRotors; ++i) {
    if (state.failed[i]) continue;
    const double omega = state.omega[i];
    power_W += params.motor_thrust_scale[i] * params.k_M * omega * omega * omega *
               params.omega_rad_s_per_unit;
  }
  return power_W;
}

}  // namespace hexsim::sim

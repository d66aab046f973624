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

void AdvanceMotors(double decay, MotorState* state) {
  // eq. (15) integrated exactly over one step with the setpoint held.
  for (int i = 0; i < kNumRotors; ++i) {
    const double target = state->failed[i] ? 0.0 : state->omega_des[i];
    state->omega[i] = target + (state->omega[i] - target) * decay;
  }
}

}  // namespace hexsim::sim

#include "bridge/flightctrl/flightctrl_params.h"

#include <string>

#include "bridge/wire/check.h"
#include "bridge/wire/serial_port.h"

namespace hexsim::flightctrl {

void ValidateFlightCtrlParams(const FlightCtrlParams& p) {
  if (!wire::IsStandardBaud(p.baud)) {
    throw InputError("FlightCtrlParams.baud " + std::to_string(p.baud) + " is not a standard serial rate");
  }
  RequireFinitePositive(p.loop_period_s, "FlightCtrlParams.loop_period_s");
  RequireFinitePositive(p.debug_lapse_s, "FlightCtrlParams.debug_lapse_s");
  RequireFinitePositive(p.external_timeout_s, "FlightCtrlParams.external_timeout_s");
  RequireFinitePositive(p.motor_test_timeout_s, "FlightCtrlParams.motor_test_timeout_s");
  RequireWithin(p.external_control, 0, 255, "FlightCtrlParams.external_control");
  RequireFiniteNonNegative(p.stick_p, "FlightCtrlParams.stick_p");
  RequireFinitePositive(p.angle_rad_per_stick_unit, "FlightCtrlParams.angle_rad_per_stick_unit");
  RequireFinitePositive(p.yaw_rate_rad_s_per_stick_unit, "FlightCtrlParams.yaw_rate_rad_s_per_stick_unit");
  RequireFinitePositive(p.gas_min_unit, "FlightCtrlParams.gas_min_unit");
  RequireFinitePositive(p.gas_max_unit, "FlightCtrlParams.gas_max_unit");
  if (p.gas_min_unit >= p.gas_max_unit || p.gas_max_unit > 255.0) {
    throw InputError("FlightCtrlParams: need 0 < gas_min_unit < gas_max_unit <= 255, got " +
                     std::to_string(p.gas_min_unit) + " and " + std::to_string(p.gas_max_unit));
  }
  RequireFinitePositive(p.motor_resolution_unit, "FlightCtrlParams.motor_resolution_unit");
  RequireFiniteNonNegative(p.angle_gain_unit_per_rad, "FlightCtrlParams.angle_gain_unit_per_rad");
  RequireFiniteNonNegative(p.rate_gain_unit_per_rad_s, "FlightCtrlParams.rate_gain_unit_per_rad_s");
  RequireFiniteNonNegative(p.angle_integral_gain_unit_per_rad_s, "FlightCtrlParams.angle_integral_gain_unit_per_rad_s");
  RequireFiniteNonNegative(p.angle_integral_limit_unit, "FlightCtrlParams.angle_integral_limit_unit");
  RequireFiniteNonNegative(p.attitude_limit_unit, "FlightCtrlParams.attitude_limit_unit");
  RequireFiniteNonNegative(p.dynamic_stability, "FlightCtrlParams.dynamic_stability");
  RequireFiniteNonNegative(p.yaw_rate_gain_unit_per_rad_s, "FlightCtrlParams.yaw_rate_gain_unit_per_rad_s");
  RequireFiniteNonNegative(p.yaw_rate_integral_gain_unit_per_rad, "FlightCtrlParams.yaw_rate_integral_gain_unit_per_rad");
  RequireFiniteNonNegative(p.yaw_limit_unit, "FlightCtrlParams.yaw_limit_unit");
  RequireFiniteNonNegative(p.integrator_min_gas_unit, "FlightCtrlParams.integrator_min_gas_unit");
  RequireFinite(p.acc_correction_tau_s, "FlightCtrlParams.acc_correction_tau_s");
  RequireFiniteNonNegative(p.acc_correction_window, "FlightCtrlParams.acc_correction_window");
  RequireFinitePositive(p.gravity_m_s2, "FlightCtrlParams.gravity_m_s2");
  RequireWithin(p.low_voltage_warning_0p1V, 0, 247, "FlightCtrlParams.low_voltage_warning_0p1V");
  for (const auto& [index, text] : p.label_overrides) {
    if (index < 0 || index >= static_cast<int>(wire::mk::kAnalogCount) || text.size() > wire::mk::kLabelChars) {
      throw InputError("FlightCtrlParams.label_overrides[" + std::to_string(index) +
                       "]: index must be 0-31 and the label at most 16 characters, got '" + text + "'");
    }
  }
}

}  // namespace hexsim::flightctrl

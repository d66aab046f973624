#include "bridge/flightctrl/flightctrl_params.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "bridge/wire/serial_port.h"

namespace hexsim::flightctrl {
namespace {

// Throws naming `name` unless `value` is finite and > 0.
void CheckPositive(double value, const char* name) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(std::string("FlightCtrlParams.") + name + " must be finite and > 0, got " +
                                std::to_string(value));
  }
}

// Throws naming `name` unless `value` is finite and >= 0.
void CheckNonNegative(double value, const char* name) {
  if (!std::isfinite(value) || value < 0.0) {
    throw std::invalid_argument(std::string("FlightCtrlParams.") + name + " must be finite and >= 0, got " +
                                std::to_string(value));
  }
}

}  // namespace

void ValidateFlightCtrlParams(const FlightCtrlParams& p) {
  if (!wire::IsStandardBaud(p.baud)) {
    throw std::invalid_argument("FlightCtrlParams.baud " + std::to_string(p.baud) +
                                " is not a standard serial rate");
  }
  CheckPositive(p.loop_period_s, "loop_period_s");
  CheckPositive(p.debug_lapse_s, "debug_lapse_s");
  CheckPositive(p.external_timeout_s, "external_timeout_s");
  CheckPositive(p.motor_test_timeout_s, "motor_test_timeout_s");
  if (p.external_control < 0 || p.external_control > 255) {
    throw std::invalid_argument("FlightCtrlParams.external_control must be 0-255, got " +
                                std::to_string(p.external_control));
  }
  CheckNonNegative(p.stick_p, "stick_p");
  CheckPositive(p.angle_rad_per_stick_unit, "angle_rad_per_stick_unit");
  CheckPositive(p.yaw_rate_rad_s_per_stick_unit, "yaw_rate_rad_s_per_stick_unit");
  CheckPositive(p.gas_min_unit, "gas_min_unit");
  CheckPositive(p.gas_max_unit, "gas_max_unit");
  if (p.gas_min_unit >= p.gas_max_unit || p.gas_max_unit > 255.0) {
    throw std::invalid_argument("FlightCtrlParams: need 0 < gas_min_unit < gas_max_unit <= 255, got " +
                                std::to_string(p.gas_min_unit) + " and " + std::to_string(p.gas_max_unit));
  }
  CheckPositive(p.motor_resolution_unit, "motor_resolution_unit");
  CheckNonNegative(p.angle_gain_unit_per_rad, "angle_gain_unit_per_rad");
  CheckNonNegative(p.rate_gain_unit_per_rad_s, "rate_gain_unit_per_rad_s");
  CheckNonNegative(p.angle_integral_gain_unit_per_rad_s, "angle_integral_gain_unit_per_rad_s");
  CheckNonNegative(p.angle_integral_limit_unit, "angle_integral_limit_unit");
  CheckNonNegative(p.attitude_limit_unit, "attitude_limit_unit");
  CheckNonNegative(p.yaw_rate_gain_unit_per_rad_s, "yaw_rate_gain_unit_per_rad_s");
  CheckNonNegative(p.yaw_rate_integral_gain_unit_per_rad, "yaw_rate_integral_gain_unit_per_rad");
  CheckNonNegative(p.yaw_limit_unit, "yaw_limit_unit");
  CheckNonNegative(p.integrator_min_gas_unit, "integrator_min_gas_unit");
  if (!std::isfinite(p.acc_correction_tau_s)) {
    throw std::invalid_argument("FlightCtrlParams.acc_correction_tau_s must be finite");
  }
  CheckNonNegative(p.acc_correction_window, "acc_correction_window");
  CheckNonNegative(p.battery_voltage_V, "battery_voltage_V");
  for (const auto& [index, text] : p.label_overrides) {
    if (index < 0 || index >= static_cast<int>(wire::mk::kAnalogCount) || text.size() > wire::mk::kLabelChars) {
      throw std::invalid_argument("FlightCtrlParams.label_overrides[" + std::to_string(index) +
                                  "]: index must be 0-31 and the label at most 16 characters, got '" + text + "'");
    }
  }
}

}  // namespace hexsim::flightctrl

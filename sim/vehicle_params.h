// Vehicle physics parameters, read from models/hexakopter.xml <custom><numeric>.
#pragma once

#include <array>
#include <stdexcept>
#include <string>

namespace hexsim::sim {

inline constexpr int kNumRotors = 6;
/// One value per rotor; index 0 is motor 1 of eq. (16).
using RotorArray = std::array<double, kNumRotors>;

/// Bad model input: the message names the file and the missing or malformed item.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The HexaKopter's physics constants (report Section II-B). Omega is in MikroKopter
/// motor units (0-255), as in the report's k_F and lambda_1.
struct VehicleParams {
  double mass_kg = 0.0;          ///< total mass (from the MuJoCo model's body masses)
  double k_F = 0.0;              ///< thrust per omega^2 [N / unit^2]
  double k_M = 0.0;              ///< reaction torque per omega^2 [N m / unit^2]
  double lambda_1 = 0.0;         ///< rotor drag per (omega * speed) [N / (unit m/s)]
  double lambda_2_prime = 0.0;   ///< eq. (8) lambda_2' [N / (unit rad/s)]
  double mu_1 = 0.0;             ///< drag moment per (omega * speed) [N m / (unit m/s)]
  double mu_2_prime = 0.0;       ///< drag moment per (omega * rate) [N m / (unit rad/s)]
  double k_m_per_s = 0.0;        ///< motor first-order rate, eq. (15) [1/s]
  double motor_min = 8.0;        ///< Gas_Min, setpoint lower clamp [unit]
  double motor_max = 230.0;      ///< Gas_Max, setpoint upper clamp [unit]
  double arm_length_m = 0.0;     ///< l_1, centre A to each motor hub
  double alpha_rad = 0.0;        ///< arm angle of Fig. 1 (l_2 = l_1 sin alpha, l_3 = l_1 cos alpha)
  double h_m = 0.0;              ///< CoM below the geometric centre A
  RotorArray epsilon{};          ///< spin direction epsilon_i of eq. (2), +1 or -1
  double prop_radius_m = 0.0;    ///< propeller radius (ground effect)
  double omega_rad_s_per_unit = 0.0;  ///< propeller shaft speed per motor unit (rotor power, display)
  /// Per-rotor factor on k_F and k_M, i.e. on that rotor's thrust and reaction torque (a
  /// weaker or stronger motor and propeller; rotor drag and motor speed are unchanged).
  /// Not a model numeric: it comes from WorldOptions::motor_thrust_scale. 1 = as modelled.
  RotorArray motor_thrust_scale{1, 1, 1, 1, 1, 1};
};

}  // namespace hexsim::sim

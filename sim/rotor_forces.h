// The rotor-force model of eq. (1)-(3) and (7): thrust, rotor drag and moments per rotor.
//
// MuJoCo 2.2 has no plugin API, so the World evaluates this model before every physics
// step and hands the summed wrench to MuJoCo through xfrc_applied (see sim/world.h).
// Everything here is in the vehicle body frame FLU; k_b of the report (body down) is the
// negative of each rotor's thrust axis.
#pragma once

#include <Eigen/Core>
#include <array>

#include "sim/vehicle_params.h"

namespace hexsim::sim {

using RotorVectors = std::array<Eigen::Vector3d, kNumRotors>;

/// What the rotors see at one instant.
struct RotorInputs {
  RotorArray omega{};                        ///< motor speeds [unit]
  RotorArray thrust_gain{1, 1, 1, 1, 1, 1};  ///< ground-effect thrust factor per rotor [-]
  std::array<bool, kNumRotors> failed{};     ///< a failed rotor contributes nothing
  Eigen::Vector3d v_air_flu_m_s = Eigen::Vector3d::Zero();  ///< CoM velocity relative to the air, body FLU
  Eigen::Vector3d w_flu_rad_s = Eigen::Vector3d::Zero();    ///< body angular velocity Omega, body FLU
};

/// Total force and moment about the centre of mass, body frame.
struct BodyWrench {
  Eigen::Vector3d force_body_N = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_body_N_m = Eigen::Vector3d::Zero();
};

/// Sums eq. (1) and (2) over the rotors, each evaluated with its own hub velocity
/// v_i = v_air + Omega x r_i (eq. (7)) and perpendicular part x - (x.k_b) k_b (eq. (3)):
///   f_i = -gain_i s_i k_F omega_i^2 k_b - omega_i (lambda_1 v_i_perp - lambda_2 Omega x k_b)
///   m_i = -s_i k_M eps_i omega_i^2 k_b - omega_i (mu_1 v_i_perp + mu_2 Omega x k_b)
/// with s_i = params.motor_thrust_scale[i], the hub-referenced lambda_2 = lambda_2' -
/// lambda_1 h and mu_2 = mu_2' + mu_1 h (h = params.h_m, the modelled CoM depth: these are
/// properties of the rotors, which stay the same when the CoM is moved),
/// and returns sum f_i and sum (r_i x f_i + m_i). `r_rotor_com_body_m` are the hubs
/// relative to the (actual) CoM, `axis_rotor_body` the unit thrust axes (up).
BodyWrench RotorWrench(const VehicleParams& params, const RotorVectors& r_rotor_com_body_m,
                       const RotorVectors& axis_rotor_body, const RotorInputs& inputs);

}  // namespace hexsim::sim

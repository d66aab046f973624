#include "sim/rotor_forces.h"

#include <Eigen/Geometry>

namespace hexsim::sim {

BodyWrench RotorWrench(const VehicleParams& p, const RotorVectors& r_rotor_com_body_m,
                       const RotorVectors& axis_rotor_body, const RotorInputs& in) {
  // Hub-referenced rate constants from the CoM-referenced ones of eq. (8) via eq. (7).
  const double lambda_2 = p.lambda_2_prime - p.lambda_1 * p.h_m;
  const double mu_2 = p.mu_2_prime + p.mu_1 * p.h_m;
  BodyWrench w;
  for (int i = 0; i < kNumRotors; ++i) {
    const double omega = in.omega[i];
    if (in.failed[i] || omega == 0.0) continue;
    const Eigen::Vector3d k_b = -axis_rotor_body[i];
    const Eigen::Vector3d& r = r_rotor_com_body_m[i];
    // eq. (7): hub velocity through the air; eq. (3): its part perpendicular to k_b.
    const Eigen::Vector3d v_hub = in.v_air_flu_m_s + in.w_flu_rad_s.cross(r);
    const Eigen::Vector3d v_perp = v_hub - v_hub.dot(k_b) * k_b;
    const Eigen::Vector3d w_cross_k = in.w_flu_rad_s.cross(k_b);
    // eq. (1): thrust (with ground effect and the rotor's own scale) and rotor drag.
    const double scale = p.motor_thrust_scale[i];
    const Eigen::Vector3d f = -in.thrust_gain[i] * scale * p.k_F * omega * omega * k_b -
                              omega * (p.lambda_1 * v_perp - lambda_2 * w_cross_k);
    // eq. (2): reaction moment (scaled with the thrust) and drag moments.
    const Eigen::Vector3d m = -p.k_M * scale * p.epsilon[i] * omega * omega * k_b -
                              omega * (p.mu_1 * v_perp + mu_2 * w_cross_k);
    w.force_body_N += f;
    w.torque_body_N_m += r.cross(f) + m;
  }
  return w;
}

}  // namespace hexsim::sim

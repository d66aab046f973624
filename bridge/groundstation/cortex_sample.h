// One MoCap sample in NED / body FRD: what the Cortex stage hands to the Ground
// Station stage. Free of simulator types, so a Ground Station fed by a real MoCap
// system can use the Ground Station stage unchanged.
#pragma once

#include <Eigen/Core>

namespace hexsim::groundstation {

/// One MoCap sample in the report's frames.
struct CortexSample {
  double t_s = 0.0;                                          ///< time of the sample (sim time in hexsim) [s]
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();         ///< n, e, d of the CoM
  Eigen::Vector3d euler_rad = Eigen::Vector3d::Zero();       ///< phi, theta, psi; psi in [-pi, pi)
  Eigen::Vector3d v_frd_m_s = Eigen::Vector3d::Zero();       ///< u, v, w in body FRD (truth)
  Eigen::Vector3d w_frd_rad_s = Eigen::Vector3d::Zero();     ///< p, q, r in body FRD (truth)
};

/// Wraps an angle to [-pi, pi).
double WrapPi(double angle_rad);

/// The rotation R_ned_frd (body FRD to NED) of ZYX Euler angles `euler_rad` (phi,
/// theta, psi): R = Rz(psi) Ry(theta) Rx(phi), the matrix of eq. (14).
Eigen::Matrix3d RotationNedFromBody(const Eigen::Vector3d& euler_rad);

/// ZYX Euler angles (phi, theta, psi) of a rotation matrix R_ned_frd (body FRD to
/// NED): R = Rz(psi) Ry(theta) Rx(phi); theta in [-pi/2, pi/2], psi in [-pi, pi).
Eigen::Vector3d EulerZyxFromRotation(const Eigen::Matrix3d& R_ned_frd);

}  // namespace hexsim::groundstation

// The frames of hexsim and the conversions between them (Eigen only, no MuJoCo).
//
// The simulator speaks MuJoCo's frames, the flight software the report's:
//   world  MuJoCo's world frame of the room: x north, y west, z up.
//   NED    the report's inertial frame: x north, y east, z down.
//   FLU    the vehicle body frame of the MuJoCo model: x forward, y left, z up.
//   FRD    the report's body frame: i_b forward, j_b right, k_b down.
// world -> NED and FLU -> FRD are the same map T = diag(1, -1, -1): keep x, negate y
// and z. T is its own inverse, and it is a proper rotation (by pi about x, det T = +1),
// so it maps every kind of vector alike, polar or axial: positions, velocities,
// accelerations, specific forces and angular velocities. A rotation R_world_flu (FLU
// to world) becomes R_ned_frd = T R_world_flu T, and a yaw about world z (up) is minus
// the yaw psi about NED z (down).
//
// Every conversion of the simulator's truth to the report's frames and back goes
// through these functions; each is written so that it rounds exactly as the
// simulator's outputs were always computed (a sign flip is exact; the rotation is the
// dense product T R T).
#pragma once

#include <Eigen/Core>

namespace hexsim::sim {

/// Converts a vector given in MuJoCo's world frame (x north, y west, z up) to NED:
/// (x, -y, -z). For positions, velocities, accelerations and angular velocities alike.
inline Eigen::Vector3d NedFromWorld(const Eigen::Vector3d& x_world) {
  return {x_world.x(), -x_world.y(), -x_world.z()};
}

/// Converts a vector given in NED to MuJoCo's world frame: (x, -y, -z), the inverse
/// of NedFromWorld.
inline Eigen::Vector3d WorldFromNed(const Eigen::Vector3d& x_ned) {
  return {x_ned.x(), -x_ned.y(), -x_ned.z()};
}

/// Converts a vector given in body FLU (x forward, y left, z up) to body FRD:
/// (x, -y, -z). For velocities, angular rates and specific forces alike.
inline Eigen::Vector3d FrdFromFlu(const Eigen::Vector3d& x_flu) {
  return {x_flu.x(), -x_flu.y(), -x_flu.z()};
}

/// Converts a vector given in body FRD to body FLU: (x, -y, -z), the inverse of
/// FrdFromFlu.
inline Eigen::Vector3d FluFromFrd(const Eigen::Vector3d& x_frd) {
  return {x_frd.x(), -x_frd.y(), -x_frd.z()};
}

/// Converts the attitude R_world_flu (maps FLU vectors to world vectors) to R_ned_frd
/// (maps FRD vectors to NED vectors): T R_world_flu T. A rotation in, a rotation out;
/// no normalisation is done.
inline Eigen::Matrix3d NedFrdFromWorldFlu(const Eigen::Matrix3d& R_world_flu) {
  const Eigen::Matrix3d flip = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  return flip * R_world_flu * flip;
}

/// Converts the attitude R_ned_frd to R_world_flu: T R_ned_frd T, the inverse of
/// NedFrdFromWorldFlu.
inline Eigen::Matrix3d WorldFluFromNedFrd(const Eigen::Matrix3d& R_ned_frd) {
  const Eigen::Matrix3d flip = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
  return flip * R_ned_frd * flip;
}

/// Converts the heading psi of a level body (its yaw about NED z, down) to the yaw
/// about MuJoCo's world z (up): -psi.
inline double WorldYawFromNedYaw(double psi_rad) { return -psi_rad; }

/// Converts the yaw of a level body about MuJoCo's world z (up) to its heading psi
/// about NED z (down): -yaw, the inverse of WorldYawFromNedYaw.
inline double NedYawFromWorldYaw(double yaw_world_rad) { return -yaw_world_rad; }

}  // namespace hexsim::sim

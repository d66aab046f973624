// Test helper: builds sim::TruthState (MuJoCo frames) from a pose given in NED/FRD,
// the inverse of the Cortex stage's conversion, written independently of it.
#pragma once

#include <Eigen/Geometry>
#include <cmath>

#include "sim/truth_state.h"

namespace hexsim::groundstation::testing {

/// R_ned_frd = Rz(psi) Ry(theta) Rx(phi) built from elementary rotations.
inline Eigen::Matrix3d NedFromBody(double phi, double theta, double psi) {
  return (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// Truth at `t_s` for a body at NED position `p_ned`, Euler angles (phi, theta, psi),
/// body FRD velocity `v_frd` and rates `w_frd`.
inline sim::TruthState TruthFromNed(double t_s, const Eigen::Vector3d& p_ned, double phi,
                                    double theta, double psi,
                                    const Eigen::Vector3d& v_frd = Eigen::Vector3d::Zero(),
                                    const Eigen::Vector3d& w_frd = Eigen::Vector3d::Zero()) {
  const Eigen::Matrix3d S = Eigen::Vector3d(1, -1, -1).asDiagonal();
  sim::TruthState truth;
  truth.t_s = t_s;
  truth.p_world_m = S * p_ned;
  truth.q_world_flu = Eigen::Quaterniond(S * NedFromBody(phi, theta, psi) * S);
  truth.v_flu_m_s = S * v_frd;
  truth.w_flu_rad_s = S * w_frd;
  truth.v_world_m_s = truth.q_world_flu * truth.v_flu_m_s;
  return truth;
}

}  // namespace hexsim::groundstation::testing

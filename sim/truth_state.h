// The simulator's ground truth of the vehicle, as plain data (Eigen only, no MuJoCo):
// what sim::World produces and what the FlightCtrl and Ground Station emulators
// consume, so that they need not link the physics. MuJoCo's frames (sim/frames.h):
// world x north, y west, z up; body FLU.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/vehicle_params.h"

namespace hexsim::sim {

/// Ground truth of the vehicle at one instant, in MuJoCo's frames.
///
/// Positions and velocities are those of the modelled centre of mass: the body-fixed
/// point where models/hexakopter.xml puts the CoM, to which the MoCap pose, the renderer
/// and the flight software's model refer. It is the true CoM unless the World was loaded
/// with a WorldOptions::com_offset_flu_m; the true CoM is then that offset (body FLU)
/// away, and this point is what a MoCap system calibrated on the nominal vehicle reports.
struct TruthState {
  double t_s = 0.0;                                                 ///< sim time [s]
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();              ///< modelled CoM position, world (z up)
  Eigen::Quaterniond q_world_flu = Eigen::Quaterniond::Identity();  ///< body FLU -> world
  Eigen::Vector3d v_flu_m_s = Eigen::Vector3d::Zero();              ///< modelled CoM velocity in body FLU
  Eigen::Vector3d v_world_m_s = Eigen::Vector3d::Zero();            ///< modelled CoM velocity in world
  Eigen::Vector3d w_flu_rad_s = Eigen::Vector3d::Zero();            ///< angular velocity, body FLU
  Eigen::Vector3d f_imu_flu_m_s2 = Eigen::Vector3d::Zero();         ///< specific force at the IMU site, body FLU
  RotorArray omega{};      ///< motor speeds, MikroKopter motor units (0-255)
  RotorArray omega_des{};  ///< clamped motor setpoints in force
  bool on_ground = false;  ///< landing gear touching the floor
  double battery_V = 0.0;          ///< battery terminal voltage [V]
  double battery_current_A = 0.0;  ///< current drawn from the battery [A]
  double battery_soc = 1.0;        ///< battery state of charge [0-1]
};

}  // namespace hexsim::sim

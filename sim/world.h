// The simulated world: the MoCap room with the HexaKopter in it, stepped by MuJoCo.
//
// This is the physics core's public API. Everything here speaks MuJoCo's native
// frame: world z up (x, y horizontal), body frame x forward, y left, z up (FLU).
// The conversion to NED/FRD happens once, in the Ground Station emulator's Cortex
// stage, and (for the IMU) inside the FlightCtrl emulator's board-axis model.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <string>

#include "sim/vehicle_params.h"

namespace hexsim::sim {

inline constexpr int kNumRotors = 6;
using RotorArray = std::array<double, kNumRotors>;

/// Optional environment effects; each is off unless a caller turns it on.
struct EnvironmentOptions {
  Eigen::Vector3d wind_world_m_s = Eigen::Vector3d::Zero();  ///< constant wind (world frame)
  double gust_std_m_s = 0.0;         ///< std of the gust velocity (first-order Gauss-Markov), 0 = off
  double gust_tau_s = 2.0;           ///< correlation time of the gusts
  bool ground_effect = false;        ///< thrust gain near the floor (Cheeseman-Bennett)
  uint64_t seed = 1;                 ///< seeds the gust process
};

/// Options for loading the world.
struct WorldOptions {
  double timestep_s = 0.001;  ///< physics step (1 kHz default); overrides the MJCF option
  EnvironmentOptions environment;
};

/// Ground truth of the vehicle at one instant, in MuJoCo's frames.
struct TruthState {
  double t_s = 0.0;                                               ///< sim time
  Eigen::Vector3d p_world_m = Eigen::Vector3d::Zero();            ///< CoM position, world (z up)
  Eigen::Quaterniond q_world_body = Eigen::Quaterniond::Identity();  ///< body FLU -> world
  Eigen::Vector3d v_body_m_s = Eigen::Vector3d::Zero();           ///< CoM velocity in body FLU
  Eigen::Vector3d v_world_m_s = Eigen::Vector3d::Zero();          ///< CoM velocity in world
  Eigen::Vector3d w_body_rad_s = Eigen::Vector3d::Zero();         ///< angular velocity, body FLU
  Eigen::Vector3d f_imu_body_m_s2 = Eigen::Vector3d::Zero();      ///< specific force at the IMU site, body FLU
  RotorArray omega{};        ///< motor speeds, MikroKopter motor units (0-255)
  RotorArray omega_des{};    ///< clamped motor setpoints in force
  bool on_ground = false;    ///< landing gear touching the floor
};

/// The room and vehicle as a MuJoCo model and data, the rotor-force "plugin" and the
/// motor model. Not copyable; one World per simulation.
class World {
 public:
  /// Loads `room_xml_path` (which includes the vehicle) and reads the vehicle
  /// parameters from its <custom><numeric> entries.
  /// Throws ModelError naming the file and the missing or malformed item.
  static std::unique_ptr<World> Load(const std::string& room_xml_path,
                                     const WorldOptions& options = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Vehicle parameters read from the model (read-only).
  const VehicleParams& params() const;

  /// Sets the six motor setpoints in motor units; each is clamped to
  /// [motor_min, motor_max] (Gas_Min..Gas_Max). Index 0 is motor 1 of eq. (16).
  void SetMotorSetpoints(const RotorArray& omega_des);
  /// Marks motor `index` (0-5) as failed (no thrust, no torque) or healthy.
  void SetMotorFailed(int index, bool failed);
  /// Replaces the environment options (wind, gusts, ground effect) from now on.
  void SetEnvironment(const EnvironmentOptions& environment);
  /// Places the vehicle at rest at `p_world_m` with heading `yaw_rad` (about world z),
  /// motors at `omega` (all six). Resets time to 0.
  void Reset(const Eigen::Vector3d& p_world_m, double yaw_rad, double omega);
  /// Places the vehicle at rest on its landing gear on the floor at (x, y), motors stopped.
  void ResetOnFloor(double x_m, double y_m, double yaw_rad);

  /// Advances one physics step (rotor forces, motor model, mj_step).
  void Step();
  /// Steps until time() >= t_s (no step if already there).
  void StepTo(double t_s);

  double time_s() const;
  double timestep_s() const;
  /// The truth at the current instant (computed on demand; cheap).
  TruthState Truth() const;

  /// MuJoCo model and data, for the renderer and for tests. The data must not be
  /// stepped by anyone but this class.
  const mjModel* model() const;
  const mjData* data() const;

 private:
  World();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexsim::sim

// The simulated world: the MoCap room with the HexaKopter in it, stepped by MuJoCo.
//
// This is the physics core's public API. Everything here speaks MuJoCo's native
// frame: world x north, y west, z up, body frame x forward, y left, z up (FLU).
// sim/frames.h converts to NED/FRD; the truth is converted in the Ground Station
// emulator's Cortex stage and (for the IMU) in the FlightCtrl emulator's board axes.
//
// The rotor-force "plugin": MuJoCo 2.2 has no plugin API, and its mjcb_passive hook is a
// process-wide function pointer. The World therefore splits every step: after MuJoCo's
// position and velocity stages (mj_step1) it evaluates the rotor model of eq. (1)-(3), (7)
// (sim/rotor_forces.h) for the current state, writes the summed wrench about the centre of
// mass into xfrc_applied of the vehicle body, and lets MuJoCo finish the step. Forces that
// act at the six rotor sites are thereby applied exactly (a rigid body sees only the total
// force and the total moment about its CoM). The state the World leaves after each step is
// complete and consistent at the new time: kinematics, contacts, rotor forces and
// accelerations (qacc) all belong to qpos/qvel, so truth (including the specific force)
// needs no extra MuJoCo call.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "sim/battery.h"
#include "sim/environment.h"
#include "sim/model_params.h"
#include "sim/truth_state.h"
#include "sim/vehicle_params.h"

namespace hexsim::sim {

/// Options for loading the world.
struct WorldOptions {
  double timestep_s = 0.001;  ///< physics step (1 kHz default); overrides the MJCF option
  EnvironmentOptions environment;
  /// Replaces <custom><numeric> scalars by name (e.g. "k_F"); the key "mass_kg" sets the
  /// vehicle mass instead (mass and inertia scaled together). Geometric items (arm_length,
  /// alpha, h) must still agree with the model's geometry.
  std::map<std::string, double> param_overrides;
  /// Multiplies the vehicle's rotational inertia about its CoM per body axis (FLU x, y,
  /// z), mass unchanged, after any mass_kg (ScaleVehicleInertia). Each finite and > 0.
  Eigen::Vector3d inertia_scale = Eigen::Vector3d::Ones();
  /// Moves the vehicle's centre of mass by this vector in the body frame (FLU) [m]; the
  /// geometry (rotor hubs, landing gear, IMU, MoCap markers) stays, so the rotor forces
  /// act about the moved CoM (equal rotor speeds give a moment F x offset) and the
  /// inertia about the CoM is kept. Positions and velocities in and out of the World
  /// stay those of the modelled CoM (see TruthState). Finite and shorter than arm_length.
  Eigen::Vector3d com_offset_flu_m = Eigen::Vector3d::Zero();
  /// Multiplies each rotor's thrust and reaction torque (VehicleParams::motor_thrust_scale;
  /// index 0 is motor 1), e.g. 0.85 for a weak motor. Each finite and >= 0.
  RotorArray motor_thrust_scale{1, 1, 1, 1, 1, 1};
  /// The flight pack (sim/battery.h) or, when not enabled, the ideal supply at the
  /// model's battery_nominal_voltage_V.
  BatteryOptions battery;
};

/// The room and vehicle as a MuJoCo model and data, the rotor-force "plugin" and the
/// motor model. Not copyable; one World per simulation.
class World {
 public:
  /// Loads `room_xml_path` (which includes the vehicle) and reads the vehicle
  /// parameters from its <custom><numeric> entries. The vehicle starts where the model
  /// puts it (on the floor at the origin for mocap_room.xml), at rest, motors off, t = 0.
  /// Throws ModelError naming the file and the missing or malformed item (also for a
  /// MuJoCo compiler warning, an integrator other than Euler, a bad override or an
  /// inertia_scale that leaves no physical inertia), and hexsim::InputError for a timestep
  /// outside (0, 0.01] s, bad environment options, an inertia_scale, com_offset_flu_m
  /// or motor_thrust_scale outside what WorldOptions documents, or a bad battery value
  /// (the message names the key).
  static std::unique_ptr<World> Load(const std::string& room_xml_path,
                                     const WorldOptions& options = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Vehicle parameters read from the model (read-only).
  const VehicleParams& params() const;
  /// The flight pack in use: the model's battery numerics with the options' values.
  const BatteryParams& battery_params() const;
  /// The supply at the current instant: terminal voltage, current and state of charge
  /// (the ideal supply: nominal voltage, the current the rotors need at it, SoC 1).
  const BatteryState& battery() const;

  /// Sets the six motor setpoints in motor units; each is clamped to
  /// [motor_min, motor_max] (Gas_Min..Gas_Max), except that a setpoint <= 0 (or NaN)
  /// switches the motor off (target 0, as when disarmed). Index 0 is motor 1 of eq. (16).
  /// The motors follow from the next Step() on.
  void SetMotorSetpoints(const RotorArray& omega_des);
  /// The six setpoints in effect (after the clamp), motor units.
  const RotorArray& motor_setpoints() const;
  /// Sets the six motor speeds and their setpoints at once (each through the same clamp as
  /// SetMotorSetpoints), effective immediately: the rotor forces are recomputed for the
  /// current state. For initial states in flight and for tests.
  void SetMotorSpeeds(const RotorArray& omega);
  /// Marks motor `index` (0-5) as failed (no thrust, no torque; it spins down at the rate
  /// k_m) or healthy, from the next Step() on. Aborts on an index outside 0-5.
  void SetMotorFailed(int index, bool failed);
  /// Replaces the environment options (wind, gusts, ground effect), effective immediately
  /// (the rotor forces are recomputed), and restarts the gust process from options.seed.
  /// Throws hexsim::InputError on bad options.
  void SetEnvironment(const EnvironmentOptions& environment);
  /// MuJoCo compiler warning, an integrator other than Euler, a bad override or an
  /// inertia_scale that leaves no physical inertia), and hexsim::InputError for a timestep
  /// outside (0, 0.01] s, bad environment options, an inertia_scale, com_offset_flu_m
  /// or motor_thrust_scale outside what WorldOptions documents, or a bad battery value
  /// (the message names the key).
  void Reset(const Eigen::Vector3d& p_world_m, double yaw_rad, double omega);
  /// Places the vehicle at rest on its landing gear on the floor at (x, y), motors stopped,
  /// settled into its contact equilibrium, the battery at its initial state of charge;
  /// resets time to 0. Without a floor geom in the
  /// model the feet are placed at z = 0 and not settled.
  void ResetOnFloor(double x_m, double y_m, double yaw_rad);
  /// Sets the position and velocity of the vehicle's modelled CoM (as TruthState reports
  /// them), its attitude and body rates, keeping time, motors and environment; for tests
  /// and scenario initial states. `q_world_flu` is normalised.
  void SetState(const Eigen::Vector3d& p_world_m, const Eigen::Quaterniond& q_world_flu,
                const Eigen::Vector3d& v_world_m_s, const Eigen::Vector3d& w_flu_rad_s);

  /// Advances one physics step: integrates MuJoCo's accelerations, advances the motors
  /// (eq. (15), exact, toward setpoint x terminal voltage / nominal voltage), the
  /// battery's state of charge (with the current at the step's start) and the gusts, then
  /// computes kinematics, contacts, rotor forces, the supply and accelerations at the
  /// new time.
  void Step();
  /// Steps until time_s() >= t_s (no step if already there). Time is kept as an integer
  /// number of steps, so StepTo(k * timestep_s()) lands exactly on step k.
  void StepTo(double t_s);

  /// Simulation time: number of steps since the last reset times timestep_s().
  double time_s() const;
  /// The physics step of the model [s].
  double timestep_s() const;
  /// The magnitude of gravity in the room model's <option gravity>, which points along
  /// MuJoCo's -z [m/s^2]: the one value of g on the simulator's side.
  double gravity_m_s2() const;
  /// The truth at the current instant (computed on demand; cheap).
  TruthState Truth() const;

  /// The MuJoCo model the physics steps and its data, for tests. It has only the
  /// geoms that can collide (compiled with discardvisual, the bodies' inertia that of
  /// the full model), so its geom ids are not those of visual_model(). The data must
  /// not be stepped by anyone but this class.
  const mjModel* model() const;
  const mjData* data() const;
  /// The model as written, every visual geom included, for the renderer: the same
  /// bodies, joints and qpos layout as model().
  const mjModel* visual_model() const;

 private:
  World();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexsim::sim

// Reading and checking the vehicle's parameters and geometry from a compiled MuJoCo model.
//
// The vehicle's physics constants live in models/hexakopter.xml as <custom><numeric>
// entries; its geometry (rotor hubs, IMU, centre of mass) comes from the compiled model.
// Everything here is in the vehicle body frame of the model (FLU, origin at the body frame).
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <map>
#include <string>
#include <vector>

#include "sim/battery.h"
#include "sim/vehicle_params.h"

namespace hexsim::sim {

/// The MoCap room with the vehicle, as shipped in the source tree's models/ folder.
std::string DefaultRoomModelPath();
/// The vehicle alone (no floor), as shipped in the source tree's models/ folder.
std::string DefaultVehicleModelPath();

/// Names the physics core looks up in the model.
inline constexpr const char* kVehicleBodyName = "hexakopter";
inline constexpr const char* kImuSiteName = "imu";
inline constexpr const char* kFloorGeomName = "floor";
/// Key of WorldOptions::param_overrides that sets the vehicle mass (kg) instead of a
/// <custom> numeric; the body's mass and inertia are scaled together.
inline constexpr const char* kMassOverrideKey = "mass_kg";

/// Where the vehicle's rotors and IMU are, read once from the compiled model.
struct VehicleGeometry {
  int body_id = -1;                 ///< the vehicle's body
  int qpos_adr = -1;                ///< its free joint in qpos (position, then quaternion)
  int dof_adr = -1;                 ///< its free joint in qvel (linear world, angular body)
  Eigen::Vector3d com_body_m = Eigen::Vector3d::Zero();  ///< CoM in the body frame
  std::array<Eigen::Vector3d, kNumRotors> r_rotor_com_body_m;  ///< hub minus CoM, body frame
  std::array<Eigen::Vector3d, kNumRotors> axis_rotor_body;     ///< unit thrust axis (site z, up)
  Eigen::Vector3d r_imu_com_body_m = Eigen::Vector3d::Zero();  ///< IMU site minus CoM, body frame
  int floor_geom_id = -1;           ///< the floor plane, -1 if the model has none
  double floor_z_m = 0.0;           ///< world height of the floor surface (0 without a floor)
};

/// Reads every vehicle <custom><numeric> of `model`, applies `overrides` (name -> value;
/// the key "mass_kg" is handled by ScaleVehicleMass, not here) and checks each value is
/// present, finite and in range. `source` is the model file, used in messages.
/// Throws ModelError naming `source` and the missing, malformed or unknown item.
VehicleParams ReadVehicleParams(const mjModel* model, const std::string& source,
                                const std::map<std::string, double>& overrides = {});

/// Reads the flight pack from the battery_* <custom><numeric> entries of `model`
/// (battery_cells, battery_capacity_mAh, battery_internal_resistance_ohm,
/// battery_efficiency, battery_avionics_current_A, battery_nominal_voltage_V, and the
/// per-cell table battery_ocv_soc / battery_ocv_cell_V, the same length), with
/// initial_soc 1. Throws ModelError naming `source` and the missing, malformed or
/// invalid item.
BatteryParams ReadBatteryParams(const mjModel* model, const std::string& source);

/// Finds the vehicle body, its free joint, the sites rotor1..rotor6 and imu, and the floor.
/// Throws ModelError naming `source` and the missing or misplaced item.
VehicleGeometry ReadVehicleGeometry(const mjModel* model, const std::string& source);

/// Checks that arm_length, alpha and h of `params` agree with the rotor sites and the
/// centre of mass in `geometry` (1 mm, 1 mrad), and that the rotors are numbered as in
/// eq. (16) (rotor i at (i-1) x 60 deg clockwise from forward, seen from above).
/// Throws ModelError naming `source`, the item and both values.
void CheckVehicleGeometry(const VehicleParams& params, const VehicleGeometry& geometry,
                          const std::string& source);

/// Scales the vehicle body's mass and inertia so that its mass becomes `mass_kg` and
/// recomputes the model's derived constants. Throws ModelError naming `source` unless
/// `mass_kg` is finite and positive.
void ScaleVehicleMass(mjModel* model, int body_id, double mass_kg, const std::string& source);

/// Multiplies the vehicle body's rotational inertia about its centre of mass per body
/// axis: with I the inertia tensor in body FLU and D = diag(sqrt(scale_flu)), the body
/// gets D I D (each moment I_jj times scale_j, each product I_jk times
/// sqrt(scale_j scale_k)), so that a torque about body axis j alone gives an angular
/// acceleration about j of 1/scale_j times the unscaled one. Mass and centre of mass are
/// unchanged; derived constants are recomputed. Precondition: every scale is finite and
/// > 0 (checked, aborts). Throws ModelError naming `source` when the scaled principal
/// moments violate the triangle inequality (no rigid body has such an inertia).
void ScaleVehicleInertia(mjModel* model, int body_id, const Eigen::Vector3d& scale_flu,
                         const std::string& source);

/// Moves the vehicle body's centre of mass by `offset_flu_m` in the body frame (FLU),
/// keeping its mass and its inertia about the centre of mass; every geom and site stays
/// where it is in the body frame, so the rotor hubs, the landing gear and the IMU do not
/// move. Recomputes the derived constants. Precondition: the offset is finite (checked,
/// aborts).
void OffsetVehicleCom(mjModel* model, int body_id, const Eigen::Vector3d& offset_flu_m);

/// The names WorldOptions::param_overrides accepts: every scalar <custom> numeric the
/// vehicle model must have, then kMassOverrideKey.
std::vector<std::string> VehicleOverrideNames();

/// The values of the vehicle model that a scenario's `vehicle:` and `battery:` keys
/// replace, as the model itself gives them.
struct ModelNominals {
  std::map<std::string, double> vehicle;  ///< every VehicleOverrideNames() entry; mass_kg: the vehicle's mass
  BatteryParams battery;                  ///< the flight pack of the battery_* numerics
};

/// Compiles the room model at `room_xml_path` and reads its ModelNominals. Throws
/// ModelError naming the file and the missing or malformed item.
ModelNominals ReadModelNominals(const std::string& room_xml_path);

/// Gives `to` the body masses, centres of mass and inertias (and the model statistics)
/// of `from`, with the frame shortcuts that depend on them, and recomputes its derived
/// constants. Precondition: the two models have the same bodies and joints (checked,
/// aborts).
void CopyBodyInertia(const mjModel& from, mjModel* to);

}  // namespace hexsim::sim

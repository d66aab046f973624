// Scenario files: what a closed-loop run flies, the world it flies in, how its
// sensors and links are corrupted, which faults strike when, and what it must show.
// The schema is documented in scenarios/README.md; every key is checked, and a bad
// file gets an InputError naming the file, the line and the key.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "bridge/flightctrl/flightctrl_params.h"
#include "bridge/flightctrl/imu_model.h"
#include "bridge/flightctrl/rc_transmitter.h"
#include "bridge/groundstation/gs_emulator.h"
#include "sim/app/fault_schedule.h"
#include "sim/app/metrics.h"
#include "sim/world.h"

namespace hexsim::app {

/// Video settings of a run (`render:` block; `hexsim run --video` turns it on).
struct RenderSettings {
  bool enabled = false;
  std::string view = "chase";  ///< chase | top | room:N (MoCap camera N, 1-8)
  int width = 640;
  int height = 480;
  double fps = 30.0;
  bool overlays = true;
};

/// Where and how the vehicle starts.
struct InitialState {
  Eigen::Vector3d p_ned_m = Eigen::Vector3d(0.0, 0.0, 0.0);  ///< on the floor: d is ignored
  double psi_rad = 0.0;
  bool on_floor = true;
};

/// Everything a run needs from its scenario file.
struct Scenario {
  std::string file;         ///< path it was read from
  std::string name;
  std::string description;
  double duration_s = 30.0;
  uint64_t seed = 1;
  sim::WorldOptions world;                      ///< timestep and environment
  std::map<std::string, double> vehicle;        ///< overrides of model <custom> parameters
  InitialState initial;
  flightctrl::RcScript rc;
  flightctrl::FlightCtrlParams flightctrl;
  flightctrl::ImuParams imu;
  double mocap_rate_hz = 200.0;                 ///< Cortex stage rate (also truth.csv)
  groundstation::GroundStationEmulatorParams ground_station;
  YAML::Node fsw;                               ///< overrides merged into the hexfsw config
  std::vector<FaultSpec> faults;
  std::vector<ExpectBound> expect;
  MetricsOptions metrics;
  RenderSettings render;
  YAML::Node resolved;                          ///< the scenario tree after --set overrides
};

/// Reads and validates a scenario file. `set_overrides` are "key.path=value" strings
/// applied to the YAML tree before validation (`hexsim run --set`). Throws InputError
/// naming the file, line and key for any unknown key, wrong type or bad value.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& set_overrides = {});

/// Applies one "a.b.c=value" override to `root` (creating maps as needed; the value is
/// parsed as YAML, so numbers, booleans and lists work). Throws InputError on a bad form.
void ApplySetOverride(YAML::Node& root, const std::string& assignment);

/// Deep-merges `overrides` into `base` (maps merge key by key, anything else replaces).
void MergeYaml(YAML::Node& base, const YAML::Node& overrides);

}  // namespace hexsim::app

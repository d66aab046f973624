// Scenario files: what a closed-loop run flies, the world it flies in, how its
// sensors and links are corrupted, which faults strike when, and what it must show.
// The schema is declared once, in VisitScenario() (sim/app/scenario.cc) from the
// components' own schemas (bridge/schema/schema.h), and documented in
// scenarios/README.md; every key is checked, and a bad file gets an InputError naming
// the file, the line and the key.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "bridge/flightctrl/flightctrl_params.h"
#include "bridge/wire/check.h"
#include "bridge/flightctrl/imu_model.h"
#include "bridge/flightctrl/rc_transmitter.h"
#include "bridge/groundstation/gs_emulator.h"
#include "sim/app/dispersion.h"
#include "sim/app/fault_schedule.h"
#include "sim/app/metrics.h"
#include "sim/model_params.h"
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

/// The transmitter script of a scenario that leaves `rc:` out: arm at 0.5 s, the
/// rest RcScript's defaults.
/// The world of a scenario that leaves `battery:` out: the vehicle flies the model's
/// LiPo pack from full charge, as the real one does (`battery: none` for the ideal supply).
inline sim::WorldOptions DefaultScenarioWorld() {
  sim::WorldOptions world;
  world.battery.enabled = true;
  return world;
}

inline flightctrl::RcScript DefaultScenarioRc() {
  flightctrl::RcScript rc;
  rc.arm_time_s = 0.5;
  return rc;
}

/// A statistical golden (`golden:` section; sim/app/suite.h): `hexsim test` flies the
/// scenario for `seeds` seeds from `first_seed` and compares each metric's distribution
/// with the golden file's, at a false-alarm rate of `false_alarm_rate` for the whole
/// scenario (fewer metrics: a smaller change is seen). seeds = 0: one flight against
/// one run's golden metrics.
struct GoldenSettings {
  int seeds = 0;
  uint64_t first_seed = 1;
  double false_alarm_rate = 0.01;
  std::vector<std::string> metrics;  ///< the metrics compared (empty: GoldenMetricPaths, sim/app/suite.h)
};

/// Everything a run needs from its scenario file.
struct Scenario {
  std::string file;         ///< path it was read from
  std::string name;
  std::string description;
  double duration_s = 30.0;
  uint64_t seed = 1;
  sim::WorldOptions world = DefaultScenarioWorld();  ///< timestep, environment, battery, `vehicle:` overrides
  InitialState initial;
  flightctrl::RcScript rc = DefaultScenarioRc();
  flightctrl::FlightCtrlParams flightctrl;
  bool imu_noise_free = false;                  ///< `imu.noise_free`: every IMU error term off first
  flightctrl::ImuParams imu;
  double mocap_rate_hz = 200.0;                 ///< Cortex stage rate (also truth.csv)
  groundstation::GroundStationEmulatorParams ground_station;
  YAML::Node fsw;                               ///< overrides merged into the hexfsw config
  /// Where each key path of `fsw` ("fsw.estimator.R_cam_var", its maps and list elements
  /// included) came from, for messages: "FILE:LINE:COLUMN" in the scenario file, or the
  /// `--set` argument or the dispersion that gave its value.
  std::map<std::string, std::string> fsw_origins;
  std::vector<FaultSpec> faults;
  std::vector<ExpectBound> expect;
  MetricsOptions metrics;
  RenderSettings render;
  GoldenSettings golden;
  /// The values its `dispersions:` drew for its seed (in place in the fields above).
  std::vector<DrawnValue> dispersed;
};

/// The `expect:` mapping (metric path -> {min, max}, at least one of them), as scenario
/// and sweep files write it.
template <class V>
void VisitExpectBounds(V& v, std::vector<ExpectBound>& expect) {
  constexpr double kBig = 1e300;
  v.KeyedList("expect", expect, &ExpectBound::metric, [&](ExpectBound& b) {
    if (V::kReads || b.min > -kBig) v.Num("min", b.min, -kBig, kBig);
    if (V::kReads || b.max < kBig) v.Num("max", b.max, -kBig, kBig);
    if constexpr (V::kReads) {
      if (b.min == -kBig && b.max == kBig) throw v.Error("", "needs min or max");
    }
  });
}

/// True for a YAML file that lives among scenarios but is not one: a sweep file
/// (`*.sweep.yaml`, sim/app/sweep.h), a tune file (`*.tune.yaml`, sim/app/tune.h), a
/// replay spec (`*.replay.yaml`, sim/app/paper.h) or a data file (`*.values.yaml`, such
/// as scenarios/paper/report.values.yaml). Searches for scenario files skip them.
inline bool IsScenarioCompanionFile(const std::string& path) {
  for (const char* suffix : {".sweep.yaml", ".tune.yaml", ".replay.yaml", ".values.yaml"}) {
    const std::string s(suffix);
    if (path.size() >= s.size() && path.compare(path.size() - s.size(), s.size(), s) == 0) return true;
  }
  return false;
}

/// Source-tree default of the flight-software config, used when none is given.
std::string DefaultFswConfigPath();

/// Reads and validates a scenario file. `set_overrides` are "key.path=value" strings
/// applied to the YAML tree before validation (`hexsim run --set`). Its `dispersions:`
/// (sim/app/dispersion.h) are then drawn for its seed and put in place, scaling the
/// vehicle model `room_model_path`'s values where the scenario leaves a `vehicle:` or
/// `battery:` key to it. Its `fsw:` overrides are checked by hexfsw's own reader, merged
/// into the hexfsw config at `fsw_config_path` (EffectiveFswConfig). Throws InputError
/// naming the file, line and key (or the override, or the dispersion that drew it) for
/// any unknown key, wrong type or bad value, and sim::ModelError when the model a
/// dispersion needs cannot be read.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& set_overrides = {},
                      const std::string& room_model_path = sim::DefaultRoomModelPath(),
                      const std::string& fsw_config_path = DefaultFswConfigPath());

/// LoadScenario for a scenario given as YAML `text`; `name` stands for the file in
/// messages.
Scenario LoadScenarioText(const std::string& text, const std::string& name,
                          const std::vector<std::string>& set_overrides = {},
                          const std::string& room_model_path = sim::DefaultRoomModelPath(),
                          const std::string& fsw_config_path = DefaultFswConfigPath());

/// The hexfsw configuration `scenario` flies: the config file at `base_config_path` with
/// the scenario's `fsw:` overrides merged in (mappings key by key, anything else
/// replaced), as the YAML tree hexfsw is given, after hexfsw's own reader
/// (fsw::ReadConfigSection) has checked it. Throws InputError for an unknown key, wrong
/// type, value out of range or values that do not go together: a problem of the base
/// file alone as hexfsw reports it ("BASE:LINE: key 'estimator.x': ..."), any other
/// naming the key as the scenario writes it ("fsw.estimator.x") and where its value came
/// from (scenario.fsw_origins: "FILE:LINE:COLUMN", the `--set` argument or the
/// dispersion; "BASE:LINE:COLUMN" for a base value that does not go with the scenario's).
YAML::Node EffectiveFswConfig(const Scenario& scenario, const std::string& base_config_path);

/// Writes the effective scenario, every value (defaults included, non-finite "never"
/// times left out, dispersed values as drawn and listed in a leading comment, no
/// `dispersions:`), as YAML that LoadScenario reads back to the same scenario.
std::string DumpScenario(const Scenario& scenario);

}  // namespace hexsim::app

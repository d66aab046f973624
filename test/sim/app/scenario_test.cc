#include "sim/app/scenario.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <string>

#include "bridge/wire/check.h"
#include "test/scratch_dir.h"

namespace hexsim::app {
namespace {

std::string WriteScenario(const std::string& name, const std::string& text) {
  const std::string path = scratch::Path("scenario_test", name + ".yaml");
  std::ofstream(path) << text;
  return path;
}

std::string LoadError(const std::string& text) {
  try {
    LoadScenario(WriteScenario("bad", text));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioTest, EveryShippedScenarioLoads) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(HEXSIM_SOURCE_DIR "/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    if (IsScenarioCompanionFile(entry.path().string())) continue;
    SCOPED_TRACE(entry.path().string());
    EXPECT_NO_THROW(LoadScenario(entry.path().string()));
    ++count;
  }
  EXPECT_GE(count, 2);
}

TEST(ScenarioTest, ReadsSectionsIntoComponentParameters) {
  const Scenario s = LoadScenario(WriteScenario("full", R"(
name: full
duration_s: 12.5
seed: 42
initial: {position_ned_m: [1.5, -0.5, 0.0], psi_rad: 0.3}
environment: {wind_ned_m_s: [1.0, 2.0, 0.5]}
rc:
  arm_s: 1.0
  throttle_unit: 210
  events: [{t_s: 5, channel: throttle, value: 50, ramp_s: 2}]
imu: {noise_free: true}
ground_station:
  mode: trigger
  sampling: {rate_hz: 2.0}
  link: {processing_delay_s: 0.1, downlink: {mean_s: 0.19, std_s: 0.06}}
  noise: {position_std_m: 0.02}
  clock: {offset_s: 0.25}
  faults: {keep_one_in_n: 5}
faults:
  - {type: motor_failure, t_s: 3, motor: 2}
  - {type: mocap_outage, t_s: 4, duration_s: 1}
expect:
  estimation.n.std: {max: 0.05}
fsw: {camera: {mode: trigger}}
)"));
  EXPECT_EQ(s.name, "full");
  EXPECT_DOUBLE_EQ(s.duration_s, 12.5);
  EXPECT_EQ(s.seed, 42u);
  EXPECT_DOUBLE_EQ(s.initial.p_ned_m.x(), 1.5);
  // Wind NED (1, 2, 0.5) is MuJoCo world (1, -2, -0.5).
  EXPECT_DOUBLE_EQ(s.world.environment.wind_world_m_s.y(), -2.0);
  EXPECT_DOUBLE_EQ(s.world.environment.wind_world_m_s.z(), -0.5);
  EXPECT_DOUBLE_EQ(s.rc.throttle_unit, 210.0);
  ASSERT_EQ(s.rc.events.size(), 1u);
  EXPECT_EQ(s.rc.events[0].channel, flightctrl::RcChannel::kThrottle);
  EXPECT_DOUBLE_EQ(s.imu.gyro_noise_density_rad_s_rt_hz, 0.0);
  EXPECT_EQ(s.ground_station.ground_station.mode, groundstation::GroundStationMode::kTrigger);
  EXPECT_DOUBLE_EQ(s.ground_station.ground_station.sampling.rate_hz, 2.0);
  EXPECT_DOUBLE_EQ(s.ground_station.ground_station.clock.offset_s, 0.25);
  EXPECT_EQ(s.ground_station.ground_station.faults.keep_one_in_n, 5);
  ASSERT_EQ(s.faults.size(), 2u);
  EXPECT_EQ(s.faults[0].motor, 2);
  ASSERT_EQ(s.expect.size(), 1u);
  EXPECT_DOUBLE_EQ(s.expect[0].max, 0.05);
  EXPECT_EQ(s.fsw["camera"]["mode"].as<std::string>(), "trigger");
}

TEST(ScenarioTest, UnknownKeyNamesFileLineAndKey) {
  const std::string e = LoadError("name: x\nduration_s: 5\nground_station:\n  noise:\n    positon_std_m: 1\n");
  EXPECT_NE(e.find(":5:"), std::string::npos) << e;
  EXPECT_NE(e.find("ground_station.noise.positon_std_m"), std::string::npos) << e;
}

TEST(ScenarioTest, TypeAndRangeErrors) {
  EXPECT_NE(LoadError("name: x\nduration_s: five\n").find("duration_s"), std::string::npos);
  EXPECT_NE(LoadError("name: x\nduration_s: 5\nrc: {throttle_unit: 300}\n").find("outside"),
            std::string::npos);
  EXPECT_NE(LoadError("duration_s: 5\n").find("'name'"), std::string::npos);
  EXPECT_NE(LoadError("name: x\nduration_s: 5\nfaults: [{type: meteor, t_s: 1}]\n").find("meteor"),
            std::string::npos);
  EXPECT_NE(LoadError("name: x\nduration_s: 5\nfaults: [{type: motor_failure, t_s: 1}]\n")
                .find("motor"),
            std::string::npos);
  EXPECT_NE(LoadError("name: x\nduration_s: 5\nrender: {view: room:9}\n").find("room:9"),
            std::string::npos);
  EXPECT_NE(LoadError("name: x\nduration_s: 5\nmetrics: {start_s: 4, end_s: 3}\n").find("end_s"),
            std::string::npos);
  EXPECT_NE(LoadError("name: x\nduration_s: 5\nground_station: {link: {drop_probability: 2}}\n")
                .find("drop_probability"),
            std::string::npos);
}

TEST(ScenarioTest, SetOverridesApplyBeforeValidation) {
  const std::string path = WriteScenario("set", "name: x\nduration_s: 5\n");
  const Scenario s = LoadScenario(path, {"duration_s=7", "ground_station.sampling.rate_hz=2",
                                         "fsw.camera.rate_hz=3"});
  EXPECT_DOUBLE_EQ(s.duration_s, 7.0);
  EXPECT_DOUBLE_EQ(s.ground_station.ground_station.sampling.rate_hz, 2.0);
  EXPECT_DOUBLE_EQ(s.fsw["camera"]["rate_hz"].as<double>(), 3.0);
  EXPECT_THROW(LoadScenario(path, {"noequals"}), InputError);
  EXPECT_THROW(LoadScenario(path, {"typo_key=1"}), InputError);
}

// GIVEN every shipped scenario WHEN its effective dump is loaded again THEN the dump
// of that is the same text (the writer and the reader walk one schema).
TEST(ScenarioTest, EffectiveDumpReadsBackToTheSameScenario) {
  int count = 0;
  for (const auto& entry :
       std::filesystem::recursive_directory_iterator(HEXSIM_SOURCE_DIR "/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    if (IsScenarioCompanionFile(entry.path().string())) continue;
    SCOPED_TRACE(entry.path().string());
    const Scenario original = LoadScenario(entry.path().string());
    const std::string dump = DumpScenario(original);
    const Scenario again = LoadScenario(WriteScenario("dump", dump));
    EXPECT_EQ(DumpScenario(again), dump);
    EXPECT_EQ(again.seed, original.seed);
    EXPECT_EQ(again.ground_station.ground_station.seed, original.ground_station.ground_station.seed);
    EXPECT_EQ(again.world.environment.wind_world_m_s, original.world.environment.wind_world_m_s);
    EXPECT_EQ(again.faults.size(), original.faults.size());
    EXPECT_EQ(again.expect.size(), original.expect.size());
    EXPECT_EQ(again.rc.disarm_time_s, original.rc.disarm_time_s);
    ++count;
  }
  EXPECT_GE(count, 20);
}

TEST(ScenarioTest, DumpHoldsEveryDefault) {
  const Scenario s = LoadScenario(WriteScenario("min", "name: m\nduration_s: 3\n"));
  const std::string dump = DumpScenario(s);
  for (const char* key : {"gyro_lowpass_hz:", "trigger_max_mismatch_s:", "arm_s: 0.5", "baud: 57600",
                          "position_std_m: 0.02", "timestep_s:"}) {
    EXPECT_NE(dump.find(key), std::string::npos) << key << "\n" << dump;
  }
  // A "never" time is left out rather than written as a number no reader takes.
  EXPECT_EQ(dump.find("disarm_s"), std::string::npos) << dump;
}

TEST(ScenarioTest, BatteryIsThePackByDefaultAndNoneOrAMapping) {
  // GIVEN no battery key, `battery: none`, and a map of some pack values
  const Scenario absent = LoadScenario(WriteScenario("b0", "name: b\nduration_s: 3\n"));
  const Scenario none = LoadScenario(WriteScenario("b1", "name: b\nduration_s: 3\nbattery: none\n"));
  const Scenario pack = LoadScenario(WriteScenario(
      "b2", "name: b\nduration_s: 3\nbattery: {capacity_mAh: 2200, initial_soc: 0.6,\n"
            "  ocv_cell_V: [[0, 3.3], [1, 4.2]]}\n"));
  // THEN the first flies the model's pack from full charge, the second the ideal supply,
  // the third the model's pack with those values
  EXPECT_TRUE(absent.world.battery.enabled);
  EXPECT_EQ(absent.world.battery.given.initial_soc, 1.0);
  EXPECT_FALSE(none.world.battery.enabled);
  EXPECT_TRUE(pack.world.battery.enabled);
  EXPECT_EQ(pack.world.battery.given.capacity_mAh, 2200);
  EXPECT_EQ(pack.world.battery.given.initial_soc, 0.6);
  EXPECT_EQ(pack.world.battery.given.cells, 0);  // the model's
  EXPECT_TRUE(std::isnan(pack.world.battery.given.internal_resistance_ohm));
  ASSERT_EQ(pack.world.battery.given.ocv_cell_V.size(), 2u);
  // AND each dump reads back to the same scenario, `none` included
  for (const Scenario* s : {&absent, &none, &pack}) {
    // (A dump is compared with the dump of its reload: a scenario without `fsw:` is
    // written `fsw: {}` once read back.)
    const Scenario once = LoadScenario(WriteScenario("bdump", DumpScenario(*s)));
    const std::string dump = DumpScenario(once);
    const Scenario again = LoadScenario(WriteScenario("bdump2", dump));
    EXPECT_EQ(DumpScenario(again), dump);
    EXPECT_EQ(again.world.battery.enabled, s->world.battery.enabled);
    EXPECT_EQ(again.world.battery.given.ocv_cell_V, s->world.battery.given.ocv_cell_V);
  }
  EXPECT_NE(DumpScenario(none).find("battery: none"), std::string::npos) << DumpScenario(none);
  EXPECT_EQ(DumpScenario(absent).find("battery: none"), std::string::npos) << DumpScenario(absent);
  EXPECT_EQ(DumpScenario(pack).find("internal_resistance_ohm"), std::string::npos) << DumpScenario(pack);
}

TEST(ScenarioTest, BadBatteryValuesNameTheKey) {
  const std::string head = "name: b\nduration_s: 3\n";
  std::string e = LoadError(head + "battery: {capacity_mAh: -5000}\n");
  EXPECT_NE(e.find("battery.capacity_mAh"), std::string::npos) << e;
  EXPECT_NE(e.find(":3:"), std::string::npos) << e;
  e = LoadError(head + "battery: {initial_soc: 1.2}\n");
  EXPECT_NE(e.find("battery.initial_soc"), std::string::npos) << e;
  e = LoadError(head + "battery: {ocv_cell_V: [[0, 3.8], [0.5, 3.7], [1, 4.2]]}\n");
  EXPECT_NE(e.find("battery.ocv_cell_V"), std::string::npos) << e;
  e = LoadError(head + "battery: {cels: 3}\n");
  EXPECT_NE(e.find("battery.cels"), std::string::npos) << e;
  e = LoadError(head + "battery: empty\n");
  EXPECT_NE(e.find("none or a mapping"), std::string::npos) << e;
}

TEST(ScenarioTest, NoiseFreeImuKeepsKeysGivenBesideIt) {
  const Scenario s = LoadScenario(
      WriteScenario("nf", "name: m\nduration_s: 3\nimu: {noise_free: true, acc_lsb_m_s2: 0.5}\n"));
  EXPECT_EQ(s.imu.gyro_noise_density_rad_s_rt_hz, 0.0);
  EXPECT_EQ(s.imu.acc_lsb_m_s2, 0.5);
}

TEST(ScenarioTest, BadValueFromAnOverrideNamesTheOverride) {
  const std::string path = WriteScenario("ov", "name: x\nduration_s: 5\n");
  try {
    LoadScenario(path, {"ground_station.noise.position_std_m=-1"});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--set ground_station.noise.position_std_m=-1"),
              std::string::npos)
        << e.what();
  }
}

TEST(ScenarioTest, VehicleSectionReadsOverridesAndMismatch) {
  const Scenario s = LoadScenario(WriteScenario("veh", R"(
name: v
duration_s: 3
vehicle:
  mass_kg: 2.2
  k_F: 0.00018
  inertia_scale: [1.2, 1.2, 1.0]
  com_offset_flu_m: [0.01, 0, -0.005]
  motor_thrust_scale: [1, 1, 1, 1, 1, 0.85]
)"));
  EXPECT_EQ(s.world.param_overrides, (std::map<std::string, double>{{"mass_kg", 2.2}, {"k_F", 0.00018}}));
  EXPECT_EQ(s.world.inertia_scale, Eigen::Vector3d(1.2, 1.2, 1.0));
  EXPECT_EQ(s.world.com_offset_flu_m, Eigen::Vector3d(0.01, 0.0, -0.005));
  EXPECT_EQ(s.world.motor_thrust_scale, (sim::RotorArray{1, 1, 1, 1, 1, 0.85}));
  // Defaults are the identity and no override.
  const Scenario d = LoadScenario(WriteScenario("veh0", "name: v\nduration_s: 3\n"));
  EXPECT_TRUE(d.world.param_overrides.empty());
  EXPECT_EQ(d.world.inertia_scale, Eigen::Vector3d::Ones());
  EXPECT_EQ(d.world.com_offset_flu_m, Eigen::Vector3d::Zero());
  EXPECT_EQ(d.world.motor_thrust_scale, (sim::RotorArray{1, 1, 1, 1, 1, 1}));
  // One number stands for all three inertia axes.
  const Scenario one =
      LoadScenario(WriteScenario("veh1", "name: v\nduration_s: 3\nvehicle: {inertia_scale: 1.1}\n"));
  EXPECT_EQ(one.world.inertia_scale, Eigen::Vector3d(1.1, 1.1, 1.1));
}

TEST(ScenarioTest, BadVehicleValuesNameFileLineAndKey) {
  const std::string negative = LoadError("name: x\nduration_s: 5\nvehicle:\n  inertia_scale: [1, -1, 1]\n");
  EXPECT_NE(negative.find(":4:"), std::string::npos) << negative;
  EXPECT_NE(negative.find("vehicle.inertia_scale[1]"), std::string::npos) << negative;
  EXPECT_NE(negative.find("outside"), std::string::npos) << negative;
  const std::string scalar = LoadError("name: x\nduration_s: 5\nvehicle:\n  inertia_scale: -2\n");
  EXPECT_NE(scalar.find(":4:"), std::string::npos) << scalar;
  EXPECT_NE(scalar.find("vehicle.inertia_scale[0]"), std::string::npos) << scalar;
  const std::string short_list =
      LoadError("name: x\nduration_s: 5\nvehicle:\n  com_offset_flu_m: [0.01, 0]\n");
  EXPECT_NE(short_list.find(":4:"), std::string::npos) << short_list;
  EXPECT_NE(short_list.find("vehicle.com_offset_flu_m"), std::string::npos) << short_list;
  EXPECT_NE(short_list.find("list of 3"), std::string::npos) << short_list;
  const std::string motors =
      LoadError("name: x\nduration_s: 5\nvehicle: {motor_thrust_scale: [1, 1, 1, 1, 1, -0.5]}\n");
  EXPECT_NE(motors.find("vehicle.motor_thrust_scale[5]"), std::string::npos) << motors;
  const std::string five = LoadError("name: x\nduration_s: 5\nvehicle: {motor_thrust_scale: [1, 1, 1, 1, 1]}\n");
  EXPECT_NE(five.find("list of 6"), std::string::npos) << five;
  const std::string unknown = LoadError("name: x\nduration_s: 5\nvehicle:\n  k_f: 0.0002\n");
  EXPECT_NE(unknown.find(":4:"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("vehicle.k_f"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("unknown key"), std::string::npos) << unknown;
}

TEST(ScenarioTest, VehicleMismatchFromSetOverrides) {
  // A list element is overridden by index when the file has the list, a whole list always.
  const std::string with_list =
      WriteScenario("vset", "name: x\nduration_s: 5\nvehicle: {com_offset_flu_m: [0, 0, 0]}\n");
  const Scenario a = LoadScenario(with_list, {"vehicle.com_offset_flu_m.0=0.01", "vehicle.k_M=3e-6"});
  EXPECT_EQ(a.world.com_offset_flu_m, Eigen::Vector3d(0.01, 0.0, 0.0));
  EXPECT_EQ(a.world.param_overrides.at("k_M"), 3e-6);
  const std::string bare = WriteScenario("vset0", "name: x\nduration_s: 5\n");
  const Scenario b = LoadScenario(bare, {"vehicle.motor_thrust_scale=[1, 1, 0.9, 1, 1, 1]",
                                         "vehicle.inertia_scale=1.3"});
  EXPECT_EQ(b.world.motor_thrust_scale, (sim::RotorArray{1, 1, 0.9, 1, 1, 1}));
  EXPECT_EQ(b.world.inertia_scale, Eigen::Vector3d(1.3, 1.3, 1.3));
  try {
    LoadScenario(bare, {"vehicle.inertia_scale=[1, 0, 1]"});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("--set vehicle.inertia_scale="), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("vehicle.inertia_scale[1]"), std::string::npos) << e.what();
  }
}

TEST(ScenarioTest, VehicleMismatchDumpReloadsToTheSameFlight) {
  // GIVEN a scenario with every vehicle key, WHEN its dump is loaded again, THEN the dump
  // is the same text, the world options are equal, and worlds loaded from both fly the
  // same motor steps bit-identically.
  const Scenario original = LoadScenario(WriteScenario("vdump", R"(
name: v
duration_s: 3
vehicle:
  mass_kg: 2.1
  lambda_1: 0.00012
  inertia_scale: [1.1, 0.9, 1.05]
  com_offset_flu_m: [0.01, -0.004, 0.002]
  motor_thrust_scale: [1, 0.95, 1, 1, 1, 0.85]
fsw: {camera: {rate_hz: 5}}
)"));
  const std::string dump = DumpScenario(original);
  const Scenario again = LoadScenario(WriteScenario("vdump2", dump));
  EXPECT_EQ(DumpScenario(again), dump);
  EXPECT_EQ(again.world.param_overrides, original.world.param_overrides);
  EXPECT_EQ(again.world.inertia_scale, original.world.inertia_scale);
  EXPECT_EQ(again.world.com_offset_flu_m, original.world.com_offset_flu_m);
  EXPECT_EQ(again.world.motor_thrust_scale, original.world.motor_thrust_scale);
  std::unique_ptr<sim::World> worlds[2] = {sim::World::Load(sim::DefaultRoomModelPath(), original.world),
                                           sim::World::Load(sim::DefaultRoomModelPath(), again.world)};
  for (auto& w : worlds) {
    w->Reset(Eigen::Vector3d(0, 0, 1.5), 0.0, 145.0);
    w->SetMotorSetpoints({150, 140, 145, 150, 140, 160});
    w->StepTo(0.5);
  }
  EXPECT_EQ(worlds[0]->Truth().p_world_m, worlds[1]->Truth().p_world_m);
  EXPECT_EQ(worlds[0]->Truth().q_world_flu.coeffs(), worlds[1]->Truth().q_world_flu.coeffs());
}

TEST(ScenarioTest, NonScalarKeyIsAnErrorNotACrash) {
  const std::string e = LoadError("name: x\nduration_s: 5\n? [a, b]\n: 1\n");
  EXPECT_NE(e.find("plain name"), std::string::npos) << e;
}

TEST(ScenarioTest, NonScalarKeyAnywhereNamesFileLineAndKey) {
  // Alone, nested in a section, and inside the fsw overrides (passed on to hexfsw, which
  // could only name its own merged file).
  const std::string alone = LoadError("? [a, b]\n: 1\n");
  EXPECT_NE(alone.find(".yaml:1: key 'name': is required"), std::string::npos) << alone;
  const std::string nested = LoadError("name: x\nduration_s: 5\nrc:\n  ? {a: 1}\n  : 2\n");
  EXPECT_NE(nested.find(".yaml:4: key 'rc.?': a key must be a plain name, got a mapping"), std::string::npos)
      << nested;
  const std::string fsw = LoadError("name: x\nduration_s: 5\nfsw:\n  flight:\n    ? [a, b]\n    : 1\n");
  EXPECT_NE(fsw.find(".yaml:5: key 'fsw.flight.?': a key must be a plain name, got a list"), std::string::npos)
      << fsw;
}

// --- The fsw: overrides, checked by hexfsw's reader when the scenario loads ---------

// The message LoadScenario throws for the scenario file `path` with `set` overrides.
std::string LoadErrorAt(const std::string& path, const std::vector<std::string>& set = {}) {
  try {
    LoadScenario(path, set);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ScenarioFswTest, WrongLengthNamesScenarioLineColumnKeyAndExpectedLength) {
  // GIVEN an estimator override with 2 camera variances where hexfsw takes 4
  const std::string path = WriteScenario("fsw_length",
                                         "name: x\n"
                                         "duration_s: 5\n"
                                         "fsw:\n"
                                         "  estimator:\n"
                                         "    R_cam_var: [1, 2]\n");
  // THEN the scenario load refuses it at the key, as the scenario writes the key
  EXPECT_EQ(LoadErrorAt(path),
            path + ":5:5: key 'fsw.estimator.R_cam_var': expected a list of 4 numbers, got a list of 2");
}

TEST(ScenarioFswTest, OutOfRangeNamesTheElementAndTheRange) {
  const std::string path = WriteScenario("fsw_range",
                                         "name: x\n"
                                         "duration_s: 5\n"
                                         "fsw: {control: {lqr: {q_pos_per_m2: [-1, 1, 1]}}}\n");
  const std::string e = LoadErrorAt(path);
  EXPECT_EQ(e.rfind(path + ":3:38: key 'fsw.control.lqr.q_pos_per_m2[0]': value -1.0 is outside [0.0, ", 0), 0u)
      << e;
}

TEST(ScenarioFswTest, UnknownSectionNamesItsKey) {
  const std::string path = WriteScenario("fsw_unknown", "name: x\nduration_s: 5\nfsw: {estimatr: {}}\n");
  EXPECT_EQ(LoadErrorAt(path), path + ":3:7: key 'fsw.estimatr': unknown key");
  // ... and an unknown key deep in a known section, block style.
  const std::string deep = WriteScenario("fsw_unknown_deep",
                                         "name: x\nduration_s: 5\nfsw:\n  camera:\n    rate_hz: 5\n    mod: push\n");
  EXPECT_EQ(LoadErrorAt(deep), deep + ":6:5: key 'fsw.camera.mod': unknown key");
}

TEST(ScenarioFswTest, BadValueFromASetArgumentNamesTheArgument) {
  const std::string path = WriteScenario("fsw_set", "name: x\nduration_s: 5\nfsw: {camera: {rate_hz: 5}}\n");
  EXPECT_EQ(LoadErrorAt(path, {"fsw.estimator.R_cam_var=[1, 2]"}),
            "--set fsw.estimator.R_cam_var=[1, 2]: key 'fsw.estimator.R_cam_var': expected a list of 4 numbers, "
            "got a list of 2");
  EXPECT_EQ(LoadErrorAt(path, {"fsw.estimatr.x=1"}), "--set fsw.estimatr.x=1: key 'fsw.estimatr': unknown key");
  // A --set that replaces one value of the file's section leaves the others located.
  EXPECT_EQ(LoadErrorAt(path, {"fsw.camera.mode=sideways"}),
            "--set fsw.camera.mode=sideways: key 'fsw.camera.mode': expected one of {push, trigger}, got 'sideways'");
}

TEST(ScenarioFswTest, ValuesThatDoNotGoTogetherNameTheKeyHexfswNames) {
  // GIVEN the camera-lost landing set earlier than the base config's hold
  const std::string path = WriteScenario("fsw_pair",
                                         "name: x\nduration_s: 5\nfsw:\n  failsafe:\n"
                                         "    camera_lost_hold_s: 2.0\n    camera_lost_land_s: 1.5\n");
  // THEN hexfsw's check across keys is reported at the key it names
  EXPECT_EQ(LoadErrorAt(path), path + ":5:5: key 'fsw.failsafe.camera_lost_hold_s': must not exceed "
                                      "failsafe.camera_lost_land_s");
}

TEST(ScenarioFswTest, GoodOverridesLoadAndTheEffectiveConfigHoldsThem) {
  const std::string path =
      WriteScenario("fsw_good", "name: x\nduration_s: 5\nfsw: {estimator: {R_cam_var: [1e-4, 1e-4, 2e-4, 3e-4]}}\n");
  const Scenario s = LoadScenario(path);
  const YAML::Node config = EffectiveFswConfig(s, DefaultFswConfigPath());
  EXPECT_DOUBLE_EQ(config["estimator"]["R_cam_var"][3].as<double>(), 3e-4);
  // The base's other values stay: its mass and the estimator's other keys.
  const YAML::Node base = YAML::LoadFile(DefaultFswConfigPath());
  EXPECT_EQ(config["vehicle"]["mass_kg"].as<double>(), base["vehicle"]["mass_kg"].as<double>());
  EXPECT_EQ(config["estimator"].size(), base["estimator"].size());
}

TEST(ScenarioFswTest, TheBaseConfigsOwnProblemIsReportedAsHexfswReportsIt) {
  // GIVEN a base config with a mass out of range and a scenario that overrides the camera
  const std::string base = WriteScenario("fsw_base", "vehicle:\n  mass_kg: 500\n");
  const std::string path = WriteScenario("fsw_over_base", "name: x\nduration_s: 5\nfsw: {camera: {rate_hz: 5}}\n");
  const Scenario s = LoadScenario(path);
  try {
    EffectiveFswConfig(s, base);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), base + ":2: key 'vehicle.mass_kg': value 500.0 is outside [0.1, 50.0]");
  }
  // WHEN the scenario loads over that base THEN the same message refuses it
  EXPECT_THROW(LoadScenario(path, {}, sim::DefaultRoomModelPath(), base), InputError);
}

TEST(ScenarioFswTest, ABaseValueThatDoesNotGoWithTheScenariosIsLocatedInTheBase) {
  // GIVEN a base whose camera-lost hold is 1 s and a scenario landing after 0.5 s
  const std::string base = WriteScenario("fsw_hold_base", "failsafe:\n  camera_lost_hold_s: 1.0\n");
  const std::string path =
      WriteScenario("fsw_land", "name: x\nduration_s: 5\nfsw: {failsafe: {camera_lost_land_s: 0.5}}\n");
  // THEN the load over that base names the hold where the base gives it
  try {
    LoadScenario(path, {}, sim::DefaultRoomModelPath(), base);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              base + ":2:3: key 'fsw.failsafe.camera_lost_hold_s': must not exceed failsafe.camera_lost_land_s");
  }
}

}  // namespace
}  // namespace hexsim::app

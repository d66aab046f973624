#include "sim/app/scenario.h"

#include <cmath>
#include <filesystem>
#include <mutex>

#include "bridge/schema/yaml_schema.h"
#include "bridge/wire/constants.h"
#include "fsw/config.h"
#include "sim/frames.h"
#include "sim/model_params.h"

namespace hexsim::app {
namespace {

using schema::Choices;
using schema::YamlReader;

constexpr double kBig = 1e300;

// One `faults:` entry: the type, then the keys that type has.
template <class V>
void VisitFault(V& v, FaultSpec& f) {
  v.Required("type");
  f.type = v.Peek("type", f.type, FaultTypeChoices());
  v.Choice("type", f.type, FaultTypeChoices());
  v.Required("t_s");
  v.Num("t_s", f.t_s, 0, kBig);
  v.Num("duration_s", f.duration_s, 0, kBig);
  if (f.type == FaultType::kMotorFailure) {
    v.Required("motor");
    v.Int("motor", f.motor, 1, 6);
  }
  if (f.type == FaultType::kGsClockStep) {
    v.Required("value_s");
    v.Num("value_s", f.value_s, -1e6, 1e6);
  }
  if constexpr (V::kReads) {
    if (FaultNeedsDuration(f.type) && f.duration_s <= 0.0) {
      throw v.Error("duration_s", std::string("must be > 0 for ") + FaultTypeName(f.type));
    }
  }
}

const Choices<flightctrl::RcChannel>& RcChannels() {
  using flightctrl::RcChannel;
  static const Choices<RcChannel> kChannels = {{"throttle", RcChannel::kThrottle},
                                               {"nick", RcChannel::kNick},
                                               {"roll", RcChannel::kRoll},
                                               {"yaw", RcChannel::kYaw},
                                               {"extern_switch", RcChannel::kExternalSwitch}};
  return kChannels;
}

// The `rc:` section: the transmitter's script.
template <class V>
void VisitRc(V& v, flightctrl::RcScript& rc) {
  v.Num("arm_s", rc.arm_time_s, 0, kBig);
  v.Num("disarm_s", rc.disarm_time_s, 0, kBig);
  v.Num("throttle_unit", rc.throttle_unit, 0, 255);
  v.Bool("extern_switch", rc.external_switch_on);
  v.List("events", rc.events, [&](flightctrl::RcEvent& e) {
    v.Required("t_s");
    v.Num("t_s", e.t_s, 0, kBig);
    v.Required("channel");
    v.Choice("channel", e.channel, RcChannels());
    const bool is_throttle = e.channel == flightctrl::RcChannel::kThrottle;
    v.Required("value");
    v.Num("value", e.value, is_throttle ? 0 : -127, is_throttle ? 255 : 127);
    v.Num("ramp_s", e.ramp_s, 0, kBig);
  });
}

// The `render:` section.
template <class V>
void VisitRender(V& v, RenderSettings& r) {
  v.Bool("enabled", r.enabled);
  v.Str("view", r.view);
  std::array<double, 2> size = {static_cast<double>(r.width), static_cast<double>(r.height)};
  v.Nums("size", size, 0, 1e9);
  v.Num("fps", r.fps, 1, 120);
  v.Bool("overlays", r.overlays);
  if constexpr (V::kReads) {
    if (r.view != "chase" && r.view != "top" &&
        !(r.view.size() == 6 && r.view.compare(0, 5, "room:") == 0 && r.view[5] >= '1' &&
          r.view[5] <= '8')) {
      throw v.Error("view", "'" + r.view + "' is not chase, top or room:1..room:8");
    }
    if (size[0] < 16 || size[1] < 16 || size[0] > 1280 || size[1] > 720) {
      throw v.Error("size", "must be between 16x16 and 1280x720 (the model's offscreen buffer)");
    }
    r.width = static_cast<int>(size[0]);
    r.height = static_cast<int>(size[1]);
  }
}

// The `vehicle:` section: the model's <custom> numerics and mass_kg by name (absent =
// the model's value), then how the flown vehicle differs from its model.
template <class V>
void VisitVehicle(V& v, sim::WorldOptions& w) {
  for (const std::string& name : sim::VehicleOverrideNames()) {
    // NaN stands for "not given": a reader leaves it when the key is absent, a writer
    // leaves the key out. sim::World::Load checks the range of what is given.
    const auto given = w.param_overrides.find(name);
    double value = given != w.param_overrides.end() ? given->second : std::nan("");
    v.Num(name.c_str(), value, -kBig, kBig);
    if (std::isfinite(value)) w.param_overrides[name] = value;
  }
  v.Nums("inertia_scale", w.inertia_scale, 0.01, 100);
  v.Nums("com_offset_flu_m", w.com_offset_flu_m, -0.1, 0.1);
  v.Nums("motor_thrust_scale", w.motor_thrust_scale, 0, 2);
}

// `vehicle.inertia_scale` may be one number for all three axes: it becomes a list of three
// before the file is read (errors still point at the number).
void BroadcastInertiaScale(const YAML::Node& root) {
  if (!root.IsMap()) return;
  const YAML::Node vehicle = root["vehicle"];
  if (!vehicle.IsDefined() || !vehicle.IsMap()) return;
  const YAML::Node scale = vehicle["inertia_scale"];
  if (!scale.IsDefined() || !scale.IsScalar()) return;
  YAML::Node axes(YAML::NodeType::Sequence);
  for (int k = 0; k < 3; ++k) axes.push_back(scale);
  // Rebind the key to the list (assigning to the value would turn the number itself into
  // the list that holds it).
  YAML::Node writable = vehicle;
  writable.remove("inertia_scale");
  writable["inertia_scale"] = axes;
}

// The whole scenario file, in the order scenarios/README.md documents it.
template <class V>
void VisitScenario(V& v, Scenario& s) {
  v.Required("name");
  v.Str("name", s.name);
  v.Str("description", s.description);
  v.Required("duration_s");
  v.Num("duration_s", s.duration_s, 0.1, 36000);
  v.Int("seed", s.seed, 0, 1LL << 62);
  v.Section("physics", [&] { v.Num("timestep_s", s.world.timestep_s, 1e-5, 0.01); });
  v.Section("vehicle", [&] { VisitVehicle(v, s.world); });
  v.OptionalSection("battery", s.world.battery.enabled, [&] { VisitParams(v, s.world.battery.given); });
  v.Section("initial", [&] {
    v.Nums("position_ned_m", s.initial.p_ned_m, -kBig, kBig);
    v.Num("psi_rad", s.initial.psi_rad, -kPi, kPi);
    v.Bool("on_floor", s.initial.on_floor);
  });
  v.Section("environment", [&] {
    // The scenario gives the wind in NED, the world takes it in MuJoCo's frame.
    Eigen::Vector3d wind_ned_m_s = sim::NedFromWorld(s.world.environment.wind_world_m_s);
    v.Nums("wind_ned_m_s", wind_ned_m_s, -kBig, kBig);
    s.world.environment.wind_world_m_s = sim::WorldFromNed(wind_ned_m_s);
    VisitParams(v, s.world.environment);
  });
  v.Section("rc", [&] { VisitRc(v, s.rc); });
  v.Section("flightctrl", [&] { VisitParams(v, s.flightctrl); });
  v.Section("imu", [&] {
    v.Bool("noise_free", s.imu_noise_free);
    // Keys given beside noise_free override its zeros.
    if (V::kReads && s.imu_noise_free) s.imu = flightctrl::NoiseFreeImuParams(s.imu);
    VisitParams(v, s.imu);
  });
  v.Section("mocap", [&] {
    v.Num("rate_hz", s.mocap_rate_hz, 1, 2000);
    VisitParams(v, s.ground_station.cortex);
  });
  v.Section("ground_station", [&] { VisitParams(v, s.ground_station.ground_station); });
  v.Raw("fsw", s.fsw);
  v.List("faults", s.faults, [&](FaultSpec& f) { VisitFault(v, f); });
  VisitExpectBounds(v, s.expect);
  v.Section("metrics", [&] {
    v.Num("start_s", s.metrics.start_s, 0, kBig);
    v.Num("end_s", s.metrics.end_s, 0, kBig);
  });
  v.Section("render", [&] { VisitRender(v, s.render); });
  v.Section("golden", [&] {
    v.Int("seeds", s.golden.seeds, 0, 10000);
    v.Int("first_seed", s.golden.first_seed, 0, 1LL << 62);
    v.Num("false_alarm_rate", s.golden.false_alarm_rate, 1e-9, 0.5);
    v.Strs("metrics", s.golden.metrics);
  });
}

// Checks across keys and the components' own validation, reported against the file.
void Check(const Scenario& s, const YamlReader& reader) {
  if (s.name.empty()) throw reader.ErrorFor("name", "is required");
  if (s.golden.seeds == 1) throw reader.ErrorFor("golden.seeds", "must be 0 (one run) or at least 2 (a distribution)");
  if (s.metrics.end_s <= s.metrics.start_s) {
    throw reader.ErrorFor(reader.Given("metrics.end_s") ? "metrics.end_s" : "metrics.start_s",
                          "must be later than start_s");
  }
  auto validate = [&](const char* section, auto&& check) {
    try {
      check();
    } catch (const std::invalid_argument& e) {
      throw reader.ErrorFor(section, e.what());
    }
  };
  validate("battery", [&] { sim::ValidateBatteryParams(s.world.battery.given); });
  validate("flightctrl", [&] { flightctrl::ValidateFlightCtrlParams(s.flightctrl); });
  validate("imu", [&] { flightctrl::ValidateImuParams(s.imu); });
  validate("ground_station", [&] { groundstation::Validate(s.ground_station.ground_station); });
}

// Each random stage gets its own stream derived from the scenario seed.
void DeriveSeeds(Scenario* s) {
  s->world.environment.seed = s->seed ^ 0x9e3779b97f4a7c15ULL;
  s->ground_station.cortex.seed = s->seed * 4 + 1;
  s->ground_station.ground_station.seed = s->seed * 4 + 2;
}

// The nominal value of every key a dispersion may scale: the effective scenario `first`
// (defaults included), and the vehicle model's values for the `vehicle:` and `battery:`
// keys the scenario leaves to it.
YAML::Node NominalTree(const Scenario& first, const std::vector<Dispersion>& dispersions,
                       const std::string& room_model_path) {
  YAML::Node nominal = schema::ParseYamlText(DumpScenario(first), first.file);
  bool needs_model = false;
  for (const Dispersion& d : dispersions) {
    needs_model = needs_model || d.key.rfind("vehicle.", 0) == 0 || d.key.rfind("battery.", 0) == 0;
  }
  if (!needs_model) return nominal;
  const sim::ModelNominals model = sim::ReadModelNominals(room_model_path);
  YAML::Node vehicle = nominal["vehicle"];
  for (const auto& [name, value] : model.vehicle) {
    if (!vehicle[name].IsDefined()) vehicle[name] = schema::FormatDouble(value);
  }
  if (first.world.battery.enabled) {
    sim::BatteryParams pack = sim::MergeBatteryParams(model.battery, first.world.battery.given);
    nominal["battery"] = schema::ParseYamlText(
        schema::WriteParams(pack, [](schema::YamlWriter& v, sim::BatteryParams& p) { VisitParams(v, p); }),
        room_model_path);
  }
  return nominal;
}

// The key path an error about a drawn value is reported under (a list element's
// dispersion stands for its list).
std::string DrawnKeyPath(const std::string& key) {
  std::string path = key;
  for (size_t dot = path.rfind('.'); dot != std::string::npos; dot = path.rfind('.')) {
    const std::string last = path.substr(dot + 1);
    if (last.empty() || last.find_first_not_of("0123456789") != std::string::npos) break;
    path.erase(dot);
  }
  return path;
}

// "FILE:LINE:COLUMN" of `mark` (just FILE for a node that was not read from it).
std::string Located(const std::string& file, const YAML::Mark& mark) {
  if (mark.line < 0) return file;
  return file + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

// The value of `key` in mapping `map`, undefined when absent (never adds the key).
YAML::Node ChildNode(const YAML::Node& map, const std::string& key) {
  if (map.IsMap()) {
    for (const auto& kv : map) {
      if (kv.first.IsScalar() && kv.first.Scalar() == key) return kv.second;
    }
  }
  return YAML::Node(YAML::NodeType::Undefined);
}

// Where the value `node` at key path `path` and everything in it came from, into
// `origins`: the override or dispersion that gave it (`applied`), else its place in
// `file`, at its key `key_mark` (a list element at itself); a mapping that an override
// made on its way is that override's.
void RecordFswOrigins(const YAML::Node& node, const YAML::Mark& key_mark, const std::string& path,
                      const std::string& file, const std::map<std::string, std::string>& applied,
                      std::map<std::string, std::string>* origins) {
  const auto given = applied.find(path);
  if (given != applied.end()) {
    origins->emplace(path, given->second);
    return;
  }
  const YAML::Mark& mark = key_mark;
  if (mark.line < 0) {
    // Not read from the file: a mapping an override created on its way to its key.
    for (const auto& [key, origin] : applied) {
      if (key.rfind(path + ".", 0) == 0) {
        origins->emplace(path, origin);
        break;
      }
    }
  }
  origins->emplace(path, Located(file, mark));
  if (node.IsMap()) {
    for (const auto& kv : node) {
      if (kv.first.IsScalar()) {
        RecordFswOrigins(kv.second, kv.first.Mark(), path + "." + kv.first.Scalar(), file, applied, origins);
      }
    }
  } else if (node.IsSequence()) {
    // The reader names an element of a list of mappings "a.0", a number of a row "a[0]".
    for (size_t i = 0; i < node.size(); ++i) {
      const std::string element = path + "." + std::to_string(i);
      RecordFswOrigins(node[i], node[i].Mark(), element, file, applied, origins);
      origins->emplace(path + "[" + std::to_string(i) + "]", origins->at(element));
    }
  }
}

// The same for the base config's values the scenario's `fsw` tree `over` leaves in
// place (`over` undefined below a key it does not give): what `over` replaces is not
// in the merged config, and what it gives has its own origin.
void RecordBaseOrigins(const YAML::Node& base, const YAML::Mark& key_mark, const YAML::Node& over,
                       const std::string& path, const std::string& file,
                       std::map<std::string, std::string>* origins) {
  if (over.IsDefined() && !(over.IsMap() && base.IsMap())) return;
  if (!over.IsDefined()) origins->emplace(path, Located(file, key_mark));
  if (base.IsMap()) {
    for (const auto& kv : base) {
      if (!kv.first.IsScalar()) continue;
      const YAML::Node child = over.IsDefined() ? ChildNode(over, kv.first.Scalar())
                                                : YAML::Node(YAML::NodeType::Undefined);
      RecordBaseOrigins(kv.second, kv.first.Mark(), child, path + "." + kv.first.Scalar(), file, origins);
    }
  } else if (base.IsSequence()) {
    for (size_t i = 0; i < base.size(); ++i) {
      origins->emplace(path + "[" + std::to_string(i) + "]", Located(file, base[i].Mark()));
      RecordBaseOrigins(base[i], base[i].Mark(), YAML::Node(YAML::NodeType::Undefined),
                        path + "." + std::to_string(i), file, origins);
    }
  }
}

// A base config file as parsed and checked, and the file's time and size then.
struct BaseConfig {
  YAML::Node tree;
  std::filesystem::file_time_type write_time;
  uintmax_t size = 0;
};

// Each base config file is parsed once per process while it is unchanged (a sweep plan
// or a Python session loads many scenarios over the same one; yaml-cpp takes most of a
// scenario load to parse it). The trees are only read, under the lock.
std::mutex g_base_configs_mutex;
std::map<std::string, BaseConfig> g_base_configs;

// The base config at `path`, parsed and checked by hexfsw's reader alone (its own
// problems read as hexfsw reports them). The caller holds g_base_configs_mutex.
const YAML::Node& CheckedBaseConfig(const std::string& path) {
  std::error_code time_error, size_error;
  const auto write_time = std::filesystem::last_write_time(path, time_error);
  const uintmax_t size = std::filesystem::file_size(path, size_error);
  const auto cached = g_base_configs.find(path);
  if (cached != g_base_configs.end() && !time_error && !size_error && cached->second.write_time == write_time &&
      cached->second.size == size) {
    return cached->second.tree;
  }
  const YAML::Node tree = schema::LoadYamlFile(path);
  fsw::ReadConfigSection(tree, "", path, {});
  BaseConfig& entry = g_base_configs[path];
  entry = BaseConfig{tree, write_time, size};
  return entry.tree;
}

// The origins of the scenario's `fsw` keys in the file's tree `root` (where the reader
// took s.fsw from, with the overrides and drawn values `applied` in place).
std::map<std::string, std::string> FswOrigins(const YAML::Node& root, const std::string& path,
                                              const std::map<std::string, std::string>& applied) {
  std::map<std::string, std::string> origins;
  if (root.IsMap()) {
    for (const auto& kv : root) {
      if (kv.first.IsScalar() && kv.first.Scalar() == "fsw") {
        RecordFswOrigins(kv.second, kv.first.Mark(), "fsw", path, applied, &origins);
      }
    }
  }
  // An override the tree walk did not reach still names itself.
  for (const auto& [key, origin] : applied) {
    if (key == "fsw" || key.rfind("fsw.", 0) == 0) origins.emplace(key, origin);
  }
  return origins;
}

// LoadScenario and LoadScenarioText from the file's YAML tree.
Scenario LoadScenarioTree(YAML::Node root, const std::string& path, const std::vector<std::string>& set_overrides,
                          const std::string& room_model_path, const std::string& fsw_config_path) {
  if (root.IsNull()) throw InputError(path + ": scenario file is empty");
  std::map<std::string, std::string> applied;
  for (const std::string& assignment : set_overrides) {
    if (!root.IsMap()) break;  // the reader reports a non-map top level
    applied.insert(schema::ApplyOverride(root, assignment));
  }
  BroadcastInertiaScale(root);
  // The dispersions leave the tree; the values they draw go into it.
  std::vector<Dispersion> dispersions;
  if (root.IsMap() && root["dispersions"].IsDefined()) {
    dispersions = ReadDispersions(root["dispersions"], path);
    root.remove("dispersions");
  }
  auto read = [&](const YAML::Node& tree) {
    Scenario s;
    s.file = path;
    const YamlReader reader = schema::ReadParams(
        tree, path, applied, s, [](YamlReader& v, Scenario& x) { VisitScenario(v, x); });
    Check(s, reader);
    DeriveSeeds(&s);
    return s;
  };
  // The flight software's overrides, located in the file's tree (a copy has no lines),
  // are checked now as hexfsw will read them.
  auto check_fsw = [&](Scenario* s) {
    s->fsw_origins = FswOrigins(root, path, applied);
    if (s->fsw.IsMap() && s->fsw.size() > 0) EffectiveFswConfig(*s, fsw_config_path);
  };
  if (dispersions.empty()) {
    Scenario s = read(root);
    check_fsw(&s);
    return s;
  }
  const Scenario nominal_scenario = read(YAML::Clone(root));
  const std::vector<DrawnValue> drawn = DrawDispersions(
      dispersions, nominal_scenario.seed, NominalTree(nominal_scenario, dispersions, room_model_path), &root);
  // An error about a drawn value names the dispersion and what it drew (every element,
  // for a list).
  for (const Dispersion& d : dispersions) {
    std::vector<std::string> texts;
    for (const DrawnValue& value : drawn) {
      if (value.name == d.key || DrawnKeyPath(value.name) == d.key) texts.push_back(value.text);
    }
    std::string text = texts.size() == 1 ? texts.front() : "[";
    for (size_t i = 0; texts.size() != 1 && i < texts.size(); ++i) text += (i ? ", " : "") + texts[i];
    if (texts.size() != 1) text += "]";
    applied[DrawnKeyPath(d.key)] = d.origin + ": dispersions." + d.key + " drew " + text + " for seed " +
                                   std::to_string(nominal_scenario.seed);
  }
  Scenario s = read(root);
  s.dispersed = drawn;
  check_fsw(&s);
  return s;
}

}  // namespace

std::string DefaultFswConfigPath() { return HEXSIM_SOURCE_DIR "/fsw/config/default.yaml"; }

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& set_overrides,
                      const std::string& room_model_path, const std::string& fsw_config_path) {
  return LoadScenarioTree(schema::LoadYamlFile(path), path, set_overrides, room_model_path, fsw_config_path);
}

Scenario LoadScenarioText(const std::string& text, const std::string& name,
                          const std::vector<std::string>& set_overrides, const std::string& room_model_path,
                          const std::string& fsw_config_path) {
  return LoadScenarioTree(schema::ParseYamlText(text, name), name, set_overrides, room_model_path,
                          fsw_config_path);
}

YAML::Node EffectiveFswConfig(const Scenario& scenario, const std::string& base_config_path) {
  // Every value of the merged config has an origin: the scenario's, else the base's.
  std::map<std::string, std::string> origins = scenario.fsw_origins;
  YAML::Node merged;
  {
    const std::lock_guard<std::mutex> lock(g_base_configs_mutex);
    const YAML::Node& base = CheckedBaseConfig(base_config_path);
    if (base.IsMap()) {
      const YAML::Node over = scenario.fsw.IsMap() ? scenario.fsw : YAML::Node(YAML::NodeType::Undefined);
      for (const auto& kv : base) {
        if (!kv.first.IsScalar()) continue;
        const YAML::Node child = over.IsDefined() ? ChildNode(over, kv.first.Scalar())
                                                  : YAML::Node(YAML::NodeType::Undefined);
        RecordBaseOrigins(kv.second, kv.first.Mark(), child, "fsw." + kv.first.Scalar(), base_config_path,
                          &origins);
      }
    }
    merged = YAML::Clone(base);
  }
  schema::MergeYaml(merged, scenario.fsw);
  // hexfsw's reader, on the merged config under the key the scenario gives it.
  YAML::Node root(YAML::NodeType::Map);
  root["fsw"] = merged;
  fsw::ReadConfigSection(root, "fsw", scenario.file, origins);
  return merged;
}

std::string DumpScenario(const Scenario& scenario) {
  std::string header;
  if (!scenario.dispersed.empty()) {
    header = "# The values drawn by the dispersions of " + scenario.file + " for seed " +
             std::to_string(scenario.seed) + " (in place below):\n";
    for (const DrawnValue& value : scenario.dispersed) header += "#   " + value.name + ": " + value.text + "\n";
  }
  return header + schema::WriteParams(scenario,
                                      [](schema::YamlWriter& v, Scenario& x) { VisitScenario(v, x); });
}

}  // namespace hexsim::app

#include "sim/app/scenario.h"

#include <cmath>
#include <sstream>

#include "sim/app/yaml_reader.h"

namespace hexsim::app {
namespace {

constexpr double kBig = 1e300;

// Descends `path` (dotted) in `root`, creating maps, and returns the last parent.
YAML::Node Descend(YAML::Node root, const std::vector<std::string>& parts) {
  YAML::Node node = root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node child = node[parts[i]];
    if (!child.IsDefined() || child.IsNull()) {
      node[parts[i]] = YAML::Node(YAML::NodeType::Map);
      child = node[parts[i]];
    }
    node.reset(child);
  }
  return node;
}

void ReadFlightCtrl(YamlMap m, flightctrl::FlightCtrlParams* p) {
  double baud = p->baud, external = p->external_control;
  ReadNumbers(m, {
      {"baud", &baud, 50, 4e6},
      {"external_control", &external, 0, 255},
      {"stick_p", &p->stick_p, 0, 100},
      {"angle_rad_per_stick_unit", &p->angle_rad_per_stick_unit, 0, 1},
      {"yaw_rate_rad_s_per_stick_unit", &p->yaw_rate_rad_s_per_stick_unit, 0, 1},
      {"gas_min_unit", &p->gas_min_unit, 0, 255},
      {"gas_max_unit", &p->gas_max_unit, 0, 255},
      {"angle_gain_unit_per_rad", &p->angle_gain_unit_per_rad, 0, kBig},
      {"rate_gain_unit_per_rad_s", &p->rate_gain_unit_per_rad_s, 0, kBig},
      {"angle_integral_gain_unit_per_rad_s", &p->angle_integral_gain_unit_per_rad_s, 0, kBig},
      {"angle_integral_limit_unit", &p->angle_integral_limit_unit, 0, 255},
      {"attitude_limit_unit", &p->attitude_limit_unit, 0, 255},
      {"yaw_rate_gain_unit_per_rad_s", &p->yaw_rate_gain_unit_per_rad_s, 0, kBig},
      {"yaw_rate_integral_gain_unit_per_rad", &p->yaw_rate_integral_gain_unit_per_rad, 0, kBig},
      {"yaw_limit_unit", &p->yaw_limit_unit, 0, 255},
      {"acc_correction_tau_s", &p->acc_correction_tau_s, -1, kBig},
      {"battery_voltage_V", &p->battery_voltage_V, 0, 60},
  });
  p->baud = static_cast<int>(baud);
  p->external_control = static_cast<int>(external);
  m.Finish();
  try {
    flightctrl::ValidateFlightCtrlParams(*p);
  } catch (const std::invalid_argument& e) {
    throw m.Error("", e.what());
  }
}

void ReadImu(YamlMap m, flightctrl::ImuParams* p) {
  if (m.Bool("noise_free", false)) *p = flightctrl::NoiseFreeImuParams(*p);
  ReadNumbers(m, {
      {"gyro_noise_density_rad_s_rt_hz", &p->gyro_noise_density_rad_s_rt_hz, 0, kBig},
      {"gyro_bias_turn_on_std_rad_s", &p->gyro_bias_turn_on_std_rad_s, 0, kBig},
      {"gyro_bias_random_walk_rad_s2_rt_hz", &p->gyro_bias_random_walk_rad_s2_rt_hz, 0, kBig},
      {"acc_noise_density_m_s2_rt_hz", &p->acc_noise_density_m_s2_rt_hz, 0, kBig},
      {"acc_bias_turn_on_std_m_s2", &p->acc_bias_turn_on_std_m_s2, 0, kBig},
      {"acc_bias_random_walk_m_s3_rt_hz", &p->acc_bias_random_walk_m_s3_rt_hz, 0, kBig},
      {"acc_vibration_m_s2_per_unit2", &p->acc_vibration_m_s2_per_unit2, 0, kBig},
      {"gyro_lsb_rad_s", &p->gyro_lsb_rad_s, 0, kBig},
      {"acc_lsb_m_s2", &p->acc_lsb_m_s2, 0, kBig},
      {"gyro_lowpass_hz", &p->gyro_lowpass_hz, 0, kBig},
      {"acc_lowpass_hz", &p->acc_lowpass_hz, 0, kBig},
  });
  m.Finish();
  try {
    flightctrl::ValidateImuParams(*p);
  } catch (const std::invalid_argument& e) {
    throw m.Error("", e.what());
  }
}

void ReadEnvironment(YamlMap m, sim::EnvironmentOptions* env, uint64_t seed) {
  // Wind is given in the room's NED frame; MuJoCo's world is x north, y west, z up.
  const std::vector<double> wind = m.Numbers("wind_ned_m_s", {0, 0, 0}, 3);
  env->wind_world_m_s = Eigen::Vector3d(wind[0], -wind[1], -wind[2]);
  env->gust_std_m_s = m.Number("gust_std_m_s", env->gust_std_m_s, 0, 20);
  env->gust_tau_s = m.Number("gust_tau_s", env->gust_tau_s, 1e-3, 1e3);
  env->ground_effect = m.Bool("ground_effect", env->ground_effect);
  env->seed = seed ^ 0x9e3779b97f4a7c15ULL;
  m.Finish();
}

FaultSpec ReadFault(YamlMap m) {
  FaultSpec f;
  f.type = FaultTypeFromName(m.Choice("type", "", {"motor_failure", "mocap_outage", "imu_hiccup",
                                                    "serial_stall", "gs_clock_step"}));
  f.t_s = m.RequiredNumber("t_s", 0, kBig);
  f.duration_s = m.Number("duration_s", 0.0, 0, kBig);
  if (f.type == FaultType::kMotorFailure) {
    f.motor = static_cast<int>(m.Integer("motor", 0, 1, 6));
    if (f.motor == 0) throw m.Error("motor", "is required for motor_failure (1-6)");
  }
  if (f.type == FaultType::kGsClockStep) f.value_s = m.RequiredNumber("value_s", -1e6, 1e6);
  if (FaultNeedsDuration(f.type) && f.duration_s <= 0.0) {
    throw m.Error("duration_s", std::string("must be > 0 for ") + FaultTypeName(f.type));
  }
  m.Finish();
  return f;
}

void ReadMocap(YamlMap m, double* rate_hz, groundstation::CortexParams* p) {
  *rate_hz = m.Number("rate_hz", *rate_hz, 1, 2000);
  ReadNumbers(m, {
      {"position_jitter_std_m", &p->position_jitter_std_m, 0, 1},
      {"angle_jitter_std_rad", &p->angle_jitter_std_rad, 0, 1},
      {"dropout_probability", &p->dropout_probability, 0, 1},
      {"dropout_rate_hz", &p->dropout_rate_hz, 0, 1000},
      {"dropout_mean_s", &p->dropout_mean_s, 1e-6, 1e6},
  });
  m.Finish();
}

void ReadGroundStation(YamlMap m, groundstation::GroundStationParams* p) {
  p->mode = m.Choice("mode", "push", {"push", "trigger"}) == "push"
                ? groundstation::GroundStationMode::kPush
                : groundstation::GroundStationMode::kTrigger;
  YamlMap sampling = m.Map("sampling");
  ReadNumbers(sampling, {
      {"rate_hz", &p->sampling.rate_hz, 0.1, 200},
      {"phase_s", &p->sampling.phase_s, 0, 10},
      {"velocity_cutoff_hz", &p->sampling.velocity_cutoff_hz, 0.01, 100},
      {"trigger_buffer_s", &p->sampling.trigger_buffer_s, 0.01, 60},
      {"trigger_max_mismatch_s", &p->sampling.trigger_max_mismatch_s, 0, 10},
  });
  sampling.Finish();
  YamlMap link = m.Map("link");
  ReadNumbers(link, {
      {"processing_delay_s", &p->link.processing_delay_s, 0, 10},
      {"turnaround_s", &p->link.turnaround_s, 0, 1},
      {"drop_probability", &p->link.drop_probability, 0, 1},
      {"outage_rate_hz", &p->link.outage_rate_hz, 0, 100},
      {"outage_mean_s", &p->link.outage_mean_s, 1e-6, 1e6},
  });
  for (const char* direction : {"downlink", "uplink"}) {
    groundstation::LinkDelayParams* d =
        std::string(direction) == "downlink" ? &p->link.downlink : &p->link.uplink;
    YamlMap delay = link.Map(direction);
    ReadNumbers(delay, {{"mean_s", &d->mean_s, 0, 10}, {"std_s", &d->std_s, 0, 10}});
    delay.Finish();
  }
  p->link.allow_reordering = link.Bool("allow_reordering", p->link.allow_reordering);
  link.Finish();
  YamlMap noise = m.Map("noise");
  ReadNumbers(noise, {
      {"position_std_m", &p->noise.position_std_m, 0, 10},
      {"heading_std_rad", &p->noise.heading_std_rad, 0, 10},
      {"attitude_std_rad", &p->noise.attitude_std_rad, 0, 10},
  });
  noise.Finish();
  YamlMap clock = m.Map("clock");
  ReadNumbers(clock, {{"offset_s", &p->clock.offset_s, -1e6, 1e6},
                      {"drift_ppm", &p->clock.drift_ppm, -1e4, 1e4}});
  clock.Finish();
  YamlMap faults = m.Map("faults");
  p->faults.keep_one_in_n = static_cast<int>(faults.Integer("keep_one_in_n", 1, 1, 1000));
  p->faults.noise_std_as_variance = faults.Bool("noise_std_as_variance", false);
  faults.Finish();
  m.Finish();
  try {
    groundstation::Validate(*p);
  } catch (const std::invalid_argument& e) {
    throw m.Error("", e.what());
  }
}

flightctrl::RcScript ReadRc(YamlMap m) {
  flightctrl::RcScript rc;
  rc.arm_time_s = m.Number("arm_s", 0.5, 0, kBig);
  rc.disarm_time_s = m.Number("disarm_s", rc.disarm_time_s, 0, kBig);
  rc.throttle_unit = m.Number("throttle_unit", rc.throttle_unit, 0, 255);
  rc.external_switch_on = m.Bool("extern_switch", rc.external_switch_on);
  for (YamlMap& e : m.MapList("events")) {
    flightctrl::RcEvent event;
    event.t_s = e.RequiredNumber("t_s", 0, kBig);
    const std::string channel =
        e.Choice("channel", "", {"throttle", "nick", "roll", "yaw", "extern_switch"});
    using flightctrl::RcChannel;
    event.channel = channel == "throttle" ? RcChannel::kThrottle
                    : channel == "nick"   ? RcChannel::kNick
                    : channel == "roll"   ? RcChannel::kRoll
                    : channel == "yaw"    ? RcChannel::kYaw
                                          : RcChannel::kExternalSwitch;
    const bool is_throttle = event.channel == RcChannel::kThrottle;
    event.value = e.RequiredNumber("value", is_throttle ? 0 : -127, is_throttle ? 255 : 127);
    event.ramp_s = e.Number("ramp_s", 0.0, 0, kBig);
    e.Finish();
    rc.events.push_back(event);
  }
  m.Finish();
  return rc;
}

RenderSettings ReadRender(YamlMap m) {
  RenderSettings r;
  r.enabled = m.Bool("enabled", r.enabled);
  r.view = m.String("view", r.view);
  if (r.view != "chase" && r.view != "top" &&
      !(r.view.size() == 6 && r.view.compare(0, 5, "room:") == 0 && r.view[5] >= '1' &&
        r.view[5] <= '8')) {
    throw m.Error("view", "'" + r.view + "' is not chase, top or room:1..room:8");
  }
  const std::vector<double> size = m.Numbers("size", {640.0, 480.0}, 2);
  if (size[0] < 16 || size[1] < 16 || size[0] > 1280 || size[1] > 720) {
    throw m.Error("size", "must be between 16x16 and 1280x720 (the model's offscreen buffer)");
  }
  r.width = static_cast<int>(size[0]);
  r.height = static_cast<int>(size[1]);
  r.fps = m.Number("fps", r.fps, 1, 120);
  r.overlays = m.Bool("overlays", r.overlays);
  m.Finish();
  return r;
}

}  // namespace

void ApplySetOverride(YAML::Node& root, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw InputError("--set '" + assignment + "': expected key.path=value");
  }
  std::vector<std::string> parts;
  std::istringstream keys(assignment.substr(0, eq));
  std::string part;
  while (std::getline(keys, part, '.')) {
    if (part.empty()) throw InputError("--set '" + assignment + "': empty key in path");
    parts.push_back(part);
  }
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw InputError("--set '" + assignment + "': value is not valid YAML: " + e.msg);
  }
  YAML::Node parent = Descend(root, parts);
  if (!parent.IsMap() && parent.IsDefined() && !parent.IsNull()) {
    throw InputError("--set '" + assignment + "': parent of '" + parts.back() + "' is not a map");
  }
  parent[parts.back()] = value;
}

void MergeYaml(YAML::Node& base, const YAML::Node& overrides) {
  if (!overrides.IsMap()) return;
  for (const auto& kv : overrides) {
    const std::string key = kv.first.as<std::string>();
    YAML::Node existing = base[key];
    if (existing.IsMap() && kv.second.IsMap()) {
      MergeYaml(existing, kv.second);
    } else {
      base[key] = YAML::Clone(kv.second);
    }
  }
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& set_overrides) {
  YAML::Node root = LoadYamlFile(path);
  if (root.IsNull()) throw InputError(path + ": scenario file is empty");
  for (const std::string& assignment : set_overrides) ApplySetOverride(root, assignment);

  Scenario s;
  s.file = path;
  s.resolved = root;
  YamlMap top(root, path, "");
  s.name = top.String("name", "");
  if (s.name.empty()) throw top.Error("name", "is required");
  s.description = top.String("description", "");
  s.duration_s = top.RequiredNumber("duration_s", 0.1, 36000);
  s.seed = static_cast<uint64_t>(top.Integer("seed", 1, 0, (1LL << 62)));

  YamlMap physics = top.Map("physics");
  s.world.timestep_s = physics.Number("timestep_s", s.world.timestep_s, 1e-5, 0.01);
  physics.Finish();

  YamlMap vehicle = top.Map("vehicle");
  for (const std::string& key : vehicle.Keys()) {
    s.vehicle[key] = vehicle.Number(key, 0.0);
  }

  YamlMap initial = top.Map("initial");
  const std::vector<double> p = initial.Numbers("position_ned_m", {0, 0, 0}, 3);
  s.initial.p_ned_m = Eigen::Vector3d(p[0], p[1], p[2]);
  s.initial.psi_rad = initial.Number("psi_rad", 0.0, -M_PI, M_PI);
  s.initial.on_floor = initial.Bool("on_floor", true);
  initial.Finish();

  ReadEnvironment(top.Map("environment"), &s.world.environment, s.seed);
  s.rc = ReadRc(top.Map("rc"));
  ReadFlightCtrl(top.Map("flightctrl"), &s.flightctrl);
  ReadImu(top.Map("imu"), &s.imu);

  ReadMocap(top.Map("mocap"), &s.mocap_rate_hz, &s.ground_station.cortex);
  ReadGroundStation(top.Map("ground_station"), &s.ground_station.ground_station);
  // Each random stage gets its own stream derived from the scenario seed.
  s.ground_station.cortex.seed = s.seed * 4 + 1;
  s.ground_station.ground_station.seed = s.seed * 4 + 2;

  s.fsw = YAML::Clone(top.Raw("fsw"));
  if (s.fsw.IsDefined() && !s.fsw.IsNull() && !s.fsw.IsMap()) {
    throw top.Error("fsw", "expected a mapping of flight-software config overrides");
  }

  for (YamlMap& f : top.MapList("faults")) s.faults.push_back(ReadFault(f));

  YamlMap expect = top.Map("expect");
  for (const std::string& metric : expect.Keys()) {
    YamlMap bound = expect.Map(metric);
    ExpectBound b;
    b.metric = metric;
    b.min = bound.Number("min", b.min);
    b.max = bound.Number("max", b.max);
    if (!bound.Has("min") && !bound.Has("max")) throw bound.Error("", "needs min or max");
    bound.Finish();
    s.expect.push_back(b);
  }

  YamlMap metrics = top.Map("metrics");
  s.metrics.start_s = metrics.Number("start_s", s.metrics.start_s, 0, kBig);
  s.metrics.end_s = metrics.Number("end_s", s.metrics.end_s, 0, kBig);
  if (s.metrics.end_s <= s.metrics.start_s) {
    throw metrics.Error("end_s", "must be later than start_s");
  }
  metrics.Finish();

  s.render = ReadRender(top.Map("render"));
  top.Finish();
  return s;
}

}  // namespace hexsim::app

#include "bridge/hexgs/hexgs_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>

namespace hexsim::hexgs {
namespace {

// One YAML mapping read with checks; Finish() rejects keys nobody read.
class Section {
 public:
  Section(const YAML::Node& node, const std::string& file, const std::string& path)
      : node_(node), file_(file), path_(path) {
    if (Present(node_) && !node_.IsMap()) Fail(node_, path_.empty() ? "(top level)" : path_, "must be a mapping");
  }

  [[noreturn]] void Fail(const YAML::Node& at, const std::string& key, const std::string& problem) const {
    throw ConfigError(file_ + ":" + std::to_string(at.Mark().line + 1) + ": key '" + key + "': " + problem);
  }

  std::string Key(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  // An absent key or an empty value (`key:`) keeps the default.
  static bool Present(const YAML::Node& n) { return n.IsDefined() && !n.IsNull(); }

  YAML::Node Get(const std::string& key) {
    read_.insert(key);
    return node_ && node_.IsMap() ? node_[key] : YAML::Node();
  }

  void Number(const std::string& key, double* value, double lo, double hi) {
    const YAML::Node n = Get(key);
    if (!Present(n)) return;
    double v = 0.0;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      Fail(n, Key(key), "must be a number");
    }
    if (!std::isfinite(v) || v < lo || v > hi) {
      Fail(n, Key(key), "must be in [" + Text(lo) + ", " + Text(hi) + "]");
    }
    *value = v;
  }

  void Integer(const std::string& key, long long* value, long long lo, long long hi) {
    const YAML::Node n = Get(key);
    if (!Present(n)) return;
    long long v = 0;
    try {
      v = n.as<long long>();
    } catch (const YAML::Exception&) {
      Fail(n, Key(key), "must be an integer");
    }
    if (v < lo || v > hi) Fail(n, Key(key), "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    *value = v;
  }

  void Bool(const std::string& key, bool* value) {
    const YAML::Node n = Get(key);
    if (!Present(n)) return;
    try {
      *value = n.as<bool>();
    } catch (const YAML::Exception&) {
      Fail(n, Key(key), "must be true or false");
    }
  }

  void String(const std::string& key, std::string* value) {
    const YAML::Node n = Get(key);
    if (!Present(n)) return;
    if (!n.IsScalar()) Fail(n, Key(key), "must be a string");
    *value = n.Scalar();
  }

  void Vector(const std::string& key, Eigen::Vector3d* value) {
    const YAML::Node n = Get(key);
    if (!Present(n)) return;
    if (!n.IsSequence() || n.size() != 3) Fail(n, Key(key), "must be a list of 3 numbers");
    for (size_t i = 0; i < 3; ++i) {
      try {
        (*value)[static_cast<int>(i)] = n[i].as<double>();
      } catch (const YAML::Exception&) {
        Fail(n, Key(key), "must be a list of 3 numbers");
      }
    }
  }

  Section Sub(const std::string& key) { return Section(Get(key), file_, Key(key)); }

  void Finish() const {
    if (!node_ || !node_.IsMap()) return;
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      if (read_.count(key) == 0) Fail(kv.first, Key(key), "unknown key");
    }
  }

  const YAML::Node& node() const { return node_; }

 private:
  static std::string Text(double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return text;
  }

  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::set<std::string> read_;
};

void ReadAxes(Section m, const char* const names[3], std::array<std::string, 3>* axes) {
  for (int i = 0; i < 3; ++i) m.String(names[i], &(*axes)[i]);
  m.Finish();
}

void ReadGroundStation(Section m, groundstation::GroundStationParams* p) {
  std::string mode = p->mode == groundstation::GroundStationMode::kPush ? "push" : "trigger";
  const YAML::Node mode_node = m.node() ? m.node()["mode"] : YAML::Node();
  m.String("mode", &mode);
  if (mode != "push" && mode != "trigger") m.Fail(mode_node, m.Key("mode"), "must be push or trigger");
  p->mode = mode == "push" ? groundstation::GroundStationMode::kPush : groundstation::GroundStationMode::kTrigger;
  Section s = m.Sub("sampling");
  s.Number("rate_hz", &p->sampling.rate_hz, 0.1, 200);
  s.Number("phase_s", &p->sampling.phase_s, 0, 10);
  s.Number("velocity_cutoff_hz", &p->sampling.velocity_cutoff_hz, 0.01, 100);
  s.Number("trigger_buffer_s", &p->sampling.trigger_buffer_s, 0.01, 60);
  s.Number("trigger_max_mismatch_s", &p->sampling.trigger_max_mismatch_s, 1e-6, 10);
  s.Finish();
  Section l = m.Sub("link");
  l.Number("processing_delay_s", &p->link.processing_delay_s, 0, 10);
  l.Number("turnaround_s", &p->link.turnaround_s, 0, 1);
  l.Number("drop_probability", &p->link.drop_probability, 0, 1);
  l.Number("outage_rate_hz", &p->link.outage_rate_hz, 0, 100);
  l.Number("outage_mean_s", &p->link.outage_mean_s, 1e-6, 1e6);
  for (const char* direction : {"downlink", "uplink"}) {
    groundstation::LinkDelayParams* d = std::string(direction) == "downlink" ? &p->link.downlink : &p->link.uplink;
    Section delay = l.Sub(direction);
    delay.Number("mean_s", &d->mean_s, 0, 10);
    delay.Number("std_s", &d->std_s, 0, 10);
    delay.Finish();
  }
  l.Bool("allow_reordering", &p->link.allow_reordering);
  l.Finish();
  Section n = m.Sub("noise");
  n.Number("position_std_m", &p->noise.position_std_m, 0, 10);
  n.Number("heading_std_rad", &p->noise.heading_std_rad, 0, 10);
  n.Number("attitude_std_rad", &p->noise.attitude_std_rad, 0, 10);
  n.Finish();
  Section c = m.Sub("clock");
  c.Number("offset_s", &p->clock.offset_s, -1e6, 1e6);
  c.Number("drift_ppm", &p->clock.drift_ppm, -1e4, 1e4);
  c.Finish();
  Section f = m.Sub("faults");
  long long keep = p->faults.keep_one_in_n;
  f.Integer("keep_one_in_n", &keep, 1, 1000);
  p->faults.keep_one_in_n = static_cast<int>(keep);
  f.Bool("noise_std_as_variance", &p->faults.noise_std_as_variance);
  f.Finish();
  long long seed = static_cast<long long>(p->seed);
  m.Integer("seed", &seed, 0, (1LL << 62));
  p->seed = static_cast<uint64_t>(seed);
  m.Finish();
}

RelayParams Parse(const YAML::Node& root, const std::string& name) {
  RelayParams p;
  Section top(root, name, "");
  Section mocap = top.Sub("mocap");
  static const char* const kWorld[3] = {"north", "east", "down"};
  static const char* const kBody[3] = {"forward", "right", "down"};
  ReadAxes(mocap.Sub("world_axes"), kWorld, &p.mapping.world_north_east_down);
  ReadAxes(mocap.Sub("body_axes"), kBody, &p.mapping.body_forward_right_down);
  mocap.Vector("ned_origin_m", &p.mapping.ned_origin_m);
  std::string sample_time = "receive";
  const YAML::Node st_node = mocap.node() ? mocap.node()["sample_time"] : YAML::Node();
  mocap.String("sample_time", &sample_time);
  if (sample_time != "receive" && sample_time != "source") {
    mocap.Fail(st_node, "mocap.sample_time", "must be receive or source");
  }
  p.sample_time = sample_time == "receive" ? SampleTime::kReceive : SampleTime::kSource;
  mocap.Number("latency_s", &p.latency_s, 0, 1);
  mocap.Finish();
  ReadGroundStation(top.Sub("ground_station"), &p.ground_station);
  top.Finish();
  // Cross-field checks of the stage and the mapping, reported against the file.
  try {
    groundstation::Validate(p.ground_station);
    AxisMapping check(p.mapping);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(name + ": " + e.what());
  }
  return p;
}

}  // namespace

RelayParams ParseHexgsConfig(const std::string& yaml_text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return Parse(root, name);
}

RelayParams LoadHexgsConfig(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return Parse(root, path);
}

}  // namespace hexsim::hexgs

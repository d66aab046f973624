#include "fsw/config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <set>
#include <sstream>
#include <utility>
#include <variant>

#include <Eigen/Core>

namespace hexsim::fsw {
namespace {

// The schema of the configuration is written once, in VisitConfig(). It is walked by
// two visitors: Reader (YAML -> struct, with checks) and Writer (struct -> YAML), so
// the keys that are read and the keys that are printed can never differ.

constexpr double kPi = 3.14159265358979323846;

template <class E>
using Choices = std::vector<std::pair<const char*, E>>;

// Formats a double with the fewest digits that read back to the same value.
std::string FormatDouble(double value) {
  char text[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(text, sizeof(text), "%.*g", precision, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  std::string out = text;
  // Keep integral values recognisably floating point.
  if (out.find_first_of(".eEn") == std::string::npos) out += ".0";
  return out;
}

// One YAML mapping being read, with the keys consumed so far.
struct MapContext {
  YAML::Node node;     // a map, or undefined/null when the section is absent
  std::string path;    // full key path of this map ("" at the top)
  std::set<std::string> read;
};

// YAML -> FswConfig. Every accessor checks type and range and marks the key as read;
// EndMap() rejects keys that nobody read.
class Reader {
 public:
  Reader(YAML::Node root, std::string file, std::map<std::string, std::string> overrides)
      : file_(std::move(file)), overrides_(std::move(overrides)) {
    stack_.push_back(MapContext{root, "", {}});
    CheckIsMap(stack_.back());
  }

  template <class F>
  void Section(const char* key, F&& body) {
    MapContext& parent = stack_.back();
    parent.read.insert(key);
    YAML::Node child = Child(parent, key);
    std::string path = Join(parent.path, key);
    if (child.IsDefined()) nodes_.emplace(path, KeyNode(parent, key));
    stack_.push_back(MapContext{child, path, {}});
    CheckIsMap(stack_.back());
    body();
    EndMap();
  }

  void Num(const char* key, double& value, double lo, double hi) {
    YAML::Node node = Value(key);
    if (!node) return;
    value = ToDouble(node, key);
    CheckRange(node, key, value, lo, hi);
  }

  void Int(const char* key, int& value, int lo, int hi) {
    YAML::Node node = Value(key);
    if (!node) return;
    long long parsed = 0;
    if (!node.IsScalar() || !YAML::convert<long long>::decode(node, parsed)) {
      throw Error(node, key, "expected an integer, got " + Describe(node));
    }
    CheckRange(node, key, static_cast<double>(parsed), lo, hi);
    value = static_cast<int>(parsed);
  }

  void Bool(const char* key, bool& value) {
    YAML::Node node = Value(key);
    if (!node) return;
    bool parsed = false;
    if (!node.IsScalar() || !YAML::convert<bool>::decode(node, parsed)) {
      throw Error(node, key, "expected true or false, got " + Describe(node));
    }
    value = parsed;
  }

  template <size_t N>
  void Nums(const char* key, std::array<double, N>& value, double lo, double hi) {
    YAML::Node node = Value(key);
    if (!node) return;
    ReadRow(node, key, value.data(), N, lo, hi);
  }

  template <int N>
  void Nums(const char* key, Eigen::Matrix<double, N, 1>& value, double lo, double hi) {
    YAML::Node node = Value(key);
    if (!node) return;
    ReadRow(node, key, value.data(), N, lo, hi);
  }

  template <class E>
  void Choice(const char* key, E& value, const Choices<E>& choices) {
    YAML::Node node = Value(key);
    if (!node) return;
    std::string names;
    if (node.IsScalar()) {
      for (const auto& [name, option] : choices) {
        if (node.Scalar() == name) {
          value = option;
          return;
        }
      }
    }
    for (const auto& [name, option] : choices) names += std::string(names.empty() ? "" : ", ") + name;
    throw Error(node, key, "expected one of {" + names + "}, got " + Describe(node));
  }

  // A list of maps; `body(element)` reads one element inside its own map context.
  template <class T, class F>
  void List(const char* key, std::vector<T>& value, F&& body) {
    YAML::Node node = Value(key);
    if (!node) return;
    if (!node.IsSequence()) throw Error(node, key, "expected a list, got " + Describe(node));
    value.assign(node.size(), T{});
    const std::string path = Join(stack_.back().path, key);
    for (size_t i = 0; i < node.size(); ++i) {
      stack_.push_back(MapContext{node[i], path + "." + std::to_string(i), {}});
      nodes_.emplace(stack_.back().path, node[i]);
      if (!node[i].IsMap()) throw ErrorAt(node[i], stack_.back().path, "expected a mapping, got " + Describe(node[i]));
      body(value[i]);
      EndMap();
    }
  }

  // A list of fixed-size rows of numbers.
  template <size_t N>
  void Rows(const char* key, std::vector<std::array<double, N>>& value, double lo, double hi) {
    YAML::Node node = Value(key);
    if (!node) return;
    if (!node.IsSequence()) throw Error(node, key, "expected a list, got " + Describe(node));
    value.assign(node.size(), std::array<double, N>{});
    for (size_t i = 0; i < node.size(); ++i) {
      ReadRow(node[i], std::string(key) + "." + std::to_string(i), value[i].data(), N, lo, hi);
    }
  }

  // The type tag decides which fields a list element has, so it is read first.
  template <class E>
  E Peek(const char* key, E fallback, const Choices<E>& choices) {
    E value = fallback;
    Choice(key, value, choices);
    return value;
  }

  // Checks the top-level map for unknown keys once everything has been read.
  void Finish() { EndMap(); }

  // True when the value at full key `path` was present (and not null).
  bool Given(const std::string& path) const { return nodes_.count(path) > 0; }

  // An error about the value read at full key `path` (for checks across keys).
  ConfigError ErrorFor(const std::string& path, const std::string& problem) {
    const auto it = nodes_.find(path);
    return ErrorAt(it != nodes_.end() ? it->second : YAML::Node(YAML::NodeType::Undefined), path,
                   problem);
  }

 private:
  static std::string Join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  static std::string Describe(const YAML::Node& node) {
    if (node.IsScalar()) return "'" + node.Scalar() + "'";
    if (node.IsSequence()) return "a list";
    if (node.IsMap()) return "a mapping";
    return "nothing";
  }

  static YAML::Node Child(const MapContext& context, const std::string& key) {
    if (!context.node || !context.node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& map = context.node;
    for (const auto& kv : map) {
      if (kv.first.IsScalar() && kv.first.Scalar() == key) return kv.second;
    }
    return YAML::Node(YAML::NodeType::Undefined);
  }

  // The key node of `key` (for its line), or an undefined node when absent.
  static YAML::Node KeyNode(const MapContext& context, const std::string& key) {
    if (!context.node || !context.node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
    const YAML::Node& map = context.node;
    for (const auto& kv : map) {
      if (kv.first.IsScalar() && kv.first.Scalar() == key) return kv.first;
    }
    return YAML::Node(YAML::NodeType::Undefined);
  }

  // The value at `key` in the current map, or an invalid node when absent/null.
  YAML::Node Value(const std::string& key) {
    MapContext& context = stack_.back();
    context.read.insert(key);
    YAML::Node node = Child(context, key);
    if (!node.IsDefined() || node.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
    nodes_.emplace(Join(context.path, key), node);
    return node;
  }

  void CheckIsMap(const MapContext& context) {
    if (context.node.IsDefined() && !context.node.IsNull() && !context.node.IsMap()) {
      throw ErrorAt(context.node, context.path.empty() ? "(top level)" : context.path,
                    "expected a mapping, got " + Describe(context.node));
    }
  }

  void EndMap() {
    MapContext& context = stack_.back();
    if (context.node.IsDefined() && context.node.IsMap()) {
      for (const auto& kv : context.node) {
        const std::string name = kv.first.IsScalar() ? kv.first.Scalar() : "?";
        if (!context.read.count(name)) {
          throw ErrorAt(kv.first, Join(context.path, name), "unknown key");
        }
      }
    }
    stack_.pop_back();
  }

  double ToDouble(const YAML::Node& node, const std::string& key) {
    double value = 0.0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, value)) {
      throw Error(node, key, "expected a number, got " + Describe(node));
    }
    if (!std::isfinite(value)) throw Error(node, key, "expected a finite number, got " + Describe(node));
    return value;
  }

  void CheckRange(const YAML::Node& node, const std::string& key, double value, double lo, double hi) {
    if (value < lo || value > hi) {
      std::ostringstream problem;
      problem << "value " << FormatDouble(value) << " is outside [" << FormatDouble(lo) << ", "
              << FormatDouble(hi) << "]";
      throw Error(node, key, problem.str());
    }
  }

  void ReadRow(const YAML::Node& node, const std::string& key, double* out, size_t n, double lo,
               double hi) {
    if (!node.IsSequence() || node.size() != n) {
      throw Error(node, key, "expected a list of " + std::to_string(n) + " numbers, got " +
                                 (node.IsSequence() ? "a list of " + std::to_string(node.size())
                                                    : Describe(node)));
    }
    for (size_t i = 0; i < n; ++i) {
      const std::string element = key + "[" + std::to_string(i) + "]";
      out[i] = ToDouble(node[i], element);
      CheckRange(node[i], element, out[i], lo, hi);
    }
  }

  ConfigError Error(const YAML::Node& node, const std::string& key, const std::string& problem) {
    return ErrorAt(node, Join(stack_.back().path, key), problem);
  }

  // Names the override that supplied `path` (or a parent of it), else file and line.
  ConfigError ErrorAt(const YAML::Node& node, const std::string& path, const std::string& problem) {
    for (const auto& [override_path, text] : overrides_) {
      if (path == override_path || path.rfind(override_path + ".", 0) == 0 ||
          path.rfind(override_path + "[", 0) == 0) {
        return ConfigError("--set " + override_path + "=" + text + ": key '" + path + "': " + problem);
      }
    }
    std::ostringstream where;
    where << file_;
    const YAML::Mark mark = node.IsDefined() ? node.Mark() : YAML::Mark::null_mark();
    if (mark.line >= 0) where << ":" << mark.line + 1;
    return ConfigError(where.str() + ": key '" + path + "': " + problem);
  }

  std::string file_;
  std::map<std::string, std::string> overrides_;
  std::vector<MapContext> stack_;
  std::map<std::string, YAML::Node> nodes_;  // every value read, by full key path
};

// FswConfig -> YAML text, in the same order and with the same keys as Reader.
class Writer {
 public:
  Writer() { out_ << YAML::BeginMap; }

  template <class F>
  void Section(const char* key, F&& body) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginMap;
    body();
    out_ << YAML::EndMap;
  }
  void Num(const char* key, double& value, double, double) {
    out_ << YAML::Key << key << YAML::Value << FormatDouble(value);
  }
  void Int(const char* key, int& value, int, int) { out_ << YAML::Key << key << YAML::Value << value; }
  void Bool(const char* key, bool& value) {
    out_ << YAML::Key << key << YAML::Value << (value ? "true" : "false");
  }
  template <size_t N>
  void Nums(const char* key, std::array<double, N>& value, double, double) {
    out_ << YAML::Key << key << YAML::Value;
    WriteRow(value.data(), N);
  }
  template <int N>
  void Nums(const char* key, Eigen::Matrix<double, N, 1>& value, double, double) {
    out_ << YAML::Key << key << YAML::Value;
    WriteRow(value.data(), N);
  }
  template <class E>
  void Choice(const char* key, E& value, const Choices<E>& choices) {
    for (const auto& [name, option] : choices) {
      if (option == value) {
        out_ << YAML::Key << key << YAML::Value << name;
        return;
      }
    }
  }
  template <class T, class F>
  void List(const char* key, std::vector<T>& value, F&& body) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    for (T& element : value) {
      out_ << YAML::BeginMap;
      body(element);
      out_ << YAML::EndMap;
    }
    out_ << YAML::EndSeq;
  }
  template <size_t N>
  void Rows(const char* key, std::vector<std::array<double, N>>& value, double, double) {
    out_ << YAML::Key << key << YAML::Value << YAML::BeginSeq;
    for (auto& row : value) WriteRow(row.data(), N);
    out_ << YAML::EndSeq;
  }
  template <class E>
  E Peek(const char* key, E fallback, const Choices<E>&) {
    return fallback;
  }

  std::string Text() {
    out_ << YAML::EndMap;
    return std::string(out_.c_str()) + "\n";
  }

 private:
  void WriteRow(const double* row, size_t n) {
    out_ << YAML::Flow << YAML::BeginSeq;
    for (size_t i = 0; i < n; ++i) out_ << FormatDouble(row[i]);
    out_ << YAML::EndSeq;
  }

  YAML::Emitter out_;
};

// The segment types by their YAML name (the names of SegmentTypeName()).
enum class SegType { kHover, kSmoothLine, kTakeoff, kLand, kWaypoints, kCircle, kFigure8 };
const Choices<SegType>& SegmentTypes() {
  static const Choices<SegType> kTypes = {
      {"hover", SegType::kHover},         {"smooth_line", SegType::kSmoothLine},
      {"takeoff", SegType::kTakeoff},     {"land", SegType::kLand},
      {"waypoints", SegType::kWaypoints}, {"circle", SegType::kCircle},
      {"figure8", SegType::kFigure8}};
  return kTypes;
}

// One trajectory segment: the type tag, then only the fields that type uses.
template <class V>
void VisitSegment(V& v, TrajectorySegment& segment) {
  SegType type = static_cast<SegType>(segment.index());
  type = v.Peek("type", type, SegmentTypes());
  if (static_cast<size_t>(type) != segment.index()) {
    switch (type) {
      case SegType::kHover: segment = HoverParams{}; break;
      case SegType::kSmoothLine: segment = SmoothLineParams{}; break;
      case SegType::kTakeoff: segment = TakeoffParams{}; break;
      case SegType::kLand: segment = LandingParams{}; break;
      case SegType::kWaypoints: segment = WaypointsParams{}; break;
      case SegType::kCircle: segment = CircleParams{}; break;
      case SegType::kFigure8: segment = FigureEightParams{}; break;
    }
  }
  v.Choice("type", type, SegmentTypes());
  if (auto* s = std::get_if<HoverParams>(&segment)) {
    v.Num("duration_s", s->duration_s, 0, 1e5);
  } else if (auto* s = std::get_if<SmoothLineParams>(&segment)) {
    v.Nums("end_ned_m", s->end_ned_m, -1000, 1000);
    v.Num("max_speed_m_s", s->max_speed_m_s, 0.001, 10);
    v.Num("max_accel_m_s2", s->max_accel_m_s2, 0.001, 20);
    v.Num("hover_before_s", s->hover_before_s, 0, 1e5);
    v.Num("hover_after_s", s->hover_after_s, 0, 1e5);
  } else if (auto* s = std::get_if<TakeoffParams>(&segment)) {
    v.Num("height_m", s->height_m, 0.01, 100);
    v.Num("max_climb_speed_m_s", s->max_climb_speed_m_s, 0.001, 10);
  } else if (auto* s = std::get_if<LandingParams>(&segment)) {
    v.Num("descent_speed_m_s", s->descent_speed_m_s, 0.001, 10);
    v.Num("touchdown_speed_m_s", s->touchdown_speed_m_s, 0.001, 10);
    v.Num("sink_m", s->sink_m, 0.001, 10);
  } else if (auto* s = std::get_if<WaypointsParams>(&segment)) {
    v.List("waypoints", s->waypoints, [&](Waypoint& w) {
      v.Nums("p_ned_m", w.p_ned_m, -1000, 1000);
      v.Num("psi_rad", w.psi_rad, -kPi, kPi);
      v.Num("hold_s", w.hold_s, 0, 1e5);
    });
    v.Num("max_speed_m_s", s->max_speed_m_s, 0.001, 10);
    v.Num("max_yaw_rate_rad_s", s->max_yaw_rate_rad_s, 0.001, 10);
  } else if (auto* s = std::get_if<CircleParams>(&segment)) {
    v.Num("radius_m", s->radius_m, 0.01, 1000);
    v.Num("speed_m_s", s->speed_m_s, 0.001, 10);
    v.Num("revolutions", s->revolutions, 0.001, 1e4);
    v.Bool("clockwise", s->clockwise);
    v.Num("center_bearing_rad", s->center_bearing_rad, -2 * kPi, 2 * kPi);
    v.Num("max_accel_m_s2", s->max_accel_m_s2, 0.001, 20);
  } else if (auto* s = std::get_if<FigureEightParams>(&segment)) {
    v.Num("half_length_m", s->half_length_m, 0.01, 1000);
    v.Num("speed_m_s", s->speed_m_s, 0.001, 10);
    v.Num("laps", s->laps, 0.001, 1e4);
    v.Num("axis_bearing_rad", s->axis_bearing_rad, -2 * kPi, 2 * kPi);
    v.Num("max_accel_m_s2", s->max_accel_m_s2, 0.001, 20);
  }
}

// The whole schema: key names, ranges and nesting of every parameter.
template <class V>
void VisitConfig(V& v, FswConfig& c) {
  v.Section("vehicle", [&] {
    VehicleConfig& x = c.vehicle;
    v.Num("mass_kg", x.mass_kg, 0.1, 50);
    v.Num("g_m_s2", x.g_m_s2, 9.7, 9.9);
    v.Num("k_F_N_per_unit2", x.k_F_N_per_unit2, 1e-7, 1e-1);
    v.Num("lambda_1", x.lambda_1, 0, 1e-1);
    v.Num("lam1x", x.lam1x, 0, 1e-1);
    v.Num("lam1y", x.lam1y, 0, 1e-1);
    v.Num("k_m_per_s", x.k_m_per_s, 0.1, 1000);
    v.Num("motor_min_unit", x.motor_min_unit, 0, 255);
    v.Num("motor_max_unit", x.motor_max_unit, 1, 255);
  });
  v.Section("units", [&] {
    v.Section("debug", [&] {
      DebugUnits& x = c.units.debug;
      v.Num("angle_nick_rad", x.angle_nick_rad, -1, 1);
      v.Num("angle_roll_rad", x.angle_roll_rad, -1, 1);
      v.Num("acc_nick_m_s2", x.acc_nick_m_s2, -1, 1);
      v.Num("acc_roll_m_s2", x.acc_roll_m_s2, -1, 1);
      v.Num("yaw_gyro_rad_s", x.yaw_gyro_rad_s, -1, 1);
      v.Num("acc_z_m_s2", x.acc_z_m_s2, -1, 1);
      v.Num("gas_unit", x.gas_unit, -10, 10);
      v.Num("voltage_V", x.voltage_V, -10, 10);
      v.Num("motor_unit", x.motor_unit, -10, 10);
      v.Num("gyro_nick_rad_s", x.gyro_nick_rad_s, -1, 1);
      v.Num("gyro_roll_rad_s", x.gyro_roll_rad_s, -1, 1);
    });
    v.Section("extern_control", [&] {
      ExternControlUnits& x = c.units.extern_control;
      v.Num("nick_rad_per_unit", x.nick_rad_per_unit, -1, 1);
      v.Num("roll_rad_per_unit", x.roll_rad_per_unit, -1, 1);
      v.Num("yaw_rad_s_per_unit", x.yaw_rad_s_per_unit, -1, 1);
      v.Int("gas_min_unit", x.gas_min_unit, 0, 255);
      v.Int("gas_max_unit", x.gas_max_unit, 0, 255);
      v.Int("nick_max_unit", x.nick_max_unit, 0, 127);
      v.Int("roll_max_unit", x.roll_max_unit, 0, 127);
      v.Int("yaw_max_unit", x.yaw_max_unit, 0, 127);
    });
  });
  v.Section("serial", [&] {
    SerialConfig& x = c.serial;
    v.Int("debug_interval_10ms", x.debug_interval_10ms, 1, 255);
    v.Num("debug_renew_s", x.debug_renew_s, 0.05, 3.5);
    v.Num("request_retry_s", x.request_retry_s, 0.01, 10);
    v.Num("startup_timeout_s", x.startup_timeout_s, 0.1, 600);
    v.Int("confirm_timeout_frames", x.confirm_timeout_frames, 1, 200);
  });
  v.Section("estimator", [&] {
    EstimatorParams& x = c.estimator;
    v.Nums("P0_diag", x.P0_diag, 0, 1e6);
    v.Nums("Q_diag_psd", x.Q_diag_psd, 0, 1e6);
    v.Nums("G_diag_psd", x.G_diag_psd, 0, 1e6);
    v.Nums("R_acc_var_m2_s4", x.R_acc_var_m2_s4, 1e-12, 1e6);
    v.Nums("R_cam_var", x.R_cam_var, 1e-12, 1e6);
    v.Num("alpha_x_m_s2", x.alpha_x_m_s2, -5, 5);
    v.Num("alpha_y_m_s2", x.alpha_y_m_s2, -5, 5);
    v.Nums("gyro_bias_init_rad_s", x.gyro_bias_init_rad_s, -1, 1);
    v.Int("substeps", x.substeps, 1, 1000);
    v.Choice("accel_model", x.accel_model,
             Choices<AccelModel>{{"rotor_drag", AccelModel::kRotorDrag},
                                 {"traditional", AccelModel::kTraditional}});
    v.Choice("motor_model", x.motor_model,
             Choices<MotorModel>{{"setpoint", MotorModel::kSetpointIsSpeed},
                                 {"first_order", MotorModel::kFirstOrderLag}});
    v.Bool("delay_compensation", x.delay_compensation);
    v.Num("max_delay_s", x.max_delay_s, 0, 5);
    v.Num("imu_period_min_s", x.imu_period_min_s, 0.001, 1);
    v.Int("max_cameras_in_horizon", x.max_cameras_in_horizon, 1, 10000);
    v.Num("camera_future_tolerance_s", x.camera_future_tolerance_s, 0, 5);
    v.Num("imu_hiccup_threshold_s", x.imu_hiccup_threshold_s, 0.001, 10);
    v.Num("imu_gap_max_s", x.imu_gap_max_s, 0.001, 100);
    v.Num("acc_gate_chi2", x.acc_gate_chi2, 0, 1e9);
    v.Num("cam_gate_chi2", x.cam_gate_chi2, 0, 1e9);
    v.Int("cam_gate_max_consecutive", x.cam_gate_max_consecutive, 0, 100000);
    v.Int("init_camera_fixes", x.init_camera_fixes, 1, 1000);
    v.Int("init_average_samples", x.init_average_samples, 1, 10000);
    v.Bool("init_gyro_bias_from_mean", x.init_gyro_bias_from_mean);
  });
  v.Section("control", [&] {
    ControllerParams& x = c.control;
    v.Section("lqr", [&] {
      LqrWeights& w = x.lqr;
      v.Nums("q_pos_per_m2", w.q_pos_per_m2, 0, 1e9);
      v.Nums("q_vel_per_m2_s2", w.q_vel_per_m2_s2, 0, 1e9);
      v.Num("q_psi_per_rad2", w.q_psi_per_rad2, 0, 1e9);
      v.Nums("q_int_per_m2_s2", w.q_int_per_m2_s2, 0, 1e9);
      v.Nums("r_acc_per_m2_s4", w.r_acc_per_m2_s4, 1e-9, 1e9);
      v.Num("r_psi_rate_per_rad2_s2", w.r_psi_rate_per_rad2_s2, 1e-9, 1e9);
      v.Bool("use_integrator", w.use_integrator);
    });
    v.Num("integral_limit_m_s", x.integral_limit_m_s, 0.001, 100);
    v.Section("limits", [&] {
      CommandLimits& l = x.limits;
      v.Num("accel_max_horizontal_m_s2", l.accel_max_horizontal_m_s2, 0.01, 50);
      v.Num("accel_max_up_m_s2", l.accel_max_up_m_s2, 0.01, 50);
      v.Num("accel_max_down_m_s2", l.accel_max_down_m_s2, 0.01, 50);
      v.Num("max_tilt_rad", l.max_tilt_rad, 0.01, 1.5);
      v.Num("thrust_min_N", l.thrust_min_N, 0, 1000);
      v.Num("thrust_max_N", l.thrust_max_N, 0.1, 1000);
      v.Num("yaw_rate_max_rad_s", l.yaw_rate_max_rad_s, 0.01, 10);
    });
  });
  v.Section("flight", [&] {
    FlightConfig& x = c.flight;
    v.Num("armed_motor_min_unit", x.armed_motor_min_unit, 0, 255);
    v.Num("armed_hold_s", x.armed_hold_s, 0, 60);
    v.Num("landed_speed_m_s", x.landed_speed_m_s, 0, 5);
    v.Num("landed_hold_s", x.landed_hold_s, 0, 60);
    v.List("trajectory", x.trajectory, [&](TrajectorySegment& s) { VisitSegment(v, s); });
  });
  v.Section("camera", [&] {
    CameraConfig& x = c.camera;
    v.Choice("mode", x.mode,
             Choices<CameraConfig::Mode>{{"push", CameraConfig::Mode::kPush},
                                         {"trigger", CameraConfig::Mode::kTrigger}});
    v.Num("rate_hz", x.rate_hz, 0.1, 100);
    v.Choice("clock_offset", x.clock_offset,
             Choices<CameraConfig::ClockOffset>{{"estimate", CameraConfig::ClockOffset::kEstimate},
                                                {"fixed", CameraConfig::ClockOffset::kFixed}});
    v.Num("fixed_offset_s", x.fixed_offset_s, -1e6, 1e6);
    v.Num("time_sync_period_s", x.time_sync_period_s, 0.01, 60);
    v.Int("time_sync_min_exchanges", x.time_sync_min_exchanges, 1, 10000);
    v.Num("time_sync_step_threshold", x.time_sync_step_threshold, 0, 1000);
    v.Choice("gs_read", x.gs_read,
             Choices<CameraConfig::GsRead>{{"auto", CameraConfig::GsRead::kAuto},
                                           {"d_frame", CameraConfig::GsRead::kAtDFrame},
                                           {"on_arrival", CameraConfig::GsRead::kOnArrival}});
  });
  v.Section("failsafe", [&] {
    FailsafeConfig& x = c.failsafe;
    v.Num("camera_lost_hold_s", x.camera_lost_hold_s, 0.05, 600);
    v.Num("camera_lost_land_s", x.camera_lost_land_s, 0.05, 600);
    v.Num("failsafe_descent_m_s", x.failsafe_descent_m_s, 0.01, 2);
    v.Num("d_frame_silence_s", x.d_frame_silence_s, 0.05, 0.9);
    v.Num("blind_thrust_fraction", x.blind_thrust_fraction, 0.5, 1.0);
    v.Num("blind_descent_max_s", x.blind_descent_max_s, 0.1, 600);
    v.Num("tilt_failure_rad", x.tilt_failure_rad, 0.2, 3.2);
    v.Num("tilt_failure_s", x.tilt_failure_s, 0.0, 10);
  });
  v.Section("log", [&] { v.Num("flush_period_s", c.log.flush_period_s, 0.01, 1.0); });
}

// The estimator's copy of the vehicle constants comes from `vehicle`, the one place
// they are written.
void CopyVehicleConstants(FswConfig* c) {
  EstimatorParams& e = c->estimator;
  e.mass_kg = c->vehicle.mass_kg;
  e.gravity_m_s2 = c->vehicle.g_m_s2;
  e.k_F_N_per_unit2 = c->vehicle.k_F_N_per_unit2;
  e.lambda1_x_N_per_unit_m_s = c->vehicle.lam1x;
  e.lambda1_y_N_per_unit_m_s = c->vehicle.lam1y;
  e.k_m_per_s = c->vehicle.k_m_per_s;
  c->control.vehicle.mass_kg = c->vehicle.mass_kg;
  c->control.vehicle.gravity_m_s2 = c->vehicle.g_m_s2;
}

// Checks that need more than one value; errors point at the first key named.
void CheckConsistency(const FswConfig& c, Reader& reader) {
  auto fail = [&](const std::string& key, const std::string& problem) {
    throw reader.ErrorFor(key, problem);
  };
  if (c.vehicle.motor_min_unit >= c.vehicle.motor_max_unit) {
    fail("vehicle.motor_min_unit", "must be below vehicle.motor_max_unit");
  }
  const ExternControlUnits& u = c.units.extern_control;
  if (u.gas_min_unit > u.gas_max_unit) {
    fail("units.extern_control.gas_min_unit", "must not exceed gas_max_unit");
  }
  if (u.nick_rad_per_unit == 0.0) fail("units.extern_control.nick_rad_per_unit", "must be non-zero");
  if (u.roll_rad_per_unit == 0.0) fail("units.extern_control.roll_rad_per_unit", "must be non-zero");
  if (u.yaw_rad_s_per_unit == 0.0) fail("units.extern_control.yaw_rad_s_per_unit", "must be non-zero");
  if (c.failsafe.camera_lost_hold_s > c.failsafe.camera_lost_land_s) {
    fail("failsafe.camera_lost_hold_s", "must not exceed failsafe.camera_lost_land_s");
  }
  // The components' own validation, reported against the config file.
  try {
    ValidateEstimatorParams(c.estimator);
  } catch (const std::invalid_argument& e) {
    fail("estimator", e.what());
  }
  try {
    Validate(c.control);
  } catch (const std::invalid_argument& e) {
    fail("control", e.what());
  }
  const std::vector<TrajectorySegment>& segments = c.flight.trajectory;
  if (segments.size() < 2 || !std::holds_alternative<TakeoffParams>(segments.front()) ||
      !std::holds_alternative<LandingParams>(segments.back())) {
    fail("flight.trajectory", "must be a list that starts with a takeoff and ends with a land");
  }
  for (size_t i = 0; i < segments.size(); ++i) {
    const std::string key = "flight.trajectory." + std::to_string(i);
    const bool vertical = std::holds_alternative<TakeoffParams>(segments[i]) ||
                          std::holds_alternative<LandingParams>(segments[i]);
    if (vertical && i > 0 && i + 1 < segments.size()) {
      fail(key + ".type", "takeoff and land may only be the first and the last segment");
    }
    try {
      std::visit([](const auto& params) { Validate(params); }, segments[i]);
    } catch (const std::invalid_argument& e) {
      fail(key, e.what());
    }
  }
}

// "a.b.c=value" -> {"a.b.c", "value"}; applies it to `root`, creating maps as needed.
std::pair<std::string, std::string> ApplyOverrideUnchecked(YAML::Node root, const std::string& text) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + text + ": expected KEY.PATH=VALUE");
  }
  const std::string path = text.substr(0, eq);
  const std::string value_text = text.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(value_text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + text + ": value is not valid YAML: " + e.msg);
  }
  std::vector<std::string> parts;
  std::stringstream stream(path);
  for (std::string part; std::getline(stream, part, '.');) {
    if (part.empty()) throw ConfigError("--set " + text + ": empty key in path");
    parts.push_back(part);
  }
  // Walk the tree; numeric parts index into lists.
  std::vector<YAML::Node> chain{root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node current = chain.back();
    const std::string& part = parts[i];
    if (current.IsSequence()) {
      char* end = nullptr;
      const long index = std::strtol(part.c_str(), &end, 10);
      if (*end != '\0' || index < 0 || static_cast<size_t>(index) >= current.size()) {
        throw ConfigError("--set " + text + ": '" + part + "' is not an index of the list");
      }
      chain.push_back(current[static_cast<size_t>(index)]);
    } else {
      if (part.find_first_not_of("0123456789") == std::string::npos && !current[part]) {
        throw ConfigError("--set " + text + ": '" + part +
                          "' is not an index of the list (write the list in the file to override its elements)");
      }
      if (!current[part] || current[part].IsNull()) current[part] = YAML::Node(YAML::NodeType::Map);
      chain.push_back(current[part]);
    }
  }
  YAML::Node parent = chain.back();
  if (parent.IsSequence()) {
    char* end = nullptr;
    const long index = std::strtol(parts.back().c_str(), &end, 10);
    if (*end != '\0' || index < 0 || static_cast<size_t>(index) >= parent.size()) {
      throw ConfigError("--set " + text + ": '" + parts.back() + "' is not an index of the list");
    }
    parent[static_cast<size_t>(index)] = value;
  } else if (parent.IsMap() || parent.IsNull() || !parent.IsDefined()) {
    parent[parts.back()] = value;
  } else {
    throw ConfigError("--set " + text + ": '" + path + "' is inside a value that is not a mapping");
  }
  return {path, value_text};
}

// Applies one override; yaml-cpp's own errors become ConfigError.
std::pair<std::string, std::string> ApplyOverride(YAML::Node root, const std::string& text) {
  try {
    return ApplyOverrideUnchecked(root, text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + text + ": cannot apply: " + e.msg);
  }
}

FswConfig Parse(YAML::Node root, const std::string& name, const std::vector<std::string>& overrides) {
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  std::map<std::string, std::string> applied;
  for (const std::string& text : overrides) {
    if (!root.IsMap()) break;  // the reader reports a non-map top level
    applied.insert(ApplyOverride(root, text));
  }
  FswConfig config;
  Reader reader(root, name, applied);
  VisitConfig(reader, config);
  reader.Finish();
  // Rotor drag per axis defaults to the one physical constant.
  if (!reader.Given("vehicle.lam1x")) config.vehicle.lam1x = config.vehicle.lambda_1;
  if (!reader.Given("vehicle.lam1y")) config.vehicle.lam1y = config.vehicle.lambda_1;
  CopyVehicleConstants(&config);
  CheckConsistency(config, reader);
  return config;
}

}  // namespace

FswConfig ParseConfig(const std::string& yaml_text, const std::string& name,
                      const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  return Parse(root, name, overrides);
}

FswConfig LoadConfig(const std::string& path, const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot open the configuration file");
  } catch (const YAML::ParserException& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg);
  }
  return Parse(root, path, overrides);
}

std::string DumpConfig(const FswConfig& config) {
  FswConfig copy = config;
  Writer writer;
  VisitConfig(writer, copy);
  return writer.Text();
}

}  // namespace hexsim::fsw

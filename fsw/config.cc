#include "fsw/config.h"

#include <yaml-cpp/yaml.h>

#include <utility>
#include <variant>

#include "bridge/schema/yaml_schema.h"

namespace hexsim::fsw {
namespace {

using schema::YamlReader;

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

// Checks that need more than one value; errors point at the first key named (under
// `prefix`, the path of the configuration's section in the file read).
void CheckConsistency(const FswConfig& c, const YamlReader& reader, const std::string& prefix) {
  auto fail = [&](const std::string& key, const std::string& problem) {
    throw reader.ErrorFor(prefix + key, problem);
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
  if (c.failsafe.slow_descent_touchdown_fraction >= c.failsafe.slow_descent_thrust_fraction) {
    fail("failsafe.slow_descent_touchdown_fraction",
         "must be below failsafe.slow_descent_thrust_fraction (the thrust the floor's "
         "contact drives the slow descent below)");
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

// Reads the configuration from `root`, or from its key `section` when not empty.
FswConfig Read(const YAML::Node& root, const std::string& section, const std::string& name,
               const std::map<std::string, std::string>& origins) {
  FswConfig config;
  const YamlReader reader = schema::ReadParams(root, name, origins, config, [&](YamlReader& v, FswConfig& c) {
    if (section.empty()) {
      VisitParams(v, c);
    } else {
      v.Section(section.c_str(), [&] { VisitParams(v, c); });
    }
  });
  const std::string prefix = section.empty() ? "" : section + ".";
  // Rotor drag per axis defaults to the one physical constant.
  if (!reader.Given(prefix + "vehicle.lam1x")) config.vehicle.lam1x = config.vehicle.lambda_1;
  if (!reader.Given(prefix + "vehicle.lam1y")) config.vehicle.lam1y = config.vehicle.lambda_1;
  CopyVehicleConstants(&config);
  CheckConsistency(config, reader, prefix);
  return config;
}

FswConfig Parse(YAML::Node root, const std::string& name, const std::vector<std::string>& overrides) {
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  std::map<std::string, std::string> applied;
  for (const std::string& text : overrides) {
    if (!root.IsMap()) break;  // the reader reports a non-map top level
    applied.insert(schema::ApplyOverride(root, text));
  }
  return Read(root, "", name, applied);
}

}  // namespace

FswConfig ParseConfig(const std::string& yaml_text, const std::string& name,
                      const std::vector<std::string>& overrides) {
  return Parse(schema::ParseYamlText(yaml_text, name), name, overrides);
}

FswConfig LoadConfig(const std::string& path, const std::vector<std::string>& overrides) {
  return Parse(schema::LoadYamlFile(path), path, overrides);
}

FswConfig ReadConfigSection(const YAML::Node& root, const std::string& section, const std::string& name,
                            const std::map<std::string, std::string>& origins) {
  return Read(root, section, name, origins);
}

std::string DumpConfig(const FswConfig& config) {
  return schema::WriteParams(config, [](schema::YamlWriter& v, FswConfig& c) { VisitParams(v, c); });
}

}  // namespace hexsim::fsw

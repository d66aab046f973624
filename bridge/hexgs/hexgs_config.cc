#include "bridge/hexgs/hexgs_config.h"

#include "bridge/schema/yaml_schema.h"

namespace hexsim::hexgs {
namespace {

RelayParams Parse(const YAML::Node& root, const std::string& name) {
  RelayParams p;
  schema::ReadParams(root, name, {}, p, [](schema::YamlReader& v, RelayParams& x) { VisitParams(v, x); });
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
  return Parse(schema::ParseYamlText(yaml_text, name), name);
}

RelayParams LoadHexgsConfig(const std::string& path) { return Parse(schema::LoadYamlFile(path), path); }

std::string DumpHexgsConfig(const RelayParams& params) {
  return schema::WriteParams(params, [](schema::YamlWriter& v, RelayParams& x) { VisitParams(v, x); });
}

}  // namespace hexsim::hexgs

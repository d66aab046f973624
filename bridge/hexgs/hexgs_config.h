// hexgs's configuration file (schema: VisitParams in bridge/hexgs/relay.h): the MoCap
// axis mapping, the sample-time rule and the Ground Station stage (the same keys as a
// scenario's `ground_station:` section, see scenarios/README.md), every corruption off
// unless the file switches it on. Every
// key is checked: an unknown key, a wrong type or a value out of range is an error
// naming the file, line and key. See bridge/hexgs/config/*.yaml and docs/hardware.md.
#pragma once

#include <string>

#include "bridge/hexgs/relay.h"
#include "bridge/wire/check.h"

namespace hexsim::hexgs {

/// Bad configuration. what() is "FILE:LINE: key 'a.b': problem".
using ConfigError = hexsim::InputError;

/// Loads the configuration at `path`; keys left out keep the defaults of RelayParams.
/// Throws ConfigError for a missing or malformed file and for any bad key or value.
RelayParams LoadHexgsConfig(const std::string& path);

/// Parses configuration text; `name` stands for the file name in messages. Throws
/// ConfigError like LoadHexgsConfig.
RelayParams ParseHexgsConfig(const std::string& yaml_text, const std::string& name);

/// Writes the effective configuration, every value, as YAML that ParseHexgsConfig reads
/// back to the same parameters.
std::string DumpHexgsConfig(const RelayParams& params);

}  // namespace hexsim::hexgs

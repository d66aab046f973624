// hexgs's configuration file: the MoCap axis mapping, the sample-time rule and the
// Ground Station stage (the same keys as a scenario's `ground_station:` section, see
// scenarios/README.md), every corruption off unless the file switches it on. Every
// key is checked: an unknown key, a wrong type or a value out of range is an error
// naming the file, line and key. See bridge/hexgs/config/*.yaml and docs/hardware.md.
#pragma once

#include <stdexcept>
#include <string>

#include "bridge/hexgs/relay.h"

namespace hexsim::hexgs {

/// Bad configuration. what() is "FILE:LINE: key 'a.b': problem".
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Loads the configuration at `path`; keys left out keep the defaults of RelayParams.
/// Throws ConfigError for a missing or malformed file and for any bad key or value.
RelayParams LoadHexgsConfig(const std::string& path);

/// Parses configuration text; `name` stands for the file name in messages. Throws
/// ConfigError like LoadHexgsConfig.
RelayParams ParseHexgsConfig(const std::string& yaml_text, const std::string& name);

}  // namespace hexsim::hexgs

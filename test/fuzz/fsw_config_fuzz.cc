// libFuzzer target for hexfsw's configuration loader (ParseConfig).
//
// The input is the file. Invariants: the loader returns a configuration or throws
// ConfigError naming the file (nothing else escapes, no yaml-cpp exception); an
// accepted configuration's DumpConfig reads back to the same text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fsw/config.h"
#include "test/fuzz/fuzz_check.h"

namespace {

void Check(bool ok, const char* what) { hexsim::fuzz::Check(ok, "fsw_config_fuzz", what); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  hexsim::fsw::FswConfig config;
  try {
    config = hexsim::fsw::ParseConfig(text, "fuzz.yaml");
  } catch (const hexsim::fsw::ConfigError& e) {
    Check(std::string(e.what()).find("fuzz.yaml") != std::string::npos, "the error names the file");
    return 0;
  }
  const std::string dump = hexsim::fsw::DumpConfig(config);
  Check(hexsim::fsw::DumpConfig(hexsim::fsw::ParseConfig(dump, "dump.yaml")) == dump, "the dump reads back to itself");
  return 0;
}

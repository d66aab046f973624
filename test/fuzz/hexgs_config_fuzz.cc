// libFuzzer target for hexgs's configuration file reader (ParseHexgsConfig).
//
// The input is the file. Invariants: the reader returns parameters or throws
// hexsim::InputError naming the file (nothing else escapes, no yaml-cpp exception);
// accepted parameters build a relay, and DumpHexgsConfig of them reads back to the
// same text.
#include <cstddef>
#include <cstdint>
#include <string>

#include "bridge/hexgs/hexgs_config.h"
#include "bridge/hexgs/relay.h"
#include "test/fuzz/fuzz_check.h"

namespace {

void Check(bool ok, const char* what) { hexsim::fuzz::Check(ok, "hexgs_config_fuzz", what); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  hexsim::hexgs::RelayParams params;
  try {
    params = hexsim::hexgs::ParseHexgsConfig(text, "fuzz.yaml");
  } catch (const hexsim::InputError& e) {
    Check(std::string(e.what()).find("fuzz.yaml") != std::string::npos, "the error names the file");
    return 0;
  }
  try {
    hexsim::hexgs::Relay relay(params);
  } catch (const hexsim::InputError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    Check(false, "accepted parameters build a relay");
  }
  const std::string dump = hexsim::hexgs::DumpHexgsConfig(params);
  Check(hexsim::hexgs::DumpHexgsConfig(hexsim::hexgs::ParseHexgsConfig(dump, "dump.yaml")) == dump,
        "the dump reads back to itself");
  return 0;
}

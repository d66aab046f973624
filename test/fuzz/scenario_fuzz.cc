// libFuzzer target for the scenario loader (LoadScenarioText), dispersions and all.
//
// The input is the file. Invariants: the loader returns a scenario or throws
// hexsim::InputError naming the file (nothing else escapes, no yaml-cpp exception: the
// CLI turns InputError into exit code 2); an accepted scenario's DumpScenario reads
// back, to a fixed point after one round.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "sim/app/scenario.h"
#include "test/fuzz/fuzz_check.h"

namespace {

void Check(bool ok, const char* what) { hexsim::fuzz::Check(ok, "scenario_fuzz", what); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  hexsim::app::Scenario scenario;
  try {
    scenario = hexsim::app::LoadScenarioText(text, "fuzz.yaml");
  } catch (const hexsim::InputError& e) {
    Check(std::string(e.what()).find("fuzz.yaml") != std::string::npos, "the error names the file");
    return 0;
  }
  // The dump reads back (no error), and from then on is a fixed point: dumped, read and
  // dumped again it is the same text. (The first dump may differ in layout, e.g. an empty
  // mapping, and lists the values drawn by dispersions in a comment.)
  const std::string dump = hexsim::app::DumpScenario(hexsim::app::LoadScenarioText(
      hexsim::app::DumpScenario(scenario), "fuzz.yaml"));
  const std::string again = hexsim::app::DumpScenario(hexsim::app::LoadScenarioText(dump, "fuzz.yaml"));
  if (again != dump) std::fprintf(stderr, "dump:\n%s\nread back and dumped:\n%s\n", dump.c_str(), again.c_str());
  Check(again == dump, "the dump reads back to itself");
  return 0;
}

// `hexsim test`: runs a set of scenarios (each as its own `hexsim run` process, up to
// --jobs at once), checks each against its `expect` bounds and its golden metrics,
// prints a table row per scenario and writes JUnit XML.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace hexsim::app {

/// Golden metrics of one regression scenario, kept next to it as `NAME.golden.json`:
/// `{"tolerance": {"abs": A, "rel": R}, "metrics": {"estimation.n.std": V, ...}}`.
/// A metric passes when |value - golden| <= A + R |golden|.
struct GoldenFile {
  double abs_tolerance = 0.01;
  double rel_tolerance = 0.25;
  nlohmann::json metrics = nlohmann::json::object();
};

/// The metric paths a golden file records: mean and std of every estimation and
/// tracking error (counts are bounded by each scenario's `expect` instead: a tolerance
/// band made for errors is meaningless on a count of 0 or 1).
std::vector<std::string> GoldenMetricPaths(const nlohmann::json& metrics);

/// Reads a golden file. Throws InputError naming the file when it is malformed.
GoldenFile ReadGolden(const std::string& path);
/// Makes a golden file from `metrics` keeping the tolerances of `previous`.
GoldenFile MakeGolden(const nlohmann::json& metrics, const GoldenFile& previous);
/// Writes `golden` to `path` (pretty JSON). Throws std::runtime_error on I/O failure.
void WriteGolden(const std::string& path, const GoldenFile& golden);
/// Compares `metrics` with `golden`; returns one text per metric outside its band.
std::vector<std::string> CompareWithGolden(const nlohmann::json& metrics,
                                           const GoldenFile& golden);

/// Options of `hexsim test`.
struct SuiteOptions {
  std::vector<std::string> paths;  ///< scenario files or folders (searched recursively)
  std::string out_dir = "runs/test";
  std::string junit_path;          ///< empty: no JUnit file
  bool update_golden = false;
  int jobs = 1;
  std::string hexsim_path;         ///< this executable
  std::string fsw_path;            ///< passed on as --fsw when not empty
};

/// Finds the scenario files (*.yaml but not *.sweep.yaml) under `paths`, sorted. Throws InputError for a
/// path that does not exist.
std::vector<std::string> FindScenarios(const std::vector<std::string>& paths);

/// Runs the suite; returns the process exit code (0 all pass, 1 any failure).
int RunSuite(const SuiteOptions& options);

}  // namespace hexsim::app

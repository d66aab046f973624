// `hexsim test`: runs a set of scenarios (each as its own `hexsim run` process, up to
// --jobs at once), checks each against its `expect` bounds and its golden metrics,
// prints a table row per scenario and writes JUnit XML.
#pragma once

#include <nlohmann/json.hpp>

#include "sim/app/scenario.h"

#include <string>
#include <vector>

namespace hexsim::app {

/// Golden metrics of one regression scenario, kept next to it as `NAME.golden.json`.
/// One run's: `{"tolerance": {"abs": A, "rel": R}, "metrics": {"estimation.n.std": V,
/// ...}}`; a metric passes when |value - golden| <= A + R |golden|. A statistical
/// golden's (the scenario's `golden: {seeds: N}`): `{"statistical": {"seeds": N,
/// "first_seed": S, "false_alarm_rate": F}, "metrics": {PATH: {"n": N, "mean": M,
/// "std": SD, "values": [...]}}}`; a metric fails when the t test of the new seeds'
/// values against the golden's (paired on the golden's own seeds, Welch's on others)
/// gives p < F / (number of metrics) (Bonferroni: the whole scenario raises a false
/// alarm at most at rate F).
struct GoldenFile {
  double abs_tolerance = 0.01;
  double rel_tolerance = 0.25;
  int seeds = 0;  ///< > 0 for a statistical golden
  uint64_t first_seed = 1;
  double false_alarm_rate = 0.01;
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

/// Makes a statistical golden from the metrics of the seeds' runs (GoldenMetricPaths of
/// the first), with `settings`' seeds and false-alarm rate.
GoldenFile MakeStatisticalGolden(const std::vector<nlohmann::json>& runs, const GoldenSettings& settings,
                                 const GoldenFile& previous);

/// Compares the seeds' runs with a statistical golden, metric by metric. `same_seeds`:
/// the runs are the golden's own seeds, in its order, so each metric is tested by the
/// paired t test of the per-seed differences (when every seed has it); else by Welch's
/// t test of the two samples. Returns one text per alarm: old and new mean, the
/// difference's (1 - alpha) interval, the test and the p-value; `report` (not null)
/// receives the same line for every metric.
std::vector<std::string> CompareWithStatisticalGolden(const std::vector<nlohmann::json>& runs,
                                                      const GoldenFile& golden, bool same_seeds,
                                                      std::vector<std::string>* report);

/// Options of `hexsim test`.
struct SuiteOptions {
  std::vector<std::string> paths;  ///< scenario files or folders (searched recursively)
  std::string out_dir = "runs/test";
  std::string junit_path;          ///< empty: no JUnit file
  bool update_golden = false;
  int jobs = 1;
  std::string hexsim_path;         ///< this executable
  std::string fsw_path;            ///< passed on as --fsw when not empty
  /// Passed on to every run: the Ground Station link key file (--gs-key) or, when
  /// set, an unsigned link (--insecure-gs); default: each run's key from its seed.
  std::string gs_key_path;
  bool insecure_gs = false;
  long long seed_base = -1;        ///< >= 0: statistical goldens fly seeds from this one
  bool verbose = false;            ///< print every metric's statistical comparison
};

/// Finds the scenario files (*.yaml but not IsScenarioCompanionFile) under `paths`, sorted. Throws InputError for a
/// path that does not exist.
std::vector<std::string> FindScenarios(const std::vector<std::string>& paths);

/// Runs the suite; returns the process exit code: 0 all pass, 1 any failure, 4 the
/// JUnit file or a golden file of --update-golden could not be written (full disk, I/O
/// error; the table is printed first, and the scenario whose golden file it was fails).
int RunSuite(const SuiteOptions& options);

}  // namespace hexsim::app

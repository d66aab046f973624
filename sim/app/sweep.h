// Monte Carlo sweeps (`hexsim sweep`, docs/sweeps.md): one or more scenarios flown over
// a range of seeds, with dispersions drawn per seed and an optional grid of settings,
// each run its own `hexsim run` process; the runs' metrics aggregated into runs.csv and
// summary.json (mean, std, percentiles, success rate with its Wilson interval, the
// worst runs with the command that repeats each).
//
// A sweep directory holds everything: plan.json (what the sweep is), scenarios/ (each
// scenario with the sweep's dispersions, expect bounds and one grid point applied: the
// file a run flies), runs/SCENARIO/POINT/seed_K/ (a run directory plus record.json, its
// verdict, written once it ended), shards/ (one file per finished shard), and the
// results. The results depend on the records only, in run order: any number of jobs or
// shards gives byte-identical runs.csv and summary.json.
#pragma once

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sim/app/child_process.h"
#include "sim/app/metrics.h"

namespace hexsim::app {

/// One point of the grid: a name and the scenario keys it sets.
struct SweepPoint {
  std::string name;
  std::vector<std::pair<std::string, std::string>> set;  ///< key path, value as flow YAML
};

/// A sweep file (docs/sweeps.md), as read.
struct SweepSpec {
  std::string file;  ///< where it was read from
  std::string name;
  std::string description;
  std::vector<std::string> scenarios;  ///< paths, relative to the sweep file's folder
  uint64_t first_seed = 1;             ///< `runs: N` is seeds 1..N; `seeds: [a, b]` a..b
  uint64_t last_seed = 1;
  YAML::Node dispersions;  ///< added to each scenario's (a key both give: the sweep's law)
  /// `grid:` (key path -> list of values: every combination, named p0, p1, ... with the
  /// first key varying slowest) or `points:` (name -> {key path: value}); without
  /// either, the one point "nominal".
  std::vector<SweepPoint> points;
  std::vector<ExpectBound> expect;   ///< added to each scenario's (a metric both bound: the sweep's bound)
  std::vector<std::string> metrics;  ///< metrics.json paths aggregated
  double min_success_rate = -1.0;    ///< acceptance; < 0: every run must pass
  int worst_count = 3;               ///< worst runs listed per group
  std::string worst_by;              ///< metric ranking them (largest is worst); default metrics[0]
  double run_timeout_s = 600.0;      ///< wall-clock limit of one run
};

/// Reads and checks a sweep file. Throws InputError naming the file, line and key.
SweepSpec ReadSweep(const std::string& path);

/// One run: a scenario at a grid point with a seed.
struct SweepRun {
  size_t index = 0;     ///< position in the sweep, from 0
  size_t scenario = 0;  ///< index into SweepPlan::scenario_names
  size_t point = 0;     ///< index into SweepPlan::points
  uint64_t seed = 0;
};

/// What a sweep runs and how its results are judged: everything plan.json holds.
struct SweepPlan {
  std::string name;
  std::vector<std::string> scenario_names;  ///< unique names (the files' stems)
  std::vector<SweepPoint> points;           ///< at least one ("nominal" without a grid)
  /// The scenario file each (scenario, point) flies, relative to the sweep directory,
  /// at [scenario * points.size() + point], and its text.
  std::vector<std::string> case_files;
  std::vector<std::string> case_texts;
  std::vector<SweepRun> runs;  ///< scenario-major, then point, then seed
  std::vector<std::string> metrics;
  double min_success_rate = -1.0;
  int worst_count = 3;
  std::string worst_by;

  /// The run directory of `run`, relative to the sweep directory.
  std::string RunDir(const SweepRun& run) const;
  /// The case file `run` flies.
  const std::string& CaseFile(const SweepRun& run) const;
};

/// Makes the plan of `spec`: reads each scenario, applies each point, the sweep's
/// dispersions and expect bounds, and loads the result (for the first seed) to check it.
/// Throws InputError naming the sweep file, the scenario and the point.
SweepPlan PlanSweep(const SweepSpec& spec);

/// The plan as plan.json's text, and back. ParsePlan throws InputError naming `source`.
std::string PlanJson(const SweepPlan& plan);
SweepPlan ParsePlan(const std::string& text, const std::string& source);

/// Writes plan.json and the case files into `dir` (created), each through a temporary
/// file and a rename, so that shards starting together write the same bytes safely.
/// Throws InputError when `dir` already holds a different sweep's plan.
void WritePlan(const SweepPlan& plan, const std::string& dir);

/// Reads `dir`/plan.json. Throws InputError when it is missing or malformed.
SweepPlan ReadPlan(const std::string& dir);

/// How a sweep's runs are executed.
struct SweepExecution {
  int jobs = 1;              ///< runs at once
  int shard = 0;             ///< this shard ...
  int shards = 1;            ///< ... of this many: runs whose index % shards == shard
  std::string hexsim_path;   ///< the hexsim executable that flies each run
  std::string fsw_path;      ///< passed on as --fsw when not empty
  /// Passed on to every run: the Ground Station link key file (--gs-key) or, when
  /// set, an unsigned link (--insecure-gs); default: each run's key from its seed.
  std::string gs_key_path;
  bool insecure_gs = false;
  double run_timeout_s = 600.0;
  bool progress = true;      ///< progress line on stderr
};

/// Counts of one execution.
struct SweepCounts {
  size_t runs = 0;     ///< runs of this shard
  size_t skipped = 0;  ///< already finished (a record.json), not run again
  size_t failed = 0;   ///< of those run now and those skipped, the ones that failed
};

/// Runs this shard's runs of `plan` in `dir` that have no record yet (a run directory
/// without one is emptied first: a partial run is redone), writes each run's record.json
/// when it ends (a crash, a hang past the timeout or a bad exit code is a failed run with
/// its exit code and log tail; it never stops the sweep), then shards/I-of-N.json.
/// Precondition: WritePlan(plan, dir) was called.
SweepCounts ExecuteSweep(const SweepPlan& plan, const std::string& dir, const SweepExecution& execution);

/// Results of a merge.
struct SweepVerdict {
  bool complete = false;  ///< every run has a record
  bool pass = false;      ///< complete, and the acceptance rule holds for every group
  std::vector<size_t> missing;  ///< runs without a record
  nlohmann::json summary;       ///< summary.json's content (when complete)
};

/// Reads every run's record in `dir` and writes runs.csv and summary.json (only when
/// every run has one). Throws InputError for a missing plan or a malformed record.
SweepVerdict MergeSweep(const std::string& dir);

/// The record of one run, as the executor writes it: exposed for tests.
nlohmann::json MakeRunRecord(const SweepPlan& plan, const SweepRun& run, const std::string& run_dir,
                             const ChildExit& exit, bool timed_out);

}  // namespace hexsim::app

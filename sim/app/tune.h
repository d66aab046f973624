// Tuning studies (`hexsim tune`, docs/tuning.md): hexfsw configuration keys searched
// over ranges by an Optuna study, each trial judged on a small Monte Carlo of real
// closed-loop flights, the best found and the starting configuration then flown side
// by side on fresh seeds.
//
// This file reads and checks the tune file and resolves it against hexfsw's
// configuration (every key must be one of its keys, every range inside the key's
// documented range), then writes study.json, the one file the Python driver
// (tools/tune_study.py) reads: the driver never parses the tune file itself, so that
// every check and every message lives here. It also holds the validation comparison,
// made with the sweeps' statistics (sim/app/statistics.h) on the validation sweep's
// runs.csv.
#pragma once

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

#include "sim/app/metrics.h"

namespace hexsim::app {

/// One tuned hexfsw key.
struct TuneParameter {
  std::string key;            ///< hexfsw config key path, e.g. "control.lqr.q_pos_per_m2"
  /// "scale": the start value (every element of a list) times a factor in [lo, hi];
  /// "range": the value itself in [lo, hi] (every element of a list the same).
  std::string mode = "range";
  double lo = 0.0;
  double hi = 0.0;
  bool log = false;           ///< sampled uniformly in log(value); default true for scale
  bool integer = false;       ///< the key is an integer
  size_t elements = 0;        ///< 0: a scalar key; N: a list of N numbers
  std::vector<double> start;  ///< its value in the starting configuration (one for a scalar)
};

/// The Monte Carlo a configuration is judged on: scenarios x seeds, with dispersions.
struct TuneCampaign {
  std::vector<std::string> scenarios;  ///< absolute paths
  uint64_t first_seed = 1;
  uint64_t last_seed = 1;
  YAML::Node dispersions;              ///< added to each scenario's (sweep rules)
  YAML::Node set;                      ///< scenario keys set for every run (key path -> value)
  std::vector<ExpectBound> expect;     ///< added to each scenario's expect bounds
  double run_timeout_s = 600.0;        ///< wall-clock limit of one run
};

/// A tune file (docs/tuning.md), as read and resolved.
struct TuneSpec {
  std::string file;  ///< where it was read from
  std::string name;
  std::string description;
  std::string config_path;  ///< hexfsw's base configuration (default: fsw/config/default.yaml)
  /// hexfsw keys set in the starting configuration and in every trial (key path ->
  /// value), e.g. a deliberately detuned controller; the tuned keys start from here.
  YAML::Node start;
  std::vector<TuneParameter> parameters;
  TuneCampaign evaluation;  ///< what each trial flies
  TuneCampaign validation;  ///< the fresh Monte Carlo, best against start (seeds disjoint)
  std::string metric = "tracking.position.rms";  ///< the objective's metric (smaller is better)
  std::string statistic = "mean";  ///< over the runs: mean, median, p95 or max
  double failure_penalty = 1.0;    ///< added per failed run (as a fraction of the runs), metric units
  double min_success_rate = -1.0;  ///< constraint: below it the trial is infeasible (< 0: none)
  double max_tilt_rad = -1.0;      ///< constraint: any run tilting further is infeasible (< 0: none)
  double constraint_penalty = 10.0;  ///< added to an infeasible trial's objective, metric units
  std::string sampler = "tpe";     ///< tpe or cmaes
  uint64_t sampler_seed = 1;
  int startup_trials = 8;          ///< random trials before the sampler models (TPE)
  int trials = 32;                 ///< trials of the study (`--trials` overrides)
  /// Keep each trial's flight logs (truth, estimate, control and camera CSVs); by default
  /// a trial keeps its sweep's results, records, metrics and case files only.
  bool keep_trial_logs = false;
};

/// Reads and checks a tune file, resolving each key against hexfsw's base
/// configuration. Throws InputError naming the file, line and key.
TuneSpec ReadTune(const std::string& path);

/// The study as study.json: the resolved spec with absolute paths, every parameter's
/// start value and range, and the metrics each run must report.
nlohmann::json StudyJson(const TuneSpec& spec);

/// The comparison of the validation sweep in `sweep_dir` (its plan.json and every
/// run's record.json; points "start" and "best"): per metric, the start's and the
/// best's n, mean and std over the runs that have it, the paired t test of best - start
/// on the seeds (and scenarios) both have it for, the seeds' common noise cancelling as
/// in the statistical goldens, and Welch's test beside it; per point the success rate
/// with its 95 % Wilson interval; best_lower / best_higher when the paired test at
/// level `alpha` (0 < alpha < 1) puts best - start below / above 0. Throws
/// InputError naming the file when the plan or a record is missing or malformed, a
/// point is missing, or a metric has fewer than two paired values.
nlohmann::json CompareValidation(const std::string& sweep_dir, const std::vector<std::string>& metrics,
                                 double alpha);

}  // namespace hexsim::app

// `hexsim tune TUNE.yaml --out DIR [--trials N] [--jobs N] [--slurm ...]` (sim/app/tune.h,
// docs/tuning.md): checks the tune file, writes DIR/study.json, runs the Optuna study's
// workers (tools/tune_study.py with Debian's python3 and the hexsim Python module), then
// the best trial against the start on the validation Monte Carlo, the statistical
// comparison of the two (sim/app/statistics.h) and the report page.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

namespace hexsim::app {

/// Exit codes of `hexsim tune`.
enum TuneExitCode : int {
  kTuneDone = 0,        ///< the study, the validation and the report are written
  kTuneNoFeasible = 1,  ///< the study ended without a trial that meets the constraints
  kTuneBadInput = 2,    ///< bad tune file, flag or directory
  kTuneFailed = 3,      ///< a worker, the validation or the report failed (logs in DIR)
  kTuneCannotWrite = 4, ///< a file of DIR could not be written (full disk, I/O error)
};

/// Options of `hexsim tune`.
struct TuneOptions {
  std::string tune_path;
  std::string out_dir;
  int trials = 0;            ///< 0: the tune file's `trials`
  int jobs = 1;              ///< local worker processes sharing the study
  int validation_jobs = 0;   ///< runs at once in the validation sweep (0: jobs)
  std::string python = "/usr/bin/python3";
  std::string python_path;   ///< the folder holding the hexsim module (default: this build's)
  double alpha = 0.05;       ///< level of the validation's t tests
  // --slurm
  bool slurm = false;
  std::string partition;
  int max_parallel = 0;      ///< array tasks at once (0: Slurm's choice)
  bool dry_run = false;      ///< only write the sbatch script
  std::string hexsim_path;   ///< this executable
};

/// Adds the `tune` subcommand to `app`.
CLI::App* SetupTune(CLI::App& app, TuneOptions* options);

/// Runs it; returns a TuneExitCode.
int RunTuneCommand(const TuneOptions& options);

/// The sbatch array script of a study's workers: `workers` array tasks (at most
/// `max_parallel` at once when > 0), each running `PYTHON DRIVER worker DIR` in DIR with
/// PYTHONPATH set to `python_path`; task output in DIR/workers/slurm_INDEX.out. Throws
/// InputError when `out_dir`, `partition` or `python_path` holds a character an
/// #SBATCH line or the export cannot carry (", \, %, ', a newline).
std::string TuneSlurmScript(const std::string& study_name, const std::string& python, const std::string& driver,
                            const std::string& python_path, const std::string& out_dir, int workers,
                            int max_parallel, const std::string& partition);

}  // namespace hexsim::app

// `hexsim sweep SWEEP.yaml --out DIR [--jobs N] [--shard I/N | auto/N] [--slurm ...]` and
// `hexsim sweep merge DIR` (sim/app/sweep.h, docs/sweeps.md).
#pragma once

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace hexsim::app {

/// Exit codes of `hexsim sweep`.
enum SweepExitCode : int {
  kSweepPassed = 0,      ///< every run has a result and the acceptance rule holds
  kSweepRejected = 1,    ///< every run has a result, the acceptance rule fails
  kSweepBadInput = 2,    ///< bad sweep file, scenario, flag or directory
  kSweepIncomplete = 3,  ///< runs without a result (a shard or an array task did not finish)
  kSweepCannotWrite = 4, ///< a file of the out directory could not be written (full disk, I/O error)
};

/// Options of `hexsim sweep`.
struct SweepOptions {
  std::string sweep_path;
  std::string out_dir;
  int jobs = 1;
  std::string shard;          ///< "I/N" or "auto/N" ("": all runs, then merge)
  std::string fsw_path;       ///< passed on to each run as --fsw
  std::string gs_key_path;    ///< passed on to each run as --gs-key
  bool insecure_gs = false;   ///< passed on to each run as --insecure-gs
  bool html = true;           ///< write summary.html (tools/sweep_report.py)
  std::string python = "/usr/bin/python3";
  // --slurm
  bool slurm = false;
  std::string partition;
  int max_parallel = 0;       ///< array tasks at once (0: Slurm's choice)
  int tasks = 0;              ///< array tasks = shards (0: one per 16 runs, at most 1000)
  bool dry_run = false;       ///< only write the sbatch script
  // merge
  bool merge = false;
  std::string merge_dir;
  std::string hexsim_path;    ///< this executable
};

/// Adds the `sweep` subcommand (with its `merge` subcommand) to `app`.
CLI::App* SetupSweep(CLI::App& app, SweepOptions* options);

/// Runs it; returns a SweepExitCode.
int RunSweepCommand(const SweepOptions& options);

/// Parses "I/N" (0 <= I < N) or "auto/N", where I comes from SLURM_ARRAY_TASK_ID, else
/// JOB_COMPLETION_INDEX (Kubernetes Indexed Jobs). Throws InputError naming the text or
/// the missing variable.
void ParseShard(const std::string& text, int* shard, int* shards);

/// The sbatch array script of a sweep: `tasks` array tasks (at most `max_parallel` at
/// once when > 0), each running `hexsim sweep SWEEP --out DIR --shard auto/TASKS` in DIR
/// (`--chdir`: the submitting folder may not exist on the nodes), with absolute paths;
/// task output in DIR/slurm/task_INDEX.out; `run_flags` follow on each task's command
/// line, the flags (words that begin with --) as they are and their values (absolute
/// paths) quoted. Throws InputError when `out_dir` or `partition` holds a
/// character an #SBATCH line cannot carry (", \, %, a newline).
std::string SlurmScript(const std::string& sweep_name, const std::string& hexsim_path,
                        const std::string& sweep_path, const std::string& out_dir, int tasks,
                        int max_parallel, const std::string& partition,
                        const std::vector<std::string>& run_flags);

}  // namespace hexsim::app

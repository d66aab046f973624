// What `hexsim sweep --slurm` and `hexsim tune --slurm` share to write and submit a
// Slurm array job: bash quoting, the #SBATCH header of one single-CPU task per array
// index, and finding sbatch on PATH.
#pragma once

#include <string>

namespace hexsim::app {

/// `text` single-quoted for bash (a ' inside becomes '\'').
std::string ShellQuote(const std::string& text);

/// The executable `name` in the first folder of PATH that holds one, or "" when none does.
std::string FindOnPath(const std::string& name);

/// Throws InputError when `text` holds a character that an #SBATCH line cannot carry in
/// double quotes (sbatch splits such lines at spaces): a quote, a backslash, a newline, or
/// % (the start of Slurm's file name patterns). `what` names the value in the message.
void RequireSbatchValue(const std::string& what, const std::string& text);

/// An array job of `tasks` single-CPU tasks.
struct SbatchArray {
  std::string comment;         ///< the script's comment lines (each gets "# ")
  std::string job_name;        ///< --job-name
  int tasks = 1;               ///< array indices 0 to tasks - 1
  int max_parallel = 0;        ///< at most this many at once (0: no limit)
  std::string dir;             ///< --chdir, and where the output goes
  std::string dir_what;        ///< what `dir` is, for the message of a bad one
  std::string output_pattern;  ///< --output below `dir` (Slurm's %a: the index)
  std::string partition;       ///< --partition, none when empty
};

/// The head of the array job script of `job`: `#!/bin/bash`, its comment, its #SBATCH
/// lines, then `set -euo pipefail`. Throws InputError (RequireSbatchValue) for a `dir`
/// or `partition` an #SBATCH line cannot carry.
std::string SbatchArrayHead(const SbatchArray& job);

}  // namespace hexsim::app

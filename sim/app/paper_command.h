// `hexsim paper --out docs/paper_results.md [--seeds N] [--jobs N] [--run NAME ...]`:
// flies the paper scenarios (scenarios/paper/*.yaml) with several seeds each, up to
// --jobs runs at once, then the replay specs (*.replay.yaml) on those flights' records,
// and writes the page that sets the report's tables and findings
// (scenarios/paper/report.values.yaml) beside ours (sim/app/paper.h).
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace hexsim::app {

/// Exit codes of `hexsim paper`.
enum PaperExitCode : int {
  kPaperComplete = 0,   ///< the page is written and every run has metrics
  kPaperGaps = 1,       ///< the page is written, but some run has no metrics (a gap on it)
  kPaperBadInput = 2,   ///< bad flag, data file, scenario or replay spec
  kPaperCannotWrite = 4,  ///< the page or paper_results.json could not be written (full disk, I/O error)
};

/// Options of `hexsim paper`.
struct PaperOptions {
  std::string out_path;        ///< the page (Markdown)
  std::string paper_dir;       ///< the paper scenarios, replay specs and report values
  std::string runs_dir = "runs/paper";  ///< where the runs go: RUNS/NAME/seed_K
  int seeds = 4;               ///< seeds per run
  uint64_t first_seed = 1;
  int jobs = 2;                ///< runs at once
  /// Only these runs (scenario or replay spec names) and the flights their replays
  /// read; empty: every run of paper_dir.
  std::vector<std::string> only;
  std::string hexsim_path;     ///< this executable
  std::string fsw_path;        ///< passed on to each flight as --fsw when not empty
  std::string command;         ///< the command line, written on the page
};

/// Adds the `paper` subcommand to `app`; it fills `options` when parsed.
CLI::App* SetupPaper(CLI::App& app, PaperOptions* options);

/// Runs it; returns a PaperExitCode. Besides the page it writes RUNS/paper_results.json:
/// {"tables": [...], "findings": [...]} with every figure of the page.
int RunPaper(const PaperOptions& options);

/// The source tree's scenarios/paper folder.
std::string DefaultPaperDir();

}  // namespace hexsim::app

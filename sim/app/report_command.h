// `hexsim report`: turns a run directory into report.html with PNG plots, or puts
// two runs side by side (--compare). The plotting is tools/flight_report.py
// (matplotlib); this subcommand validates the arguments and runs it.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace hexsim::app {

/// Options of `hexsim report`.
struct ReportOptions {
  std::string run_dir;
  std::vector<std::string> compare;  ///< two run directories, or empty
  std::string out;                   ///< output HTML (default inside the run directory)
  std::string python = "/usr/bin/python3";
  std::string script;                ///< defaults to the source tree's tools/flight_report.py
  /// The report's values (sim/app/paper.h); default: the source tree's
  /// scenarios/paper/report.values.yaml. A run of a paper scenario (its scenario.yaml
  /// names one of the values' runs) gets a "Compared with the report" section.
  std::string paper_values;
  /// The paper run this run is (a replay spec's name, say); default: its scenario's name.
  std::string paper_run;
};

/// Adds the `report` subcommand to `app`; it fills `options` when parsed.
CLI::App* SetupReport(CLI::App& app, ReportOptions* options);
/// Runs the report tool; returns its exit code (2 when it cannot be started, or the
/// report's values or the run's metrics.json are unreadable for a paper run). For a paper
/// run it first writes RUN_DIR/paper_comparison.json (CompareRunWithReport) and passes
/// it to the tool; 4 when that file cannot be written.
int RunReport(const ReportOptions& options);
/// The default report script path.
std::string DefaultReportScript();

}  // namespace hexsim::app

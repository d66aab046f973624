// The report's tables and findings beside ours: the data file that holds the report's
// numbers (scenarios/paper/report.values.yaml), the replay specs that re-run a paper
// flight's record offline (NAME.replay.yaml), the statistics over seeds of each of our
// figures against the report's, and the generated page (docs/paper_results.md,
// `hexsim paper`) and flight-report section (`hexsim report`) that show them.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "bridge/schema/schema.h"
#include "sim/app/statistics.h"

namespace hexsim::app {

/// One row of a report table: one state (or direction), the report's mean and standard
/// deviation of its error.
struct ReportRow {
  std::string state;   ///< our metrics.json state name (n e d phi theta psi u v w)
  std::string label;   ///< the report's name for it ("North", "phi")
  std::string unit;    ///< m, rad or m/s
  double mean = 0.0;   ///< the report's mean error [unit]
  double std = 0.0;    ///< the report's standard deviation [unit], > 0
  std::string source;  ///< the figure it also appears in ("Fig. 22"), may be empty
};

/// One of the report's tables and the run that reproduces it.
struct ReportTable {
  std::string name;     ///< key in the data file ("table1")
  std::string title;
  std::string source;   ///< where in the report ("Section IV, Table I")
  std::string run;      ///< a paper scenario's name, or a replay spec's
  std::string section;  ///< metrics.json section compared: "estimation" or "tracking"
  std::vector<ReportRow> rows;
};

/// What a finding measures on its runs (per seed; each is a number, NaN when a run
/// lacks what it needs).
enum class PaperMeasure {
  /// (std n + std e + std d) of the estimation error of runs[0] over runs[1]'s.
  kPositionStdRatio,
  /// camera fixes fused per second of flight (counts.camera_fused over the seconds in
  /// takeoff, hover, track and land) of runs[0] [Hz].
  kCameraFusedRateHz,
  /// the injected camera position noise of runs[0]: the std of camera.csv's n, e, d
  /// against truth.csv at the Ground Station stamp, averaged over the three [m].
  kCameraNoisePositionStd,
  /// the same for psi [rad].
  kCameraNoisePsiStd,
  /// (RMS u + RMS v) of the estimation error of runs[0] over runs[1]'s.
  kVelocityUvRmsRatio,
  /// estimation std of v over std of u, runs[0].
  kStdRatioVU,
  /// estimation std of w over the larger of u's and v's, runs[0].
  kStdRatioWUV,
};

/// The data file's name of each PaperMeasure ("position_std_ratio", ...).
const schema::Choices<PaperMeasure>& PaperMeasureNames();

/// One claim of the report and how it is checked.
struct ReportFinding {
  std::string name;    ///< key in the data file
  std::string source;  ///< where in the report
  std::string claim;   ///< what the report says, quoted where it can be
  PaperMeasure measure = PaperMeasure::kPositionStdRatio;
  std::vector<std::string> runs;  ///< the runs the measure reads (one or two)
  /// The report's number, NaN when it gives none (an ordering only).
  double value = std::numeric_limits<double>::quiet_NaN();
  std::string unit;    ///< of `value` and of ours ("" for ratios)
  /// The claim holds when our mean lies in [min, max]; a finding with a value and no
  /// bounds holds within a factor of 2 of it.
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};

/// The whole data file.
struct ReportValues {
  std::vector<ReportTable> tables;
  std::vector<ReportFinding> findings;
};

/// The data file next to the paper scenarios.
inline constexpr const char* kReportValuesFile = "report.values.yaml";

/// Reads the report's values from `path`. Throws InputError naming the file, line and
/// key for an unknown key, a wrong type, a row with std <= 0, an unknown section or
/// measure, or a finding with the wrong number of runs.
ReportValues LoadReportValues(const std::string& path);

/// A paper run that is not a flight but an offline re-run of another paper run's
/// record: `hexsim replay RECORD --out DIR ARGS...` for every seed of `of`.
struct ReplaySpec {
  std::string name;         ///< the run's name (the tables and findings refer to it)
  std::string description;
  std::string of;           ///< the paper scenario whose runs are replayed
  std::vector<std::string> args;  ///< hexsim replay's options after RECORD --out DIR
};

/// True for a replay spec's file name (`*.replay.yaml`).
bool IsReplaySpecFile(const std::string& path);

/// Reads a replay spec. Throws InputError naming the file, line and key when a key is
/// unknown or missing (name, of) or has the wrong type.
ReplaySpec LoadReplaySpec(const std::string& path);

/// One seed's run of a paper run (a flight or a replay).
struct PaperRun {
  uint64_t seed = 0;
  std::string dir;          ///< its run directory
  nlohmann::json metrics;   ///< its metrics.json; null when it wrote none
  std::string failure;      ///< why it has no usable metrics, empty when it has
};

/// Every paper run's seeds, by run name, in seed order.
using PaperRuns = std::map<std::string, std::vector<PaperRun>>;

/// Our statistics of one table row over seeds.
struct TableRowResult {
  ReportRow row;
  SampleSummary mean;  ///< the per-seed mean errors
  SampleSummary std;   ///< the per-seed standard deviations
  double std_ratio = std::numeric_limits<double>::quiet_NaN();  ///< our mean std / the report's
  bool within_factor_2 = false;  ///< 0.5 <= std_ratio <= 2
};

/// A table beside ours.
struct TableResult {
  ReportTable table;
  std::vector<TableRowResult> rows;
  size_t seeds = 0;   ///< seeds with metrics behind each of ours
  std::string gap;    ///< why nothing was measured (no run, no seed with metrics), else ""
};

/// Compares `table` with the seeds' metrics of its run (`runs`, the table's run's
/// entry; absent or without metrics gives a result with `gap` set).
TableResult CompareTable(const ReportTable& table, const PaperRuns& runs);

/// A finding checked on our runs.
struct FindingResult {
  ReportFinding finding;
  SampleSummary ours;  ///< the measure over the seeds that have it
  double ratio = std::numeric_limits<double>::quiet_NaN();  ///< ours / the report's value
  bool holds = false;
  std::string gap;     ///< why it was not measured, else ""
};

/// The measure of `finding` on seed index `k` of its runs (the k-th seed of each),
/// NaN when a run lacks that seed or what the measure reads. Throws InputError naming
/// the file when a run's camera.csv or truth.csv is malformed.
double MeasureOnSeed(const ReportFinding& finding, const PaperRuns& runs, size_t k);

/// Measures `finding` over every seed of its runs and decides whether it holds.
FindingResult EvaluateFinding(const ReportFinding& finding, const PaperRuns& runs);

/// What the page says about how it was made.
struct PaperPageInfo {
  std::string command;   ///< the command line that regenerates it
  int seeds = 0;
  uint64_t first_seed = 1;
  /// Per run name: its scenario or replay spec file (relative to the source tree).
  std::map<std::string, std::string> sources;
};

/// The generated page (Markdown): every table beside ours (report | ours mean +- spread
/// over seeds | ratio | verdict), every finding with its verdict, and the gaps.
std::string RenderPaperPage(const std::vector<TableResult>& tables,
                            const std::vector<FindingResult>& findings, const PaperPageInfo& info);

/// The "Compared with the report" data of one run (one seed) named `run_name`: for each
/// table whose run it is, its rows beside the report's, and each finding that reads this
/// run alone; {"run": NAME, "tables": [...], "findings": [...]}, or null when no table or
/// finding refers to the run. `run_dir` is the run's directory (some measures read its
/// CSV files). Throws InputError as MeasureOnSeed.
nlohmann::json CompareRunWithReport(const ReportValues& values, const std::string& run_name,
                                    const std::string& run_dir, const nlohmann::json& metrics);

}  // namespace hexsim::app

// Run metrics: estimation error (estimate minus truth, as the report's Tables I and
// III), tracking error (truth minus reference, Table II), and the scenario's expect
// bounds evaluated on them.
#pragma once

#include <nlohmann/json.hpp>

#include <limits>
#include <string>
#include <vector>

namespace hexsim::app {

/// Mean, standard deviation and RMS of one error signal.
struct ErrorStats {
  double mean = 0.0;
  double std = 0.0;
  double rms = 0.0;
  size_t samples = 0;
};

/// Computes ErrorStats of `errors` (population std). Empty input gives NaN statistics
/// with samples = 0, so that an expect bound on them fails.
ErrorStats ComputeStats(const std::vector<double>& errors);

/// One `expect` bound on a metric, addressed by its dotted path in metrics.json
/// (for example `estimation.n.std` or `counts.camera_fused`).
struct ExpectBound {
  std::string metric;
  double min = -1e300;
  double max = 1e300;
};

/// What the metrics cover.
struct MetricsOptions {
  double start_s = 0.0;  ///< ignore everything before this time (start-up transient)
  double end_s = std::numeric_limits<double>::infinity();  ///< and everything after this one
  /// control.csv modes whose rows count for the tracking error.
  std::vector<std::string> tracking_modes = {"hover", "track"};
  /// Modes in which the estimation error counts (the vehicle is flying): an estimate
  /// row counts when the latest control.csv row at or before it has one of these.
  std::vector<std::string> flight_modes = {"takeoff", "hover", "track", "land", "failsafe"};
};

/// Reads truth.csv, estimate.csv and control.csv of `run_dir` and returns the
/// "estimation" and "tracking" sections of metrics.json. Throws InputError naming the
/// file when a CSV is missing or malformed.
nlohmann::json ComputeErrorMetrics(const std::string& run_dir, const MetricsOptions& options);

/// Evaluates `bounds` on `metrics`; returns one text per failed bound (a metric that
/// does not exist also fails, naming it).
std::vector<std::string> CheckExpectations(const nlohmann::json& metrics,
                                           const std::vector<ExpectBound>& bounds);

/// Looks up a dotted path in `metrics`; returns false if absent or not a number.
bool LookupMetric(const nlohmann::json& metrics, const std::string& path, double* value);

}  // namespace hexsim::app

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
  /// Truth rows farther apart than this leave the time between them without truth: an
  /// estimate or control row there (or before the first truth row) does not count [s].
  /// Infinite for the simulator's truth.csv, which has no gaps; finite for a truth made
  /// from a MoCap record, whose outages leave gaps.
  double truth_max_gap_s = std::numeric_limits<double>::infinity();
};

/// The run-directory file of a --realtime run that places hexfsw's log times on sim
/// time: {"fsw_clock": "monotonic", "fsw_time_at_sim_zero_s": T} (docs/run_outputs.md).
inline constexpr const char* kFswClockFile = "fsw_clock.json";

/// Writes kFswClockFile into `run_dir`: hexfsw stamps its logs with CLOCK_MONOTONIC, and
/// sim time 0 was its instant `fsw_time_at_sim_zero_s`. Throws OutputError
/// (bridge/wire/check.h) naming the file when it cannot be written.
void WriteFswClock(const std::string& run_dir, double fsw_time_at_sim_zero_s);

/// hexfsw's log time at sim time 0 in the run directory `run_dir`: the value in its
/// kFswClockFile, or 0 when it has none (a lockstep run: hexfsw's logs are on sim time).
/// Subtracting it from a time in hexfsw's logs (t_s of estimate.csv, control.csv,
/// camera.csv and events.log, camera.csv's t_img_s) gives sim time. Throws InputError
/// naming the file when it is not such a JSON object.
double FswTimeAtSimZero_s(const std::string& run_dir);

/// Reads truth.csv, estimate.csv and control.csv of `run_dir` and returns the
/// "estimation", "nees", "modes", "touchdown", "tracking" and "attitude" sections of
/// metrics.json. "tracking" holds n, e, d and psi (truth minus reference) and
/// "position", the statistics of the position error's length (its rms is
/// sqrt(n.rms^2 + e.rms^2 + d.rms^2)); "attitude" holds max_tilt_rad, the largest angle
/// between body down and NED down in truth.csv over the metrics window.
/// "modes" holds the seconds spent in each control.csv mode (wait, takeoff, hover, track,
/// land, idle, failsafe, always present). "nees" holds, for the
/// position (n e d) and the body velocity (u v w), the filter's normalised estimation
/// error squared on its own variances (estimate.csv's P_ columns): its mean (3 for a
/// consistent filter) and in_95, the fraction of rows inside chi-square(3)'s two-sided
/// 95 % interval [0.216, 9.35]. "touchdown" (from truth.csv, for a vehicle that started
/// on the floor, rose more than 0.1 m and came back within 5 mm of where it stood):
/// contact_s, the first contact; climb_after_contact_m, the most it rose again above its
/// lowest point since the contact while the motors ran; idle_after_contact_s and height_at_idle_m, when every
/// motor setpoint was below 20 units and how far above the floor the vehicle was then. Throws InputError naming the
/// file when a CSV is missing or malformed. hexfsw's times are put on sim time first
/// (FswTimeAtSimZero_s, which may throw too); `options` are in sim time.
nlohmann::json ComputeErrorMetrics(const std::string& run_dir, const MetricsOptions& options);

/// One expect bound evaluated on a run's metrics.
struct ExpectResult {
  ExpectBound bound;
  double value = std::numeric_limits<double>::quiet_NaN();  ///< NaN when the metric is absent
  bool pass = false;    ///< the metric exists, is not NaN and lies in [min, max]
  std::string failure;  ///< "" on a pass, else "METRIC: no such metric" or "METRIC = V outside [MIN, MAX]"
};

/// Evaluates `bounds` on `metrics`, one result per bound in their order (a metric that
/// does not exist, or is not a number or boolean, fails, naming it).
std::vector<ExpectResult> EvaluateExpectations(const nlohmann::json& metrics,
                                               const std::vector<ExpectBound>& bounds);

/// Evaluates `bounds` on `*metrics` and adds the verdict to it: "expect" (per bound its
/// metric, min, max, value and pass), "failed" (the failure texts) and "pass" (true when
/// none failed). Precondition: `metrics` not null.
void AddExpectVerdict(const std::vector<ExpectBound>& bounds, nlohmann::json* metrics);

/// Counts the rows of hexfsw's camera.csv at `camera_csv_path` by status, as
/// {"camera_STATUS": n}: camera_fused, camera_gated, camera_stale and camera_duplicate
/// always (0 when none), any other status seen as well, and camera_gated_streak, the
/// most gated rows between two fused ones. Throws InputError naming the
/// file when it is missing or malformed, or has rows but no text column `status`.
nlohmann::json CountCameraStatuses(const std::string& camera_csv_path);

/// hexfsw's own counters: the key=value pairs of the last line of its events.log at
/// `events_log_path` that holds " stats: ", as {"fsw_KEY": value} for every value that
/// is a number; an empty object when there is no such line or no file.
nlohmann::json ReadFswCounters(const std::string& events_log_path);

/// Looks up a dotted path in `metrics`; returns false if absent or not a number.
bool LookupMetric(const nlohmann::json& metrics, const std::string& path, double* value);

}  // namespace hexsim::app

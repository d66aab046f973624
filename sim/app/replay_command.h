// `hexsim replay RUN_DIR --out DIR`: the unchanged hexfsw run again on a recorded
// flight's inputs (`hexfsw --replay`), with its camera packets made again from the
// flight's MoCap record at another rate, delay, noise or bug setting when asked, and
// metrics.json computed against the flight's truth: the simulator's truth.csv, or on a
// real flight its MoCap record (sim/app/replay.h, docs/replay.md).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "sim/app/replay.h"

namespace hexsim::app {

/// Exit codes of `hexsim replay`.
enum ReplayExitCode : int {
  kReplayOk = 0,         ///< replayed, metrics written (error metrics when the run has a truth)
  kReplayBadInput = 2,   ///< bad flag, run directory, inputs.log, mocap.csv or --set
  kReplayFswFailed = 3,  ///< hexfsw --replay failed
  kReplayCannotWrite = 4,  ///< a file of the out directory could not be written (full disk, I/O error)
};

/// Options of `hexsim replay`. A Ground Station option given (or --resynthesize) makes
/// the camera packets again from the MoCap record; without one the recorded ones are
/// replayed as they came.
struct ReplayOptions {
  std::string run_dir;                      ///< the recorded flight's directory
  std::string out_dir;                      ///< --out
  std::optional<double> camera_rate_hz;     ///< --camera-rate: ground_station.sampling.rate_hz
  std::optional<double> camera_delay_s;     ///< --camera-delay: ground_station.link.downlink.mean_s
  std::optional<double> camera_delay_std_s; ///< --camera-delay-std: ground_station.link.downlink.std_s
  std::optional<double> processing_delay_s; ///< --processing-delay: ground_station.link.processing_delay_s
  std::optional<double> camera_noise_m;     ///< --camera-noise: ground_station.noise.position_std_m
  std::optional<double> heading_noise_rad;  ///< --heading-noise: ground_station.noise.heading_std_rad
  std::optional<int> keep_one_in_n;         ///< --keep-one-in: ground_station.faults.keep_one_in_n
  std::optional<bool> noise_std_as_variance;  ///< --noise-std-as-variance: ground_station.faults.noise_std_as_variance
  std::optional<uint64_t> seed;             ///< --seed: the stage's random draws (default: the run's)
  bool resynthesize = false;                ///< --resynthesize: make the packets again, knobs as recorded
  /// --set key.path=value: `fsw.*` (hexfsw's configuration), `ground_station.*` (the stage;
  /// implies re-synthesis) and `metrics.*` keys of the run's scenario.
  std::vector<std::string> set;
  std::string mocap_path;                   ///< --mocap: default RUN_DIR/mocap.csv
  std::optional<double> mocap_offset_s;     ///< --mocap-clock-offset: MoCap clock minus hexfsw's [s]
  /// --mocap-velocity-window: the truth made from the MoCap record when the run has no
  /// truth.csv (a real flight).
  MocapTruthParams mocap_truth;
  std::string fsw_path;                     ///< --fsw: default hexfsw next to hexsim
  bool quiet = false;                       ///< --quiet: no summary
};

/// Adds the `replay` subcommand to `app`; it fills `options` when parsed.
CLI::App* SetupReplay(CLI::App& app, ReplayOptions* options);
/// Replays, writes OUT (hexfsw's logs, inputs.log, metrics.json), prints a summary;
/// returns a ReplayExitCode.
int RunReplay(const ReplayOptions& options);

}  // namespace hexsim::app

// `hexsim bench`: flies a closed-loop hover (physics 1 kHz, IMU about 45 Hz, camera
// 10 Hz, hexfsw as a separate process) and prints, as key=value lines: the real-time
// factor of the flight loop (first answered IMU frame to last step; start-up and
// shutdown printed apart), the factor of bare physics replaying the loop's recorded
// motor setpoints from the same initial state and their ratio, a bare pty round trip
// and the lockstep ceiling it sets with the bare physics, the peak resident memory
// and CPU time of hexsim and of hexfsw. Figures are printed, never asserted.
// `hexsim bench --sweep` instead flies the hover as a sweep (sim/app/sweep.h) of
// --sweep-runs seeds with --jobs at once and as a one-run sweep, and prints both in
// simulated seconds per wall second (start-up included) and their ratio.
// `--compare-signing` flies the hover a second time right after the first with the
// Ground Station link the other way (unsigned after signed, or signed after
// --insecure-gs) and prints both real-time factors and their ratio.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

namespace hexsim::app {

/// Options of `hexsim bench`.
struct BenchOptions {
  std::string scenario_path;  ///< default: scenarios/bench/hover.yaml
  double duration_s = 60.0;
  std::string out_dir = "runs/bench";
  bool video = false;         ///< also measure rendering + encoding (640x480, 30 fps)
  bool sweep = false;         ///< instead: a sweep's throughput against one flight alone
  int sweep_runs = 32;
  int jobs = 2;
  bool insecure_gs = false;   ///< fly the Ground Station link unsigned
  bool compare_signing = false;  ///< also fly the other way (signed / unsigned), back to back
};

/// Adds the `bench` subcommand to `app`; it fills `options` when parsed.
CLI::App* SetupBench(CLI::App& app, BenchOptions* options);
/// Runs the benchmark; returns 0, or the run's exit code when the flight failed.
int RunBench(const BenchOptions& options);

}  // namespace hexsim::app

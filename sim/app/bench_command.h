// `hexsim bench`: measures a closed-loop hover (physics 1 kHz, IMU ~49 Hz, camera
// 10 Hz, hexfsw as a separate process) against bare physics stepping of the same
// model for the same simulated time, and prints
// `realtime_factor=X physics_only_factor=Y ratio=X/Y` plus the peak resident memory of
// hexsim and of hexfsw. Figures are printed, never asserted.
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
};

/// Adds the `bench` subcommand to `app`; it fills `options` when parsed.
CLI::App* SetupBench(CLI::App& app, BenchOptions* options);
/// Runs the benchmark; returns 0, or the run's exit code when the flight failed.
int RunBench(const BenchOptions& options);

}  // namespace hexsim::app

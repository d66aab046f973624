// `hexsim run SCENARIO --out DIR`: one closed-loop flight (see runner.h).
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "sim/app/render_command.h"

namespace hexsim::app {

/// Options of `hexsim run`.
struct RunOptions {
  std::string scenario_path;
  std::string out_dir;
  bool realtime = false;
  int64_t seed = -1;                  ///< -1: the scenario's seed
  std::vector<std::string> set;       ///< key.path=value overrides
  std::string fsw_path;               ///< default: hexfsw next to hexsim
  std::string fsw_config_path;        ///< default: fsw/config/default.yaml
  std::string model_path;             ///< default: models/mocap_room.xml
  double timeout_s = 10.0;
  bool video = false;                 ///< render video.mp4 (also when render.enabled)
  VideoFlags video_flags;             ///< override the scenario's render settings
  bool report = false;
  bool mcap = false;                  ///< write RUN_DIR/flight.mcap after the flight
  bool quiet = false;
  std::string gs_key_path;            ///< --gs-key; empty: a key derived from the seed
  bool insecure_gs = false;           ///< --insecure-gs: the link unsigned
  std::string gs_capture_path;        ///< --gs-capture: the link's bytes to hexfsw, as sent
};

/// Adds the `run` subcommand to `app`; it fills `options` when parsed.
CLI::App* SetupRun(CLI::App& app, RunOptions* options);
/// Loads the scenario, flies it, prints a summary; returns the exit code of runner.h.
int RunRun(const RunOptions& options);

}  // namespace hexsim::app

// `hexsim render RUN_DIR`: re-renders a finished run from its logs (truth.csv,
// estimate.csv, control.csv) into a video without re-simulating. `hexsim run --video`
// uses the same path right after its flight.
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "sim/app/scenario.h"

namespace hexsim::app {

/// Video flags shared by `run --video` and `render`; empty/zero keeps the scenario's
/// `render:` settings.
struct VideoFlags {
  double fps = 0.0;
  std::string size;  ///< "WxH"
  std::string view;  ///< chase | top | room:N
};

/// Options of `hexsim render`.
struct RenderOptions {
  std::string run_dir;
  std::string out;     ///< default RUN_DIR/video.mp4
  VideoFlags video;
  std::string model_path;
};

/// Adds the `render` subcommand to `app`; it fills `options` when parsed.
CLI::App* SetupRender(CLI::App& app, RenderOptions* options);
/// Adds --fps, --size and --view to `cmd`, filling `flags`.
void AddVideoFlags(CLI::App* cmd, VideoFlags* flags);
/// Re-renders `run_dir` with `settings` overridden by `flags`; the scenario's faults
/// appear in the overlay. Prints what was written; returns 0, or 2 with a message
/// naming the file or the problem.
int RenderRunDirectory(const std::string& run_dir, const std::string& out_path,
                       RenderSettings settings, const VideoFlags& flags,
                       const std::vector<FaultSpec>& faults, const std::string& model_path);
/// Runs `hexsim render`.
int RunRender(const RenderOptions& options);

}  // namespace hexsim::app

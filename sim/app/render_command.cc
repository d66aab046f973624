#include "sim/app/render_command.h"

#include <cstdio>
#include <iostream>

#include "bridge/wire/check.h"
#include "sim/app/metrics.h"
#include "sim/render/recording.h"
#include "sim/render/render_error.h"

namespace hexsim::app {

void AddVideoFlags(CLI::App* cmd, VideoFlags* flags) {
  cmd->add_option("--fps", flags->fps, "Video frame rate")->check(CLI::Range(1.0, 120.0));
  cmd->add_option("--size", flags->size, "Video size WxH (up to 1280x720)");
  cmd->add_option("--view", flags->view, "Video view: chase, top or room:N (N = 1..8)");
}

CLI::App* SetupRender(CLI::App& app, RenderOptions* options) {
  CLI::App* cmd = app.add_subcommand("render", "Re-render a finished run into a video");
  cmd->add_option("run_dir", options->run_dir, "Run directory")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", options->out, "Video file (default RUN_DIR/video.mp4)");
  cmd->add_option("--model", options->model_path, "Room model (default: models/mocap_room.xml)")
      ->check(CLI::ExistingFile);
  AddVideoFlags(cmd, &options->video);
  return cmd;
}

int RenderRunDirectory(const std::string& run_dir, const std::string& out_path,
                       RenderSettings settings, const VideoFlags& flags,
                       const std::vector<FaultSpec>& faults, const std::string& model_path) {
  if (flags.fps > 0.0) settings.fps = flags.fps;
  if (!flags.view.empty()) settings.view = flags.view;
  if (!flags.size.empty()) {
    int w = 0, h = 0, used = 0;
    char x = 0;
    if (std::sscanf(flags.size.c_str(), "%d%c%d%n", &w, &x, &h, &used) != 3 || x != 'x' ||
        used != static_cast<int>(flags.size.size()) || w < 16 || h < 16) {
      std::cerr << "hexsim: --size '" << flags.size << "' is not WxH (for example 640x480)\n";
      return 2;
    }
    settings.width = w;
    settings.height = h;
  }
  render::RenderRunOptions options;
  options.run_dir = run_dir;
  options.model_path = model_path;
  options.recording.fps = settings.fps;
  options.recording.output_path = out_path.empty() ? run_dir + "/video.mp4" : out_path;
  options.recording.render.width_px = settings.width;
  options.recording.render.height_px = settings.height;
  options.recording.render.overlays = settings.overlays;
  for (const FaultSpec& f : faults) {
    render::FaultInterval interval;
    interval.start_s = f.t_s;
    interval.end_s = f.duration_s > 0.0 ? f.t_s + f.duration_s : 1e300;
    interval.text = f.type == FaultType::kMotorFailure
                        ? "motor " + std::to_string(f.motor) + " failed"
                        : FaultTypeName(f.type);
    options.faults.push_back(interval);
  }
  try {
    options.fsw_time_at_sim_zero_s = FswTimeAtSimZero_s(run_dir);
    options.recording.render.view = render::ParseView(settings.view);
    const render::RecordingResult result = render::RenderRun(options);
    for (const std::string& notice : result.notices) std::cerr << "hexsim: " << notice << "\n";
    std::printf("video: %s (%d frames, %.1f s at %.0f fps)\n", result.output_path.c_str(),
                result.frames, result.duration_s, settings.fps);
    return 0;
  } catch (const render::RenderError& e) {
    std::cerr << "hexsim: cannot render " << run_dir << ": " << e.what() << "\n";
  } catch (const render::VideoError& e) {
    std::cerr << "hexsim: cannot write the video: " << e.what() << "\n";
  } catch (const InputError& e) {
    std::cerr << "hexsim: cannot render " << run_dir << ": " << e.what() << "\n";
  }
  return 2;
}

int RunRender(const RenderOptions& options) {
  // The run's effective scenario supplies the render settings and the faults.
  Scenario scenario;
  try {
    scenario = LoadScenario(options.run_dir + "/scenario.yaml");
  } catch (const InputError& e) {
    std::cerr << "hexsim render: " << e.what() << "\n";
    return 2;
  }
  return RenderRunDirectory(options.run_dir, options.out, scenario.render, options.video,
                            scenario.faults, options.model_path);
}

}  // namespace hexsim::app

#include "sim/app/run_command.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>

#include "sim/app/export_command.h"
#include "sim/app/metrics.h"
#include "sim/app/report_command.h"
#include "sim/app/runner.h"
#include "bridge/wire/check.h"
#include "sim/vehicle_params.h"

namespace hexsim::app {

CLI::App* SetupRun(CLI::App& app, RunOptions* options) {
  CLI::App* cmd = app.add_subcommand("run", "Fly one scenario closed-loop with hexfsw");
  cmd->add_option("scenario", options->scenario_path, "Scenario file (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", options->out_dir, "Run directory to write")->required();
  cmd->add_flag("--realtime", options->realtime, "Pace simulation time to the wall clock");
  cmd->add_option("--seed", options->seed, "Override the scenario's seed")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--set", options->set, "Override a scenario key: key.path=value");
  cmd->add_option("--fsw", options->fsw_path, "hexfsw executable (default: next to hexsim)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--fsw-config", options->fsw_config_path,
                  "Base hexfsw config (default: fsw/config/default.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--model", options->model_path, "Room model (default: models/mocap_room.xml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--timeout", options->timeout_s, "Wall-clock limit on any wait for hexfsw [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_flag("--video", options->video, "Render video.mp4 of the flight");
  AddVideoFlags(cmd, &options->video_flags);
  cmd->add_flag("--report", options->report, "Write report.html after the flight");
  cmd->add_flag("--mcap", options->mcap,
                "Write flight.mcap (Foxglove, PlotJuggler) after the flight");
  cmd->add_flag("--quiet", options->quiet, "No progress line");
  cmd->add_option("--gs-key", options->gs_key_path,
                  "Ground Station link key file (default: one derived from the seed, written to "
                  "OUT/gs.key)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--insecure-gs", options->insecure_gs, "Fly the Ground Station link unsigned");
  cmd->add_option("--gs-capture", options->gs_capture_path,
                  "Also write every Ground Station byte sent to hexfsw to this file");
  return cmd;
}

int RunRun(const RunOptions& options) {
  Scenario scenario;
  std::vector<std::string> set = options.set;
  if (options.seed >= 0) set.push_back("seed=" + std::to_string(options.seed));
  const std::string room_model_path =
      options.model_path.empty() ? sim::DefaultRoomModelPath() : options.model_path;
  const std::string fsw_config_path =
      options.fsw_config_path.empty() ? DefaultFswConfigPath() : options.fsw_config_path;
  try {
    // The scenario's fsw: overrides are checked over the config the run flies with.
    scenario = LoadScenario(options.scenario_path, set, room_model_path, fsw_config_path);
  } catch (const InputError& e) {
    std::cerr << "hexsim run: " << e.what() << "\n";
    return kRunBadInput;
  } catch (const sim::ModelError& e) {
    std::cerr << "hexsim run: " << e.what() << "\n";
    return kRunBadInput;
  }
  RunConfig config;
  config.out_dir = options.out_dir;
  config.fsw_path = options.fsw_path.empty() ? DefaultFswPath() : options.fsw_path;
  config.fsw_config_path = fsw_config_path;
  config.room_model_path = room_model_path;
  config.realtime = options.realtime;
  config.answer_timeout_s = options.timeout_s;
  config.progress = !options.quiet && ::isatty(STDERR_FILENO);
  config.gs_key_path = options.gs_key_path;
  config.insecure_gs = options.insecure_gs;
  config.gs_capture_path = options.gs_capture_path;

  RunOutcome outcome;
  try {
    outcome = RunScenario(scenario, config);
  } catch (const InputError& e) {
    std::cerr << "hexsim run: " << e.what() << "\n";
    return kRunBadInput;
  } catch (const sim::ModelError& e) {
    std::cerr << "hexsim run: " << e.what() << "\n";
    return kRunBadInput;
  } catch (const std::exception& e) {
    std::cerr << "hexsim run: " << e.what() << "\n";
    return kRunBadInput;
  }
  if (!outcome.message.empty()) std::cerr << "hexsim run: " << outcome.message << "\n";
  if (!outcome.metrics.is_null()) {
    const auto& m = outcome.metrics;
    std::printf("%s: %s  sim %.1f s in %.2f s wall (realtime factor %.0fx)\n",
                scenario.name.c_str(), m["pass"].get<bool>() ? "PASS" : "FAIL",
                outcome.sim_time_s, outcome.wall_time_s, m["realtime_factor"].get<double>());
    auto value = [&m](const std::string& path) {
      double v = NAN;
      LookupMetric(m, path, &v);
      return v;
    };
    for (const std::string axis : {"n", "e", "d"}) {
      std::printf("  %s: estimation error mean %+.4f std %.4f | tracking error mean %+.4f std %.4f\n",
                  axis.c_str(), value("estimation." + axis + ".mean"),
                  value("estimation." + axis + ".std"), value("tracking." + axis + ".mean"),
                  value("tracking." + axis + ".std"));
    }
    for (const auto& f : m["failed"]) std::printf("  failed: %s\n", f.get<std::string>().c_str());
    std::printf("  run directory: %s\n", options.out_dir.c_str());
  }
  // The video is rendered from the run's logs, so it shows the estimate's ghost and
  // the reference exactly as flown, and cannot change the flight.
  if ((options.video || scenario.render.enabled) && outcome.sim_time_s > 0.0) {
    const int render_code =
        RenderRunDirectory(options.out_dir, "", scenario.render, options.video_flags,
                           scenario.faults, config.room_model_path);
    if (render_code != 0 && outcome.exit_code == kRunPassed) return render_code;
  }
  // The MCAP file, from the run's logs like the video; a run that ended early may have
  // left a cut-short last line, which is dropped with a notice.
  if (options.mcap && outcome.exit_code != kRunBadInput) {
    McapExportParams params;
    params.room_model_path = config.room_model_path;
    params.allow_truncated = true;
    const int export_code = ExportRunDirectory(options.out_dir, "", params);
    if (export_code != 0 && outcome.exit_code == kRunPassed) return export_code;
  }
  if (options.report && outcome.exit_code != kRunBadInput) {
    ReportOptions report;
    report.run_dir = options.out_dir;
    RunReport(report);
  }
  return outcome.exit_code;
}

}  // namespace hexsim::app

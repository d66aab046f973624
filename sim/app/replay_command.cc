#include "sim/app/replay_command.h"

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>

#include "bridge/wire/check.h"
#include "bridge/wire/line_file.h"
#include "sim/app/child_process.h"
#include "sim/app/fault_schedule.h"
#include "sim/app/metrics.h"
#include "sim/app/replay.h"
#include "sim/app/runner.h"
#include "sim/app/scenario.h"
#include "sim/app/wall_clock.h"

namespace hexsim::app {
namespace {

namespace fs = std::filesystem;

// Longest a replay may take (wall clock) before it counts as hung.
constexpr double kReplayTimeoutS = 3600.0;

std::vector<uint8_t> ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  HEXSIM_REQUIRE(in.good(), "cannot read " + path);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void WriteBytes(const std::string& path, const std::vector<uint8_t>& bytes) {
  wire::WriteWholeFile(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

// The --set overrides split: hexfsw's (the `fsw.` prefix removed) and the scenario's.
void SplitOverrides(const std::vector<std::string>& set, std::vector<std::string>* fsw,
                    std::vector<std::string>* scenario, bool* stage_changed) {
  for (const std::string& item : set) {
    if (item.rfind("fsw.", 0) == 0) {
      fsw->push_back(item.substr(4));
    } else if (item.rfind("ground_station.", 0) == 0) {
      scenario->push_back(item);
      *stage_changed = true;
    } else if (item.rfind("metrics.", 0) == 0) {
      scenario->push_back(item);
    } else {
      throw InputError("--set " + item + ": a replay can change fsw.*, ground_station.* and metrics.* keys only "
                       "(the flight itself is recorded)");
    }
  }
}

// The command-line knobs applied to the stage's parameters.
void ApplyKnobs(const ReplayOptions& o, groundstation::GroundStationParams* p) {
  if (o.camera_rate_hz) p->sampling.rate_hz = *o.camera_rate_hz;
  if (o.camera_delay_s) p->link.downlink.mean_s = *o.camera_delay_s;
  if (o.camera_delay_std_s) p->link.downlink.std_s = *o.camera_delay_std_s;
  if (o.processing_delay_s) p->link.processing_delay_s = *o.processing_delay_s;
  if (o.camera_noise_m) p->noise.position_std_m = *o.camera_noise_m;
  if (o.heading_noise_rad) p->noise.heading_std_rad = *o.heading_noise_rad;
  if (o.keep_one_in_n) p->faults.keep_one_in_n = *o.keep_one_in_n;
  if (o.noise_std_as_variance) p->faults.noise_std_as_variance = *o.noise_std_as_variance;
  if (o.seed) p->seed = *o.seed;
}

bool AnyKnob(const ReplayOptions& o) {
  return o.camera_rate_hz || o.camera_delay_s || o.camera_delay_std_s || o.processing_delay_s ||
         o.camera_noise_m || o.heading_noise_rad || o.keep_one_in_n || o.noise_std_as_variance || o.seed;
}

// The MoCap record's time minus hexfsw's clock [s]: --mocap-clock-offset when given; for a
// simulated run (the record on sim time) minus hexfsw's log time at sim zero; else (a
// real flight, hexgs's clock) the time-sync replies of `recorded` (the run's inputs.log).
double MocapMinusFsw_s(const ReplayOptions& o, const std::string& run, bool simulated,
                       const std::vector<uint8_t>& recorded) {
  if (o.mocap_offset_s) return *o.mocap_offset_s;
  if (simulated) return -FswTimeAtSimZero_s(run);
  double offset_s = 0.0;
  HEXSIM_REQUIRE(EstimateGsClockOffset(recorded, &offset_s),
                 run + "/inputs.log holds no time-sync reply to place the MoCap record on hexfsw's clock: give "
                       "--mocap-clock-offset");
  return offset_s;
}

nlohmann::json StageJson(const groundstation::GroundStationParams& p) {
  return {{"rate_hz", p.sampling.rate_hz},
          {"processing_delay_s", p.link.processing_delay_s},
          {"downlink_mean_s", p.link.downlink.mean_s},
          {"downlink_std_s", p.link.downlink.std_s},
          {"position_std_m", p.noise.position_std_m},
          {"heading_std_rad", p.noise.heading_std_rad},
          {"keep_one_in_n", p.faults.keep_one_in_n},
          {"noise_std_as_variance", p.faults.noise_std_as_variance},
          {"seed", p.seed}};
}

}  // namespace

CLI::App* SetupReplay(CLI::App& app, ReplayOptions* o) {
  CLI::App* cmd = app.add_subcommand(
      "replay", "Run hexfsw again on a recorded flight (inputs.log), optionally with camera packets made "
                "again from its MoCap record; metrics against its truth");
  cmd->add_option("run_dir", o->run_dir, "Run directory of the recorded flight")
      ->required()
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", o->out_dir, "Directory to write (hexfsw's logs, inputs.log, metrics.json)")->required();
  cmd->add_option("--camera-rate", o->camera_rate_hz, "Camera packets made again at this rate [Hz]")
      ->check(CLI::Range(0.1, 200.0));
  cmd->add_option("--camera-delay", o->camera_delay_s, "Mean downlink delay of the packets made again [s]")
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--camera-delay-std", o->camera_delay_std_s, "Its standard deviation [s]")
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--processing-delay", o->processing_delay_s, "Image-processing delay before sending [s]")
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--camera-noise", o->camera_noise_m, "Position noise std of the packets made again [m]")
      ->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--heading-noise", o->heading_noise_rad, "Heading noise std [rad]")->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--keep-one-in", o->keep_one_in_n, "Keep 1 of every N poses (the report's counter bug: 5)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--noise-std-as-variance", o->noise_std_as_variance,
                  "The report's variance bug on (true) or off (false)");
  cmd->add_option("--seed", o->seed, "Seed of the re-made packets' random draws (default: the run's)");
  cmd->add_flag("--resynthesize", o->resynthesize,
                "Make the camera packets again with the run's own Ground Station settings");
  cmd->add_option("--set", o->set,
                  "Override fsw.KEY (hexfsw's configuration), ground_station.KEY or metrics.KEY of the run's "
                  "scenario: key.path=value");
  cmd->add_option("--mocap", o->mocap_path, "MoCap record (default: RUN_DIR/mocap.csv; hexgs --log writes one)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--mocap-clock-offset", o->mocap_offset_s,
                  "MoCap record's clock minus hexfsw's [s] (default: 0 for a simulated run, else estimated "
                  "from the recorded time-sync replies)");
  cmd->add_option("--mocap-velocity-window", o->mocap_truth.velocity_window_s,
                  "A run without truth.csv (a real flight) is scored against its MoCap record; its u, v, w "
                  "are the central difference of the MoCap position over this window [s]")
      ->check(CLI::Range(0.001, 10.0));
  cmd->add_option("--fsw", o->fsw_path, "hexfsw executable (default: next to hexsim)")->check(CLI::ExistingFile);
  cmd->add_flag("--quiet", o->quiet, "No summary");
  return cmd;
}

int RunReplay(const ReplayOptions& o) {
  const double wall_start_s = WallNow_s();
  const std::string run = o.run_dir;
  const std::string out = o.out_dir;
  std::vector<std::string> fsw_set;
  std::vector<std::string> scenario_set;
  bool resynthesize = o.resynthesize || AnyKnob(o);
  Scenario scenario;
  std::string inputs_path;
  SpliceCounts counts;
  groundstation::GroundStationParams stage;
  try {
    HEXSIM_REQUIRE(fs::exists(run + "/inputs.log"), run + ": no inputs.log (a flight recorded by this hexfsw)");
    HEXSIM_REQUIRE(fs::exists(run + "/fsw.yaml"), run + ": no fsw.yaml (hexfsw's effective configuration)");
    std::error_code ec;
    HEXSIM_REQUIRE(!fs::exists(out) || !fs::equivalent(run, out, ec),
                   "--out " + out + " is the recorded run's own directory");
    SplitOverrides(o.set, &fsw_set, &scenario_set, &resynthesize);
    // The run's scenario (a simulated flight), or the defaults (a real one).
    const bool simulated = fs::exists(run + "/scenario.yaml");
    scenario = simulated ? LoadScenario(run + "/scenario.yaml", scenario_set)
                         : LoadScenarioText("name: recorded_flight\nduration_s: 1\n", "recorded flight", scenario_set);
    fs::create_directories(out);
    inputs_path = run + "/inputs.log";
    stage = scenario.ground_station.ground_station;
    if (resynthesize) {
      const std::vector<uint8_t> recorded = ReadBytes(inputs_path);
      CameraResynthesisParams params;
      params.stage = stage;
      ApplyKnobs(o, &params.stage);
      stage = params.stage;
      for (const FaultSpec& f : scenario.faults) {
        if (f.type == FaultType::kGsClockStep) params.clock_steps.emplace_back(f.t_s, f.value_s);
      }
      params.mocap_minus_fsw_s = MocapMinusFsw_s(o, run, simulated, recorded);
      const std::string mocap_path = o.mocap_path.empty() ? run + "/mocap.csv" : o.mocap_path;
      const std::vector<groundstation::CortexSample> mocap = ReadMocapCsv(mocap_path);
      inputs_path = out + "/inputs.spliced.log";
      WriteBytes(inputs_path, SpliceCameraPackets(recorded, mocap, params, &counts));
    }
  } catch (const OutputError& e) {
    std::cerr << "hexsim replay: " << e.what() << "\n";
    return kReplayCannotWrite;
  } catch (const InputError& e) {
    std::cerr << "hexsim replay: " << e.what() << "\n";
    return kReplayBadInput;
  } catch (const std::exception& e) {
    std::cerr << "hexsim replay: " << e.what() << "\n";
    return kReplayBadInput;
  }

  // hexfsw on the (spliced) record, with the flight's effective configuration.
  std::vector<std::string> argv = {o.fsw_path.empty() ? DefaultFswPath() : o.fsw_path, "--replay", inputs_path,
                                   "--config", run + "/fsw.yaml", "--log", out};
  for (const std::string& item : fsw_set) {
    argv.push_back("--set");
    argv.push_back(item);
  }
  ChildExit exit;
  std::string stderr_tail;
  {
    ChildProcess fsw(argv, out + "/hexfsw.stdout", out + "/hexfsw.stderr");
    if (!fsw.Wait(kReplayTimeoutS, &exit)) exit = fsw.Terminate(SIGTERM, 2.0);
    stderr_tail = fsw.StderrTail(15);
  }
  if (resynthesize) fs::remove(inputs_path);
  // hexfsw's exit codes (fsw/flight_software.h): 0 done, 6 done but log rows lost.
  if (!exit.exited || (exit.code != 0 && exit.code != 6)) {
    std::cerr << "hexsim replay: hexfsw --replay ended with " << exit.Describe() << "; its stderr ends:\n"
              << stderr_tail;
    return exit.exited && exit.code == 2 ? kReplayBadInput : kReplayFswFailed;
  }

  // Metrics against the flight's truth: the simulator's, or (a real flight) the MoCap
  // record's, when it has one.
  nlohmann::json m;
  std::string truth_source = "none";
  try {
    const std::string mocap_path = o.mocap_path.empty() ? run + "/mocap.csv" : o.mocap_path;
    fs::remove(fs::path(out) / "truth.csv");
    if (fs::exists(run + "/truth.csv")) {
      for (const char* name : {"truth.csv", kFswClockFile}) {
        const fs::path from = fs::absolute(fs::path(run) / name);
        const fs::path to = fs::path(out) / name;
        fs::remove(to);
        if (fs::exists(from)) fs::create_symlink(from, to);
      }
      m = ComputeErrorMetrics(out, scenario.metrics);
      truth_source = "truth.csv";
    } else if (fs::exists(mocap_path)) {
      // No truth.csv: not a simulated run.
      const double mocap_minus_fsw_s = MocapMinusFsw_s(o, run, /*simulated=*/false, ReadBytes(run + "/inputs.log"));
      WriteMocapTruthCsv(TruthFromMocap(ReadMocapCsv(mocap_path), mocap_minus_fsw_s, o.mocap_truth),
                         out + "/truth.csv");
      MetricsOptions options = scenario.metrics;
      options.truth_max_gap_s = o.mocap_truth.velocity_window_s;
      m = ComputeErrorMetrics(out, options);
      truth_source = "mocap.csv";
    }
    nlohmann::json counts_json = CountCameraStatuses(out + "/camera.csv");
    counts_json.update(ReadFswCounters(out + "/events.log"));
    m["counts"] = counts_json;
  } catch (const OutputError& e) {
    std::cerr << "hexsim replay: " << e.what() << "\n";
    return kReplayCannotWrite;
  } catch (const InputError& e) {
    std::cerr << "hexsim replay: " << e.what() << "\n";
    return kReplayBadInput;
  }
  m["scenario"] = scenario.name;
  m["seed"] = scenario.seed;
  m["replay"] = {{"run_dir", run},
                 {"truth", truth_source},
                 {"camera_resynthesized", resynthesize},
                 {"fsw_set", fsw_set},
                 {"wall_time_s", WallNow_s() - wall_start_s}};
  if (resynthesize) {
    m["replay"]["ground_station"] = StageJson(stage);
    m["replay"]["splice"] = {{"receives", counts.receives},
                             {"poses_dropped", counts.poses_dropped},
                             {"poses_added", counts.poses_added},
                             {"poses_left_over", counts.poses_left_over},
                             {"other_kept", counts.other_kept}};
  }
  try {
    wire::WriteWholeFile(out + "/metrics.json", m.dump(2) + "\n");
  } catch (const OutputError& e) {
    std::cerr << "hexsim replay: " << e.what() << "\n";
    return kReplayCannotWrite;
  }

  if (!o.quiet) {
    char camera[96] = "";
    if (resynthesize) std::snprintf(camera, sizeof(camera), ", camera at %g Hz made again", stage.sampling.rate_hz);
    std::printf("replay of %s%s: %.2f s wall\n", run.c_str(), camera, m["replay"]["wall_time_s"].get<double>());
    for (const std::string axis : {"n", "e", "d", "psi"}) {
      if (!m.contains("estimation")) break;  // no truth
      double mean = NAN, std = NAN;
      LookupMetric(m, "estimation." + axis + ".mean", &mean);
      LookupMetric(m, "estimation." + axis + ".std", &std);
      std::printf("  %s: estimation error mean %+.4f std %.4f\n", axis.c_str(), mean, std);
    }
    std::printf("  camera fused %lld, out directory: %s\n",
                static_cast<long long>(m["counts"].value("camera_fused", 0)), out.c_str());
  }
  return kReplayOk;
}

}  // namespace hexsim::app

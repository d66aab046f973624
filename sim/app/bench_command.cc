#include "sim/app/bench_command.h"

#include <sys/resource.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <vector>

#include "bridge/schema/yaml_schema.h"
#include "bridge/wire/line_file.h"
#include "bridge/wire/pty.h"
#include "bridge/wire/pty_answerer.h"
#include "sim/app/runner.h"
#include "sim/app/sweep.h"
#include "bridge/wire/check.h"
#include "sim/app/wall_clock.h"
#include "sim/render/render_error.h"
#include "sim/render/video_bench.h"

namespace hexsim::app {
namespace fs = std::filesystem;
namespace {

// Bare physics: the same model, from the same initial state, stepped through the motor
// setpoints the closed loop applied at each step, so that it does the same physics work
// (the same flight, the same floor contacts) without the loop around it.
double PhysicsOnlyFactor(const Scenario& scenario, const std::string& model, long steps,
                         const std::vector<SetpointChange>& changes) {
  auto world = sim::World::Load(model, scenario.world);
  PlaceVehicle(scenario, world.get());
  const double start = WallNow_s();
  size_t next = 0;
  for (long step = 0; step < steps; ++step) {
    if (next < changes.size() && changes[next].step == step) world->SetMotorSetpoints(changes[next++].omega_des);
    world->Step();
  }
  return world->time_s() / (WallNow_s() - start);
}

// The cost of the lockstep's serial round trip itself on this machine: a D-sized frame
// written to a pty master, read by another process on the slave, answered with a
// b-sized frame and read back, with nothing computed in between. Returns microseconds
// per round trip, or NaN when the measurement could not be made.
double PtyRoundTripUs(int round_trips) {
  constexpr size_t kDebugBytes = 94, kAnswerBytes = 22;
  try {
    wire::PtyPair pty;
    wire::PtyAnswerer client(pty.slave_path(), kDebugBytes, std::vector<uint8_t>(kAnswerBytes, '#'),
                             round_trips);
    uint8_t frame[kDebugBytes] = {'#'};
    uint8_t buffer[256];
    // The first round trip is not timed.
    double start = WallNow_s();
    bool ok = true;
    for (int i = 0; i < round_trips && ok; ++i) {
      if (i == 1) start = WallNow_s();
      ok = pty.WriteAllMaster(frame, sizeof frame, 2000).status == wire::IoStatus::kOk;
      for (size_t got = 0; ok && got < kAnswerBytes;) {
        ok = pty.WaitMasterReadable(2000);
        if (ok) got += pty.ReadMaster(buffer, sizeof buffer).bytes;
      }
    }
    const double elapsed = WallNow_s() - start;
    if (!ok || !client.Finish()) return NAN;
    return elapsed / (round_trips - 1) * 1e6;
  } catch (const std::exception& e) {
    std::cerr << "hexsim bench: no pty round trip measured: " << e.what() << "\n";
    return NAN;
  }
}

}  // namespace

CLI::App* SetupBench(CLI::App& app, BenchOptions* options) {
  CLI::App* cmd = app.add_subcommand("bench", "Measure closed-loop speed against bare physics");
  cmd->add_option("--scenario", options->scenario_path, "Scenario to fly (default: bench hover)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--duration", options->duration_s, "Simulated seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--out", options->out_dir, "Run directory")->capture_default_str();
  cmd->add_flag("--video", options->video, "Also render and encode a 640x480 30 fps video");
  cmd->add_flag("--sweep", options->sweep, "Measure a sweep's throughput against one flight alone");
  cmd->add_option("--sweep-runs", options->sweep_runs, "Flights of the --sweep measurement")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  cmd->add_option("--jobs,-j", options->jobs, "Flights at once in the --sweep measurement")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  cmd->add_flag("--insecure-gs", options->insecure_gs, "Fly the Ground Station link unsigned");
  cmd->add_flag("--compare-signing", options->compare_signing,
                "Then fly again with the link the other way (signed/unsigned) and compare");
  return cmd;
}

namespace {

// Flies `runs` seeds of `scenario_path` for `duration_s` each as a sweep in `dir` with
// `jobs` at once; returns the wall time (start-up and shutdown of every run included)
// and counts the failed runs into `failed`.
double TimeSweep(const std::string& scenario_path, double duration_s, int runs, int jobs, const std::string& dir,
                 size_t* failed) {
  std::error_code ignored;
  fs::remove_all(dir, ignored);
  fs::create_directories(dir);
  const std::string sweep_path = dir + "/bench.sweep.yaml";
  YAML::Emitter sweep;
  sweep << YAML::BeginMap << YAML::Key << "name" << YAML::Value << "bench_sweep" << YAML::Key << "scenarios"
        << YAML::Value << YAML::BeginSeq << fs::absolute(scenario_path).string() << YAML::EndSeq << YAML::Key
        << "runs" << YAML::Value << runs << YAML::Key << "points" << YAML::Value << YAML::BeginMap << YAML::Key
        << "flight" << YAML::Value << YAML::BeginMap << YAML::Key << "duration_s" << YAML::Value
        << schema::FormatDouble(duration_s) << YAML::EndMap << YAML::EndMap << YAML::EndMap;
  wire::WriteWholeFile(sweep_path, std::string(sweep.c_str()) + "\n");
  const SweepPlan plan = PlanSweep(ReadSweep(sweep_path));
  WritePlan(plan, dir + "/sweep");
  SweepExecution execution;
  execution.jobs = jobs;
  execution.hexsim_path = SelfExecutablePath();
  execution.progress = false;
  const double start_s = WallNow_s();
  const SweepCounts counts = ExecuteSweep(plan, dir + "/sweep", execution);
  const double wall_s = WallNow_s() - start_s;
  *failed = counts.failed;
  return wall_s;
}

int RunSweepBench(const BenchOptions& options, const std::string& path) {
  try {
    size_t failed_single = 0, failed_sweep = 0;
    const double single_wall_s = TimeSweep(path, options.duration_s, 1, 1, options.out_dir + "/single", &failed_single);
    const double sweep_wall_s = TimeSweep(path, options.duration_s, options.sweep_runs, options.jobs,
                                          options.out_dir + "/sweep", &failed_sweep);
    const double single_factor = options.duration_s / single_wall_s;
    const double sweep_factor = options.duration_s * options.sweep_runs / sweep_wall_s;
    std::printf("sweep_runs=%d jobs=%d duration_s=%.1f sweep_wall_s=%.2f single_wall_s=%.3f failed=%zu\n",
                options.sweep_runs, options.jobs, options.duration_s, sweep_wall_s, single_wall_s,
                failed_single + failed_sweep);
    std::printf("sweep_factor=%.1f single_factor=%.1f scaling=%.3f\n", sweep_factor, single_factor,
                sweep_factor / single_factor);
    return failed_single + failed_sweep == 0 ? 0 : kRunExpectFailed;
  } catch (const OutputError& e) {
    std::cerr << "hexsim bench: " << e.what() << "\n";
    return kRunLogWriteFailed;
  } catch (const std::exception& e) {
    std::cerr << "hexsim bench: " << e.what() << "\n";
    return kRunBadInput;
  }
}

}  // namespace

int RunBench(const BenchOptions& options) {
  const std::string path = options.scenario_path.empty()
                               ? std::string(HEXSIM_SOURCE_DIR "/scenarios/bench/hover.yaml")
                               : options.scenario_path;
  if (options.sweep) return RunSweepBench(options, path);
  Scenario scenario;
  try {
    scenario = LoadScenario(path, {"duration_s=" + std::to_string(options.duration_s)});
  } catch (const InputError& e) {
    std::cerr << "hexsim bench: " << e.what() << "\n";
    return kRunBadInput;
  }
  RunConfig config;
  config.out_dir = options.out_dir;
  config.fsw_path = DefaultFswPath();
  config.fsw_config_path = DefaultFswConfigPath();
  config.room_model_path = sim::DefaultRoomModelPath();
  config.insecure_gs = options.insecure_gs;
  // At most one change per step. Allocated and written once before the flight (then
  // emptied, keeping the memory), so that recording costs the timed loop neither a
  // reallocation nor a page fault.
  std::vector<SetpointChange> setpoints(
      static_cast<size_t>(std::ceil(scenario.duration_s / scenario.world.timestep_s)) + 1);
  setpoints.clear();
  config.setpoint_changes = &setpoints;
  const RunOutcome outcome = RunScenario(scenario, config);
  if (outcome.exit_code >= kRunBadInput) {
    std::cerr << "hexsim bench: the flight failed: " << outcome.message << "\n";
    return outcome.exit_code;
  }
  rusage self{}, children{};
  getrusage(RUSAGE_SELF, &self);
  getrusage(RUSAGE_CHILDREN, &children);
  const double closed_loop = outcome.sim_time_s / outcome.flight_wall_s;
  const long steps = std::lround(outcome.sim_time_s / scenario.world.timestep_s);
  const double physics_only = PhysicsOnlyFactor(scenario, config.room_model_path, steps, setpoints);
  const double shutdown_s = outcome.wall_time_s - outcome.startup_wall_s - outcome.flight_wall_s;
  std::printf("sim_time_s=%.1f flight_wall_s=%.3f startup_wall_s=%.3f shutdown_wall_s=%.3f\n",
              outcome.sim_time_s, outcome.flight_wall_s, outcome.startup_wall_s, shutdown_s);
  std::printf("realtime_factor=%.1f physics_only_factor=%.1f ratio=%.3f\n", closed_loop,
              physics_only, closed_loop / physics_only);
  std::printf("realtime_factor_with_startup=%.1f\n", outcome.sim_time_s / outcome.wall_time_s);
  // What the machine allows at best: the bare physics plus one bare pty round trip per
  // answered frame, with no emulation, no estimator, no controller and no logs.
  const double round_trip_us = PtyRoundTripUs(2000);
  const double answers = outcome.metrics["counts"].value("lockstep_answers", 0.0);
  const double floor_wall_s = outcome.sim_time_s / physics_only + answers * round_trip_us * 1e-6;
  std::printf("pty_round_trip_us=%.1f lockstep_answers=%.0f lockstep_ceiling_factor=%.1f "
              "(bare physics + bare pty round trips)\n",
              round_trip_us, answers, outcome.sim_time_s / floor_wall_s);
  std::printf("peak_rss_hexsim_MB=%.1f peak_rss_hexfsw_MB=%.1f\n", self.ru_maxrss / 1024.0,
              outcome.fsw_peak_rss_mb);
  const auto seconds = [](const timeval& tv) { return tv.tv_sec + 1e-6 * tv.tv_usec; };
  std::printf("cpu_hexsim_s=%.3f cpu_hexfsw_s=%.3f (user + system, whole run)\n",
              seconds(self.ru_utime) + seconds(self.ru_stime),
              seconds(children.ru_utime) + seconds(children.ru_stime));
  if (options.compare_signing) {
    // The same flight right after, the link the other way: the factors' ratio is the
    // cost of signing (HMAC-SHA-256 per packet both ways) in the whole loop.
    RunConfig other = config;
    other.out_dir = options.out_dir + "/other_signing";
    other.insecure_gs = !config.insecure_gs;
    other.setpoint_changes = nullptr;
    const RunOutcome second = RunScenario(scenario, other);
    if (second.exit_code >= kRunBadInput) {
      std::cerr << "hexsim bench: the second flight failed: " << second.message << "\n";
      return second.exit_code;
    }
    const double other_factor = second.sim_time_s / second.flight_wall_s;
    const double signed_factor = config.insecure_gs ? other_factor : closed_loop;
    const double unsigned_factor = config.insecure_gs ? closed_loop : other_factor;
    std::printf("realtime_factor_signed=%.1f realtime_factor_unsigned=%.1f signed_over_unsigned=%.3f "
                "(back to back, %s first)\n",
                signed_factor, unsigned_factor, signed_factor / unsigned_factor,
                config.insecure_gs ? "unsigned" : "signed");
  }
  if (options.video) {
    render::VideoBenchOptions video;
    video.recording.fps = 30.0;
    video.recording.render.width_px = 640;
    video.recording.render.height_px = 480;
    try {
      const render::VideoBenchResult r = render::RunVideoBench(video);
      std::printf("video_frames=%d render_fps=%.1f render_encode_fps=%.1f video_realtime_factor=%.2f "
                  "render_cpu_ms_per_frame=%.2f encoder_cpu_ms_per_frame=%.2f\n",
                  r.frames, r.render_fps, r.render_encode_fps, r.realtime_factor,
                  r.render_cpu_ms_per_frame, r.encoder_cpu_ms_per_frame);
    } catch (const std::exception& e) {
      std::cerr << "hexsim bench: video benchmark failed: " << e.what() << "\n";
      return 1;
    }
  }
  return 0;
}

}  // namespace hexsim::app

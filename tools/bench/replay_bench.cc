// Flight replay speed: flies the benchmark hover (scenarios/bench/hover.yaml) for 10
// minutes of sim time (or --duration S) with the real hexfsw, then times
// `hexfsw --replay` on its inputs.log and `hexsim replay` with the camera made again at
// 10 Hz. Prints the figures (inputs.log size per minute of flight, replay wall time and
// speed-up) and whether the replay's logs equal the flight's; asserts nothing on time.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "sim/app/child_process.h"
#include "sim/app/runner.h"
#include "sim/app/scenario.h"
#include "sim/app/wall_clock.h"

namespace {

namespace fs = std::filesystem;
using namespace hexsim::app;

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Runs `argv` to its end; returns its wall time [s], or a negative value when it failed.
double Timed(const std::vector<std::string>& argv, const std::string& out_prefix) {
  const double start_s = WallNow_s();
  ChildExit exit;
  ChildProcess child(argv, out_prefix + ".stdout", out_prefix + ".stderr");
  if (!child.Wait(3600.0, &exit)) exit = child.Terminate(SIGKILL, 1.0);
  const double wall_s = WallNow_s() - start_s;
  if (!exit.exited || exit.code != 0) {
    std::fprintf(stderr, "replay_bench: %s ended with %s:\n%s", argv[0].c_str(), exit.Describe().c_str(),
                 child.StderrTail(10).c_str());
    return -1.0;
  }
  return wall_s;
}

}  // namespace

int main(int argc, char** argv) {
  double duration_s = 600.0;
  std::string out = (fs::temp_directory_path() / "hexsim_replay_bench").string();
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--duration") {
      duration_s = std::atof(argv[i + 1]);
    } else if (flag == "--out") {
      out = argv[i + 1];
    } else {
      std::fprintf(stderr, "usage: replay_bench [--duration S] [--out DIR]\n");
      return 2;
    }
  }
  if (!(duration_s > 0.0)) {
    std::fprintf(stderr, "replay_bench: --duration must be > 0\n");
    return 2;
  }
  fs::remove_all(out);
  const std::string flight = out + "/flight";
  // The flight.
  const Scenario scenario = LoadScenario(HEXSIM_SOURCE_DIR "/scenarios/bench/hover.yaml",
                                         {"duration_s=" + std::to_string(duration_s)});
  RunConfig config;
  config.out_dir = flight;
  config.fsw_path = DefaultFswPath();
  config.fsw_config_path = DefaultFswConfigPath();
  config.room_model_path = hexsim::sim::DefaultRoomModelPath();
  std::printf("flying %s for %.0f s of sim time ...\n", scenario.name.c_str(), duration_s);
  std::fflush(stdout);
  const RunOutcome outcome = RunScenario(scenario, config);
  if (!outcome.message.empty()) {
    std::fprintf(stderr, "replay_bench: the flight failed: %s\n", outcome.message.c_str());
    return 1;
  }
  const double inputs_mb = fs::file_size(flight + "/inputs.log") / 1e6;
  std::printf("flight: %.1f s sim in %.1f s wall; inputs.log %.2f MB = %.3f MB per minute of flight\n",
              outcome.sim_time_s, outcome.wall_time_s, inputs_mb, inputs_mb / (outcome.sim_time_s / 60.0));

  // hexfsw --replay, three times: the best and the worst wall time.
  double best_s = 1e300, worst_s = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double wall_s = Timed({DefaultFswPath(), "--replay", flight + "/inputs.log", "--config",
                                 flight + "/fsw_config.yaml", "--log", out + "/replay"},
                                out + "/replay_" + std::to_string(i));
    if (wall_s < 0.0) return 1;
    best_s = std::min(best_s, wall_s);
    worst_s = std::max(worst_s, wall_s);
  }
  bool identical = true;
  for (const char* name : {"estimate.csv", "control.csv", "camera.csv", "events.log", "inputs.log"}) {
    identical = identical && ReadBytes(flight + "/" + name) == ReadBytes(out + "/replay/" + name);
  }
  std::printf("hexfsw --replay: %.3f s wall (worst of 3: %.3f s), %.0fx faster than the flight's sim time; "
              "logs %s the flight's\n",
              best_s, worst_s, outcome.sim_time_s / best_s, identical ? "byte-identical to" : "DIFFERENT from");

  // hexsim replay with the camera made again at 10 Hz, and its metrics.
  const std::string hexsim = (fs::path(DefaultFswPath()).parent_path() / "hexsim").string();
  const double spliced_s = Timed({hexsim, "replay", flight, "--out", out + "/replay_10hz", "--camera-rate", "10",
                                  "--quiet"},
                                 out + "/replay_10hz");
  if (spliced_s < 0.0) return 1;
  std::printf("hexsim replay --camera-rate 10 (splice, hexfsw --replay, metrics): %.3f s wall\n", spliced_s);
  return identical ? 0 : 1;
}

// `hexsim run --realtime` through the real hexsim and hexfsw executables (sim/app/runner.cc,
// its real-time part): hexfsw keeps CLOCK_MONOTONIC, the run directory records the
// instant of sim time 0, and the metrics of a real-time hover match those of the same
// hover in lockstep. The real-time flight costs its sim time in wall time (8 s), so it
// runs alone (CTest RUN_SERIAL): pacing on a machine busy with other flights would
// disturb the flight itself, not only the metrics.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "sim/app/child_process.h"
#include "sim/app/csv_table.h"
#include "sim/app/metrics.h"
#include "sim/app/wall_clock.h"
#include "test/scratch_dir.h"

namespace hexsim::app {
namespace {
namespace fs = std::filesystem;

const std::string kHexsim = HEXSIM_BIN_DIR "/hexsim";

// scenarios/regression/hover.yaml shortened to 8 s: the takeoff ends at about 5.3 s,
// the metrics cover the hover after it. The expect bounds are the regression hover's,
// the sample and camera counts scaled to the shorter flight (2.5 s of hover at 45 Hz,
// 67 camera fixes in lockstep).
constexpr const char* kHover = R"(name: realtime_hover
duration_s: 8
seed: 3
initial: {position_ned_m: [0.0, 0.0, 0.0], on_floor: true}
rc: {arm_s: 0.5, throttle_unit: 220}
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5}
      - {type: hover, duration_s: 3600.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics: {start_s: 5.5}
expect:
  tracking.n.mean: {min: -0.08, max: 0.08}
  tracking.e.mean: {min: -0.08, max: 0.08}
  tracking.d.mean: {min: -0.05, max: 0.05}
  tracking.n.std: {max: 0.06}
  tracking.e.std: {max: 0.06}
  tracking.d.std: {max: 0.04}
  estimation.n.std: {max: 0.04}
  estimation.e.std: {max: 0.04}
  estimation.d.std: {max: 0.03}
  tracking.n.samples: {min: 100}
  counts.camera_fused: {min: 60}
)";

std::string Scratch() {
  return scratch::Dir("hexsim_runner_realtime_test");
}

// Runs `hexsim run SCENARIO --out DIR EXTRA...` to its end; returns its exit code.
int RunHexsim(const std::string& scenario, const std::string& out_dir,
              const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {kHexsim, "run", scenario, "--out", out_dir, "--quiet"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  ChildProcess hexsim(argv, out_dir + ".stdout", out_dir + ".stderr");
  ChildExit exit;
  if (!hexsim.Wait(60.0, &exit)) return -1;
  return exit.exited ? exit.code : 128 + exit.signal;
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(RunnerRealtimeTest, ARealtimeHoverHasTheMetricsOfTheLockstepHoverWithinNoise) {
  const std::string scenario = Scratch() + "/realtime_hover.yaml";
  std::ofstream(scenario) << kHover;
  const std::string lockstep_dir = Scratch() + "/lockstep";
  const std::string realtime_dir = Scratch() + "/realtime";

  // GIVEN the hover flown in lockstep
  ASSERT_EQ(RunHexsim(scenario, lockstep_dir, {}), 0) << "the lockstep hover failed";
  const nlohmann::json lockstep = ReadJson(lockstep_dir + "/metrics.json");
  EXPECT_FALSE(fs::exists(lockstep_dir + "/" + kFswClockFile));

  // WHEN the same hover is flown with --realtime
  const double before_s = WallNow_s();
  const int code = RunHexsim(scenario, realtime_dir, {"--realtime"});
  const double after_s = WallNow_s();
  ASSERT_TRUE(fs::exists(realtime_dir + "/metrics.json")) << "exit code " << code;
  const nlohmann::json realtime = ReadJson(realtime_dir + "/metrics.json");

  // THEN it passes its expect bounds, as the lockstep flight does
  EXPECT_EQ(code, 0) << realtime["failed"].dump();
  EXPECT_TRUE(realtime["pass"].get<bool>()) << realtime["failed"].dump();

  // ... the run directory holds the CLOCK_MONOTONIC instant of sim time 0 (within the
  // run), and hexfsw's rows mapped by it lie within the flight's sim time
  const double at_zero_s = FswTimeAtSimZero_s(realtime_dir);
  EXPECT_GT(at_zero_s, before_s);
  EXPECT_LT(at_zero_s, after_s);
  const CsvTable estimate = CsvTable::Read(realtime_dir + "/estimate.csv");
  ASSERT_GT(estimate.rows(), 300u);
  EXPECT_GT(estimate.Column("t_s").front() - at_zero_s, 0.0);
  EXPECT_LT(estimate.Column("t_s").back() - at_zero_s, 8.0 + 0.1);

  // ... and the estimation and tracking errors are finite and those of the lockstep
  // flight within noise. Measured on a quiet machine (seed 3, 108 hover samples,
  // 3 real-time runs): estimation std n/e/d 0.0165/0.0278/0.0096 m in lockstep,
  // 0.0176/0.0288/0.0100 m in real time; tracking std 0.0273/0.0207/0.0106 m in
  // lockstep, 0.0281-0.0287/0.0198-0.0202/0.0085-0.0086 m in real time: at most
  // 0.0021 m (20 %) apart, the means at most 0.0034 m (0.0058 m with both cores busy).
  // The flight differs because hexfsw's samples land at jittered sim times and it reads
  // camera packets on arrival; 0.005 m + 30 % on the std and 0.01 m on the mean are
  // about twice that.
  for (const char* section : {"estimation", "tracking"}) {
    for (const char* axis : {"n", "e", "d"}) {
      const nlohmann::json& rt = realtime[section][axis];
      const nlohmann::json& ls = lockstep[section][axis];
      ASSERT_TRUE(rt["std"].is_number() && rt["mean"].is_number())
          << section << "." << axis << " is " << rt.dump();
      EXPECT_TRUE(std::isfinite(rt["std"].get<double>()));
      const double ls_std_m = ls["std"].get<double>();
      EXPECT_NEAR(rt["std"].get<double>(), ls_std_m, 0.005 + 0.3 * ls_std_m)
          << section << "." << axis << ".std";
      EXPECT_NEAR(rt["mean"].get<double>(), ls["mean"].get<double>(), 0.01)
          << section << "." << axis << ".mean";
      EXPECT_NEAR(static_cast<double>(rt["samples"].get<size_t>()),
                  static_cast<double>(ls["samples"].get<size_t>()), 5.0)
          << section << "." << axis << ".samples";
    }
  }

  // WHEN a lockstep run then writes into the real-time run's directory, THEN the
  // earlier run's record is gone and the metrics are the lockstep flight's again
  ASSERT_EQ(RunHexsim(scenario, realtime_dir, {}), 0);
  EXPECT_FALSE(fs::exists(realtime_dir + "/" + kFswClockFile));
  EXPECT_EQ(ReadJson(realtime_dir + "/metrics.json")["estimation"],
            lockstep["estimation"]);
}

}  // namespace
}  // namespace hexsim::app

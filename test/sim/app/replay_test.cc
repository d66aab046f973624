// Flight replay end to end: short simulated flights recorded by the real hexfsw, then
// `hexfsw --replay` (byte-identical logs with the recorded configuration, another
// estimate with another one, bad records refused by offset) and `hexsim replay` (camera
// packets made again at another rate, compared with a closed-loop flight at that rate).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "bridge/wire/inputs_log.h"
#include "sim/app/child_process.h"
#include "sim/app/metrics.h"
#include "sim/app/replay.h"
#include "sim/app/replay_command.h"
#include "sim/app/runner.h"
#include "sim/app/scenario.h"
#include "test/scratch_dir.h"
#include "test/timeout_scale.h"

namespace hexsim::app {
namespace {
namespace fs = std::filesystem;

const std::string kHexsim = HEXSIM_BIN_DIR "/hexsim";
const std::string kHexfsw = HEXSIM_BIN_DIR "/hexfsw";

// Take off and hover with the 10 Hz camera and the report's delays and noise.
constexpr const char* kHover = R"(name: replay_hover
duration_s: 12
seed: 11
initial: {position_ned_m: [0.0, 0.0, 0.0], on_floor: true}
rc: {arm_s: 0.5, throttle_unit: 220}
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5}
      - {type: hover, duration_s: 3600.0}
      - {type: land}
metrics: {start_s: 6}
)";

// The same with faults on the way: a MoCap outage, a serial stall (bytes lost both
// ways) and an IMU hiccup.
constexpr const char* kFaults = R"(name: replay_faults
duration_s: 14
seed: 12
initial: {position_ned_m: [0.0, 0.0, 0.0], on_floor: true}
rc: {arm_s: 0.5, throttle_unit: 220}
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5}
      - {type: hover, duration_s: 3600.0}
      - {type: land}
faults:
  - {type: mocap_outage, t_s: 7.0, duration_s: 1.5}
  - {type: serial_stall, t_s: 10.0, duration_s: 0.3}
  - {type: imu_hiccup, t_s: 11.5, duration_s: 0.1}
metrics: {start_s: 6}
)";

std::string Scratch() {
  return scratch::Dir("hexsim_replay_test");
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// Flies `yaml` (with `set` overrides) into Scratch()/name; returns the run directory.
std::string Fly(const std::string& name, const std::string& yaml, const std::vector<std::string>& set = {},
                bool realtime = false) {
  const Scenario scenario = LoadScenarioText(yaml, name, set);
  RunConfig config;
  config.realtime = realtime;
  config.out_dir = Scratch() + "/" + name;
  config.fsw_path = kHexfsw;
  config.fsw_config_path = DefaultFswConfigPath();
  config.room_model_path = sim::DefaultRoomModelPath();
  config.answer_timeout_s = 10.0 * HEXSIM_TIMEOUT_SCALE;
  const RunOutcome outcome = RunScenario(scenario, config);
  EXPECT_TRUE(outcome.message.empty()) << outcome.message;
  return config.out_dir;
}

// One finished child process: its exit and stderr.
struct Finished {
  ChildExit exit;
  std::string err;
  int code() const { return exit.exited ? exit.code : 128 + exit.signal; }
};

Finished RunProcess(const std::string& tag, const std::vector<std::string>& argv) {
  const std::string out = Scratch() + "/" + tag + ".stdout";
  const std::string err = Scratch() + "/" + tag + ".stderr";
  std::remove(out.c_str());
  std::remove(err.c_str());
  Finished done;
  {
    ChildProcess child(argv, out, err);
    if (!child.Wait(120.0 * HEXSIM_TIMEOUT_SCALE, &done.exit)) done.exit = child.Terminate(SIGKILL, 1.0);
  }
  done.err = ReadBytes(err);
  return done;
}

// hexfsw --replay RUN/inputs.log (or `inputs`) with the run's own config file.
Finished ReplayFsw(const std::string& run, const std::string& out, const std::vector<std::string>& extra = {},
                   const std::string& inputs = "") {
  std::vector<std::string> argv = {kHexfsw, "--replay", inputs.empty() ? run + "/inputs.log" : inputs,
                                   "--config", run + "/fsw_config.yaml", "--log", out};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return RunProcess(fs::path(out).filename().string(), argv);
}

class ReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    hover_ = new std::string(Fly("hover", kHover));
    faults_ = new std::string(Fly("faults", kFaults));
  }
  static void TearDownTestSuite() {
    delete hover_;
    delete faults_;
  }
  static std::string* hover_;
  static std::string* faults_;
};
std::string* ReplayTest::hover_ = nullptr;
std::string* ReplayTest::faults_ = nullptr;

// Every log file of a replay equals the flight's.
void ExpectSameLogs(const std::string& flight, const std::string& replay) {
  for (const char* name : {"estimate.csv", "control.csv", "camera.csv", "events.log", "fsw.yaml", "inputs.log"}) {
    const std::string a = ReadBytes(flight + "/" + name);
    const std::string b = ReadBytes(replay + "/" + name);
    EXPECT_GT(a.size(), 0u) << name;
    EXPECT_TRUE(a == b) << name << " differs: " << a.size() << " bytes in flight, " << b.size() << " in the replay";
  }
}

TEST_F(ReplayTest, SimFlightReplaysByteForByte) {
  // GIVEN a recorded hover WHEN hexfsw replays it with the recorded configuration
  const std::string out = Scratch() + "/hover_replay";
  const Finished replay = ReplayFsw(*hover_, out);
  ASSERT_EQ(replay.code(), 0) << replay.err;
  // THEN every log it writes is the flight's, byte for byte
  ExpectSameLogs(*hover_, out);
  EXPECT_GT(ReadBytes(out + "/estimate.csv").size(), 100000u);
}

TEST_F(ReplayTest, FaultFlightReplaysByteForByte) {
  // GIVEN a flight through a MoCap outage, lost serial bytes and an IMU hiccup
  const nlohmann::json flown = nlohmann::json::parse(ReadBytes(*faults_ + "/metrics.json"));
  ASSERT_GT(flown["counts"]["frames_dropped_by_faults"].get<int>(), 5) << "the faults left no trace";
  // WHEN it is replayed THEN the logs are the flight's, byte for byte
  const std::string out = Scratch() + "/faults_replay";
  const Finished replay = ReplayFsw(*faults_, out);
  ASSERT_EQ(replay.code(), 0) << replay.err;
  ExpectSameLogs(*faults_, out);
}

TEST_F(ReplayTest, VehicleModeFlightReplaysByteForByte) {
  // GIVEN a short flight with the vehicle's settings: CLOCK_MONOTONIC, Ground Station
  // packets read on arrival, the scheduler deciding when bytes move (--realtime)
  const std::string run = Fly("realtime", kHover, {"duration_s=3"}, /*realtime=*/true);
  const std::string inputs = ReadBytes(run + "/inputs.log");
  wire::InputLogReader reader(std::vector<uint8_t>(inputs.begin(), inputs.end()));
  ASSERT_TRUE(reader.ok()) << reader.error();
  EXPECT_EQ(reader.HeaderValue("clock"), "monotonic");
  EXPECT_EQ(reader.HeaderValue("gs_read"), "on_arrival");
  // WHEN it is replayed THEN the logs are the flight's, byte for byte
  const std::string out = Scratch() + "/realtime_replay";
  const Finished replay = ReplayFsw(run, out);
  ASSERT_EQ(replay.code(), 0) << replay.err;
  ExpectSameLogs(run, out);
}

TEST_F(ReplayTest, AnotherConfigGivesAnotherSaneEstimate) {
  // GIVEN the hover WHEN hexsim replay runs it with a camera trusted 25 times less
  const std::string out = Scratch() + "/hover_other_config";
  const Finished replay = RunProcess("other_config", {kHexsim, "replay", *hover_, "--out", out, "--quiet", "--set",
                                                      "fsw.estimator.R_cam_var=[0.01, 0.01, 0.01, 0.007]"});
  ASSERT_EQ(replay.code(), 0) << replay.err;
  // THEN the estimate differs from the flight's, and still follows the truth
  EXPECT_NE(ReadBytes(out + "/estimate.csv"), ReadBytes(*hover_ + "/estimate.csv"));
  EXPECT_NE(ReadBytes(out + "/events.log").find("R_cam_var: [0.01, 0.01, 0.01, 0.007]"), std::string::npos);
  const nlohmann::json m = nlohmann::json::parse(ReadBytes(out + "/metrics.json"));
  const nlohmann::json flown = nlohmann::json::parse(ReadBytes(*hover_ + "/metrics.json"));
  for (const char* axis : {"n", "e", "d"}) {
    const double replayed = m["estimation"][axis]["std"].get<double>();
    EXPECT_LT(replayed, 0.1) << axis;
    EXPECT_GT(replayed, 0.0) << axis;
    EXPECT_NE(replayed, flown["estimation"][axis]["std"].get<double>()) << axis;
  }
  EXPECT_FALSE(m["replay"]["camera_resynthesized"].get<bool>());
  EXPECT_GT(m["counts"]["camera_fused"].get<int>(), 40);
}

TEST_F(ReplayTest, TruncatedRecordReplaysToItsLastWholeRecord) {
  // GIVEN the hover's inputs.log cut 7 bytes into a record, as a killed hexfsw leaves it
  const std::string whole = ReadBytes(*hover_ + "/inputs.log");
  const std::string cut_path = Scratch() + "/truncated.log";
  const size_t keep = whole.size() * 2 / 3;
  WriteBytes(cut_path, whole.substr(0, keep));
  // WHEN it is replayed
  const std::string out = Scratch() + "/truncated_replay";
  const Finished replay = ReplayFsw(*hover_, out, {}, cut_path);
  // THEN it ends cleanly with a warning naming where the record ends, before the frame
  // whose inputs were cut, and every estimate row it wrote is the flight's
  ASSERT_EQ(replay.code(), 0) << replay.err;
  EXPECT_NE(replay.err.find("ends inside a record at byte"), std::string::npos) << replay.err;
  const std::string flown = ReadBytes(*hover_ + "/estimate.csv");
  const std::string replayed = ReadBytes(out + "/estimate.csv");
  ASSERT_GT(replayed.size(), 1000u);
  EXPECT_LT(replayed.size(), flown.size());
  EXPECT_EQ(flown.compare(0, replayed.size(), replayed), 0);
}

TEST_F(ReplayTest, CorruptRecordIsBadInputNamingTheOffset) {
  // GIVEN the hover's inputs.log with one record's type byte overwritten mid-file
  std::string bytes = ReadBytes(*hover_ + "/inputs.log");
  wire::InputLogReader reader(std::vector<uint8_t>(bytes.begin(), bytes.end()));
  ASSERT_TRUE(reader.ok()) << reader.error();
  wire::InputRecord record;
  for (int i = 0; i < 500 && reader.Peek(&record); ++i) reader.Consume();
  ASSERT_TRUE(reader.Peek(&record));
  bytes[record.offset] = static_cast<char>(0x77);
  const std::string path = Scratch() + "/corrupt.log";
  WriteBytes(path, bytes);
  // WHEN it is replayed THEN exit code 2, naming the record's byte offset
  const Finished corrupt = ReplayFsw(*hover_, Scratch() + "/corrupt_replay", {}, path);
  EXPECT_EQ(corrupt.code(), 2) << corrupt.err;
  EXPECT_NE(corrupt.err.find("byte " + std::to_string(record.offset) + ": unknown record type 119"),
            std::string::npos)
      << corrupt.err;
  // AND a file that is no inputs.log at all is refused at byte 0
  const std::string junk = Scratch() + "/junk.log";
  WriteBytes(junk, "t_s,n_m,e_m\n0.0,1.0,2.0\n");
  const Finished not_inputs = ReplayFsw(*hover_, Scratch() + "/junk_replay", {}, junk);
  EXPECT_EQ(not_inputs.code(), 2) << not_inputs.err;
  EXPECT_NE(not_inputs.err.find("byte 0: not an inputs.log"), std::string::npos) << not_inputs.err;
}

TEST_F(ReplayTest, OutputFilesThatCannotBeWrittenAreExitCodeFourNamingThem) {
  // GIVEN out directories where the spliced inputs, and metrics.json, are on a full disk
  for (const std::string file : {"inputs.spliced.log", "metrics.json"}) {
    SCOPED_TRACE(file);
    const std::string out = Scratch() + "/full_" + file;
    fs::create_directories(out);
    fs::create_symlink("/dev/full", out + "/" + file);
    // WHEN the hover is replayed with its camera made again
    const Finished replay =
        RunProcess("full_" + file, {kHexsim, "replay", *hover_, "--out", out, "--quiet", "--camera-rate", "4"});
    // THEN the exit code is 4 and the message names the file and the system's reason
    EXPECT_EQ(replay.code(), kReplayCannotWrite) << replay.err;
    EXPECT_NE(replay.err.find("hexsim replay: cannot write " + out + "/" + file + ": " + std::strerror(ENOSPC)),
              std::string::npos)
        << replay.err;
  }
}

TEST_F(ReplayTest, CameraMadeAgainAtAnotherRateMatchesAFlightAtThatRate) {
  // GIVEN the 10 Hz hover WHEN hexsim replay makes its camera again at 4 Hz
  const std::string out = Scratch() + "/hover_4hz_replay";
  const Finished replay =
      RunProcess("rate", {kHexsim, "replay", *hover_, "--out", out, "--quiet", "--camera-rate", "4"});
  ASSERT_EQ(replay.code(), 0) << replay.err;
  const nlohmann::json m = nlohmann::json::parse(ReadBytes(out + "/metrics.json"));
  ASSERT_TRUE(m["replay"]["camera_resynthesized"].get<bool>());
  EXPECT_GT(m["replay"]["splice"]["poses_dropped"].get<int>(), 80);
  EXPECT_GT(m["replay"]["splice"]["other_kept"].get<int>(), 5);  // time-sync replies
  // AND a closed-loop flight at 4 Hz
  const std::string flight = Fly("hover_4hz", kHover, {"ground_station.sampling.rate_hz=4"});
  const nlohmann::json f = nlohmann::json::parse(ReadBytes(flight + "/metrics.json"));
  // THEN the camera fixes are 4 Hz ones, as many as the flight fused, and the estimate
  // is as good as the flight's, loosely (other draws, a vehicle flown on 10 Hz fixes)
  const double fused = m["counts"]["camera_fused"].get<double>();
  const double flown_fused = f["counts"]["camera_fused"].get<double>();
  EXPECT_NEAR(fused, flown_fused, 0.15 * flown_fused);
  EXPECT_LT(fused, 0.5 * nlohmann::json::parse(ReadBytes(*hover_ + "/metrics.json"))["counts"]["camera_fused"]
                             .get<double>());
  for (const char* axis : {"n", "e", "d"}) {
    const double replayed = m["estimation"][axis]["std"].get<double>();
    const double flown = f["estimation"][axis]["std"].get<double>();
    EXPECT_LT(replayed, 2.0 * flown + 0.005) << axis;
    EXPECT_GT(replayed, 0.5 * flown - 0.005) << axis;
  }
}

TEST_F(ReplayTest, RealFlightDirectoryReplaysOnHexgsClockFromTheTimeSync) {
  // GIVEN what a real flight leaves: hexfsw's inputs.log and fsw.yaml, hexgs's mocap.csv,
  // no scenario and no truth
  const std::string real = Scratch() + "/real_flight";
  fs::create_directories(real);
  for (const char* name : {"inputs.log", "fsw.yaml", "mocap.csv"}) {
    fs::copy_file(*hover_ + "/" + name, real + "/" + name, fs::copy_options::overwrite_existing);
  }
  // WHEN hexsim replay makes its camera again at 5 Hz
  const std::string out = Scratch() + "/real_flight_5hz";
  const Finished replay = RunProcess("real", {kHexsim, "replay", real, "--out", out, "--quiet", "--camera-rate", "5"});
  ASSERT_EQ(replay.code(), 0) << replay.err;
  // THEN the poses are placed on hexfsw's clock by the recorded time sync and fused, and
  // the estimate is scored against the MoCap record
  const nlohmann::json m = nlohmann::json::parse(ReadBytes(out + "/metrics.json"));
  EXPECT_EQ(m["replay"]["truth"], "mocap.csv");
  EXPECT_GT(m["estimation"]["n"]["samples"].get<double>(), 100.0);
  const double fused = m["counts"]["camera_fused"].get<double>();
  const double added = m["replay"]["splice"]["poses_added"].get<double>();
  EXPECT_GT(added, 50.0);
  EXPECT_GT(fused, 0.9 * added);
}

// A directory like a real flight's (hexfsw's inputs.log and fsw.yaml, hexgs's
// mocap.csv, no scenario, no truth) made from the simulated run `run`.
std::string RealFlightDirectory(const std::string& run, const std::string& name) {
  const std::string real = Scratch() + "/" + name;
  fs::create_directories(real);
  for (const char* file : {"inputs.log", "fsw.yaml", "mocap.csv"}) {
    fs::copy_file(run + "/" + file, real + "/" + file, fs::copy_options::overwrite_existing);
  }
  return real;
}

TEST_F(ReplayTest, RealFlightIsScoredAgainstItsMocapRecordAsTheFlightWasAgainstTruth) {
  for (const std::string* run : {hover_, faults_}) {
    SCOPED_TRACE(*run);
    // GIVEN a flight's record without its truth WHEN hexsim replay replays it as recorded
    const std::string real = RealFlightDirectory(*run, fs::path(*run).filename().string() + "_as_real");
    const std::string out = real + "_replay";
    // (a real flight has no scenario: its metrics window is given as the flight's was)
    const Finished replay =
        RunProcess("as_real", {kHexsim, "replay", real, "--out", out, "--quiet", "--set", "metrics.start_s=6"});
    ASSERT_EQ(replay.code(), 0) << replay.err;
    // THEN its estimate is the flight's, scored against the MoCap record (placed on
    // hexfsw's clock by the recorded time sync, velocities differenced from its positions)
    EXPECT_EQ(ReadBytes(out + "/estimate.csv"), ReadBytes(*run + "/estimate.csv"));
    const nlohmann::json m = nlohmann::json::parse(ReadBytes(out + "/metrics.json"));
    const nlohmann::json f = nlohmann::json::parse(ReadBytes(*run + "/metrics.json"));
    EXPECT_EQ(m["replay"]["truth"], "mocap.csv");
    // AND no touchdown verdict: the MoCap record has no motor setpoints
    EXPECT_FALSE(m.contains("touchdown"));
    const double samples = m["estimation"]["n"]["samples"].get<double>();
    const double flown_samples = f["estimation"]["n"]["samples"].get<double>();
    if (run == faults_) {
      // AND a MoCap outage (the fault flight's 1.5 s at t = 7 s, 45 estimate rows a
      // second) leaves its time out of the statistics instead of interpolating across it
      EXPECT_NEAR(flown_samples - samples, 1.5 * 45.0, 10.0);
      continue;
    }
    // AND without an outage the error is the flight's against the simulator's truth: the
    // MoCap stream is that truth, sampled by the Cortex stage (no jitter by default),
    // off by the time sync's error (a few ms: the link's asymmetry), which shows in
    // the fast attitude more than in the position
    EXPECT_NEAR(samples, flown_samples, 3.0);
    const struct {
      const char* section;
      const char* axis;
      double relative;
      double absolute;
    } kBands[] = {{"estimation", "n", 0.02, 2e-4},   {"estimation", "e", 0.02, 2e-4},
                  {"estimation", "d", 0.02, 2e-4},   {"estimation", "phi", 0.1, 2e-4},
                  {"estimation", "theta", 0.1, 2e-4}, {"estimation", "psi", 0.1, 2e-4},
                  {"estimation", "u", 0.1, 2e-3},    {"estimation", "v", 0.1, 2e-3},
                  {"estimation", "w", 0.1, 2e-3},    {"tracking", "n", 0.02, 2e-4},
                  {"tracking", "e", 0.02, 2e-4},     {"tracking", "d", 0.02, 2e-4},
                  {"tracking", "psi", 0.1, 2e-4}};
    for (const auto& b : kBands) {
      const double flown = f[b.section][b.axis]["std"].get<double>();
      EXPECT_NEAR(m[b.section][b.axis]["std"].get<double>(), flown, b.relative * flown + b.absolute)
          << b.section << "." << b.axis;
    }
  }
}

TEST_F(ReplayTest, RealFlightWithoutTimeSyncNeedsTheMocapClockOffsetForItsMetrics) {
  // GIVEN a real flight's directory WHEN the MoCap clock offset is given THEN the
  // record is placed by it: 0.2 s off, the position error grows with the vehicle's speed
  const std::string real = RealFlightDirectory(*hover_, "offset_flight");
  const std::string out = real + "_replay";
  const Finished shifted =
      RunProcess("offset", {kHexsim, "replay", real, "--out", out, "--quiet", "--mocap-clock-offset", "0.2"});
  ASSERT_EQ(shifted.code(), 0) << shifted.err;
  const nlohmann::json m = nlohmann::json::parse(ReadBytes(out + "/metrics.json"));
  const nlohmann::json f = nlohmann::json::parse(ReadBytes(*hover_ + "/metrics.json"));
  // (the takeoff climbs at up to 0.5 m/s: 0.2 s of it is up to 0.1 m of d)
  EXPECT_GT(m["estimation"]["d"]["std"].get<double>(), 1.5 * f["estimation"]["d"]["std"].get<double>());
  // AND a bad window is refused by name
  const Finished bad = RunProcess("window", {kHexsim, "replay", real, "--out", out + "_bad", "--quiet",
                                             "--mocap-velocity-window", "0"});
  EXPECT_EQ(bad.code(), 2);
  EXPECT_NE(bad.err.find("--mocap-velocity-window"), std::string::npos) << bad.err;
}

TEST(MocapTruthTest, VelocitiesAreTheBodyFrameCentralDifferenceAndGapsLeaveNoRows) {
  // GIVEN 2 s of 200 Hz MoCap of a vehicle moving at a constant NED velocity in a fixed
  // attitude, with no samples from 1.0 to 1.5 s
  const Eigen::Vector3d v_ned(1.0, -0.5, 0.2);
  const Eigen::Vector3d euler(0.1, -0.2, 2.5);
  std::vector<groundstation::CortexSample> mocap;
  for (int k = 0; k <= 400; ++k) {
    const double t = 10.0 + 0.005 * k;
    if (t > 11.0 && t < 11.5) continue;
    groundstation::CortexSample s;
    s.t_s = t;
    s.p_ned_m = Eigen::Vector3d(1.0, 2.0, -1.0) + v_ned * (t - 10.0);
    s.euler_rad = euler;
    mocap.push_back(s);
  }
  // WHEN made into truth with a 0.05 s window, the MoCap clock 10 s ahead of hexfsw's
  MocapTruthParams params;
  params.velocity_window_s = 0.05;
  const std::vector<groundstation::CortexSample> rows = TruthFromMocap(mocap, 10.0, params);
  // THEN each row is its sample on hexfsw's clock, with u, v, w = R^T v_ned
  const Eigen::Vector3d v_frd = groundstation::RotationNedFromBody(euler).transpose() * v_ned;
  ASSERT_FALSE(rows.empty());
  for (const groundstation::CortexSample& r : rows) {
    EXPECT_NEAR((r.v_frd_m_s - v_frd).norm(), 0.0, 1e-9) << r.t_s;
    EXPECT_NEAR((r.p_ned_m - (Eigen::Vector3d(1.0, 2.0, -1.0) + v_ned * r.t_s)).norm(), 0.0, 1e-9) << r.t_s;
  }
  EXPECT_NEAR(rows.front().t_s, 0.015, 1e-9);  // the first sample with a quarter window before it
  // AND the samples within a quarter window (0.0125 s) of an end or the gap have none
  size_t in_gap_edges = 0;
  for (const groundstation::CortexSample& r : rows) {
    in_gap_edges += (r.t_s > 0.9875 && r.t_s < 1.5125) || r.t_s < 0.0125 || r.t_s > 1.9875;
  }
  EXPECT_EQ(in_gap_edges, 0u);
  // 401 samples, 99 in the gap, 3 at each end and 3 at each of the gap's edges
  EXPECT_EQ(rows.size(), 401u - 99u - 12u);
  // AND a window that is not positive is refused
  params.velocity_window_s = 0.0;
  EXPECT_THROW(TruthFromMocap(mocap, 0.0, params), InputError);
}

TEST_F(ReplayTest, SpliceAtTheRecordedSettingsKeepsTheRecordButThePoses) {
  // GIVEN the hover's record and MoCap stream
  const std::string bytes = ReadBytes(*hover_ + "/inputs.log");
  const std::vector<uint8_t> inputs(bytes.begin(), bytes.end());
  const Scenario scenario = LoadScenario(*hover_ + "/scenario.yaml");
  CameraResynthesisParams params;
  params.stage = scenario.ground_station.ground_station;
  // WHEN the camera packets are made again at the recorded settings
  SpliceCounts counts;
  const std::vector<uint8_t> spliced =
      SpliceCameraPackets(inputs, ReadMocapCsv(*hover_ + "/mocap.csv"), params, &counts);
  // THEN as many poses come back as went out (within the few the record's end cuts
  // off), and every record but the Ground Station receives is the same
  EXPECT_NEAR(static_cast<double>(counts.poses_added), static_cast<double>(counts.poses_dropped), 5.0);
  wire::InputLogReader a(inputs), b(spliced);
  ASSERT_TRUE(a.ok() && b.ok());
  EXPECT_EQ(a.header(), b.header());
  wire::InputRecord ra, rb;
  size_t records = 0;
  while (a.Peek(&ra)) {
    ASSERT_TRUE(b.Peek(&rb));
    ASSERT_EQ(ra.type, rb.type);
    ASSERT_EQ(ra.t_us, rb.t_us);
    if (ra.type != wire::InputRecordType::kGsReceive) {
      ASSERT_EQ(std::vector<uint8_t>(ra.payload, ra.payload + ra.size),
                std::vector<uint8_t>(rb.payload, rb.payload + rb.size));
    }
    a.Consume();
    b.Consume();
    ++records;
  }
  EXPECT_FALSE(b.Peek(&rb));
  EXPECT_GT(records, 1000u);
}

}  // namespace
}  // namespace hexsim::app

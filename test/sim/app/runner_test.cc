// Closed-loop runs through the real `hexsim run` and `hexfsw` executables:
// determinism of the lockstep run (also with the other core busy), and what a run
// does when hexfsw dies, hangs or loses its link, or when the scenario is bad
// (sim/app/runner.cc, sim/app/run_command.cc).
#include "sim/app/runner.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <nlohmann/json.hpp>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "sim/app/child_process.h"
#include "sim/app/csv_table.h"
#include "sim/model_params.h"
#include "test/scratch_dir.h"
#include "test/timeout_scale.h"

namespace hexsim::app {
namespace {
namespace fs = std::filesystem;

const std::string kHexsim = HEXSIM_BIN_DIR "/hexsim";
const std::string kHexfsw = HEXSIM_BIN_DIR "/hexfsw";

// A short flight with every random stage on: IMU noise, MoCap jitter, camera noise
// and link delays, gusts. Take off, hover, and a line, so the controller works.
constexpr const char* kFlight = R"(name: runner_flight
duration_s: 10
seed: 5
initial: {position_ned_m: [0.0, 0.0, 0.0], on_floor: true}
environment: {wind_ned_m_s: [0.5, 0.0, 0.0], gust_std_m_s: 0.3, gust_tau_s: 1.0}
rc: {arm_s: 0.5, throttle_unit: 220}
mocap: {position_jitter_std_m: 0.0005}
fsw:
  flight:
    trajectory:
      - {type: takeoff, height_m: 1.0, max_climb_speed_m_s: 0.5}
      - {type: smooth_line, end_ned_m: [0.5, 0.5, -1.0], max_speed_m_s: 0.5,
         max_accel_m_s2: 0.5, hover_before_s: 0.5, hover_after_s: 0.5}
      - {type: hover, duration_s: 3600.0}
      - {type: land, descent_speed_m_s: 0.3, touchdown_speed_m_s: 0.1, sink_m: 0.05}
metrics: {start_s: 5}
)";

// A scratch folder for this test binary's scenarios and run directories.
std::string Scratch() {
  return scratch::Dir("hexsim_runner_test");
}

std::string WriteFile(const std::string& name, const std::string& text) {
  const std::string path = Scratch() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

size_t LineCount(const std::string& path) {
  const std::string text = ReadBytes(path);
  return static_cast<size_t>(std::count(text.begin(), text.end(), '\n'));
}

// One finished (or still running) `hexsim` process with its captured output.
struct HexsimRun {
  std::unique_ptr<ChildProcess> process;
  std::string out_path, err_path;
  ChildExit exit;
  bool finished = false;

  // Waits up to `timeout_s` for the process to end; returns false if it did not.
  bool Wait(double timeout_s) {
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s * HEXSIM_TIMEOUT_SCALE);
    while (std::chrono::steady_clock::now() < deadline) {
      if (process->Poll(&exit)) return finished = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }
  int code() const { return exit.exited ? exit.code : 128 + exit.signal; }
  std::string err() const { return ReadBytes(err_path); }
};

// Starts `hexsim ARGS...` with stdout/stderr captured in the scratch folder.
HexsimRun StartHexsim(const std::string& tag, const std::vector<std::string>& args) {
  HexsimRun run;
  run.out_path = Scratch() + "/" + tag + ".hexsim.stdout";
  run.err_path = Scratch() + "/" + tag + ".hexsim.stderr";
  std::remove(run.out_path.c_str());
  std::remove(run.err_path.c_str());
  std::vector<std::string> argv = {kHexsim};
  argv.insert(argv.end(), args.begin(), args.end());
  run.process = std::make_unique<ChildProcess>(argv, run.out_path, run.err_path);
  return run;
}

// Runs `hexsim ARGS...` to its end (at most `timeout_s` of wall time).
HexsimRun RunHexsim(const std::string& tag, const std::vector<std::string>& args,
                    double timeout_s = 60.0) {
  HexsimRun run = StartHexsim(tag, args);
  EXPECT_TRUE(run.Wait(timeout_s)) << "hexsim " << tag << " did not end in " << timeout_s << " s";
  return run;
}

// Parent pid and command name from /proc/PID/stat; false when PID is gone.
bool ReadStat(pid_t pid, pid_t* ppid, std::string* comm, char* state) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(in, text)) return false;
  const size_t open = text.find('('), close = text.rfind(')');
  if (open == std::string::npos || close == std::string::npos) return false;
  *comm = text.substr(open + 1, close - open - 1);
  std::istringstream rest(text.substr(close + 2));
  long parent = 0;
  rest >> *state >> parent;
  *ppid = static_cast<pid_t>(parent);
  return true;
}

std::vector<pid_t> AllPids() {
  std::vector<pid_t> pids;
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (!name.empty() && name.find_first_not_of("0123456789") == std::string::npos) {
      pids.push_back(static_cast<pid_t>(std::stol(name)));
    }
  }
  return pids;
}

// The hexfsw child of `parent`, waiting up to `timeout_s` for it; -1 if none.
pid_t FindFswChild(pid_t parent, double timeout_s) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    for (pid_t pid : AllPids()) {
      pid_t ppid = 0;
      std::string comm;
      char state = '?';
      if (ReadStat(pid, &ppid, &comm, &state) && ppid == parent && comm == "hexfsw") return pid;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return -1;
}

// Processes (other than zombies) whose command line mentions `needle`.
std::vector<pid_t> ProcessesMentioning(const std::string& needle) {
  std::vector<pid_t> found;
  for (pid_t pid : AllPids()) {
    std::string cmdline = ReadBytes("/proc/" + std::to_string(pid) + "/cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find(needle) != std::string::npos) found.push_back(pid);
  }
  return found;
}

// True once `pid` no longer exists (a reaped process), waiting up to `timeout_s`.
bool Gone(pid_t pid, double timeout_s) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  do {
    if (::kill(pid, 0) != 0 && errno == ESRCH) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  } while (std::chrono::steady_clock::now() < deadline);
  return false;
}

// Waits until the run's truth.csv has at least `rows` rows (it is flushed every
// simulated second), up to `timeout_s`.
bool WaitForTruthRows(const std::string& run_dir, size_t rows, double timeout_s) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s * HEXSIM_TIMEOUT_SCALE);
  while (std::chrono::steady_clock::now() < deadline) {
    if (LineCount(run_dir + "/truth.csv") > rows) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// A child process that keeps one core busy until destroyed.
class BusyLoop {
 public:
  BusyLoop() : pid_(::fork()) {
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      volatile uint64_t spin = 0;
      for (;;) spin = spin + 1;
    }
  }
  ~BusyLoop() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  BusyLoop(const BusyLoop&) = delete;
  BusyLoop& operator=(const BusyLoop&) = delete;
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_;
};

// Checks what every failed run must leave behind: the run's logs so far, and no
// process of the run still alive.
void ExpectLogsAndNoOrphans(const std::string& run_dir, pid_t fsw_pid) {
  EXPECT_GT(LineCount(run_dir + "/truth.csv"), 1u) << "truth.csv has no rows";
  EXPECT_GT(fs::file_size(run_dir + "/events.log"), 0u) << "hexfsw's events.log is empty";
  EXPECT_GT(fs::file_size(run_dir + "/sim_events.log"), 0u);
  EXPECT_NE(ReadBytes(run_dir + "/sim_events.log").find(" ERROR hexsim: "), std::string::npos)
      << "the failure is not in sim_events.log";
  if (fsw_pid > 0) {
    EXPECT_TRUE(Gone(fsw_pid, 2.0)) << "hexfsw pid " << fsw_pid << " still exists";
  }
  EXPECT_TRUE(ProcessesMentioning(run_dir).empty()) << "a process of run " << run_dir << " remains";
}

// --- One value of g ----------------------------------------------------------

// The simulated room's gravity (models/mocap_room.xml, read by the World) is the value
// hexfsw's default config assumes, so that the hover PlaceVehicle starts at is hexfsw's,
// and the default of the board's 1 g (the runner sets it from the world).
TEST(RunnerTest, TheFlightSoftwaresAndTheBoardsDefaultGravityIsTheRoomModels) {
  const std::unique_ptr<sim::World> world = sim::World::Load(sim::DefaultRoomModelPath());
  const YAML::Node fsw = YAML::LoadFile(DefaultFswConfigPath());
  EXPECT_EQ(fsw["vehicle"]["g_m_s2"].as<double>(), world->gravity_m_s2());
  EXPECT_EQ(flightctrl::FlightCtrlParams{}.gravity_m_s2, world->gravity_m_s2());
  EXPECT_EQ(world->gravity_m_s2(), 9.81);
}

// --- Determinism -------------------------------------------------------------

// events.log without the lines that name this run's directory, pty or port.
std::string StableEvents(const std::string& text) {
  std::istringstream lines(text);
  std::string out;
  for (std::string line; std::getline(lines, line);) {
    if (line.find("config: loaded") != std::string::npos || line.find("listening on") != std::string::npos ||
        line.find("fc_link: serial ") != std::string::npos) {
      continue;
    }
    out += line + "\n";
  }
  return out;
}

TEST(RunnerTest, SameSeedGivesByteIdenticalTruthAndEstimateFiveTimesWithABusyCore) {
  const std::string scenario = WriteFile("determinism.yaml", kFlight);
  std::vector<std::string> truth, estimate, control, camera, events;
  {
    BusyLoop busy;
    ASSERT_GT(busy.pid(), 0);
    for (int i = 0; i < 5; ++i) {
      const std::string dir = Scratch() + "/det_" + std::to_string(i);
      HexsimRun run = RunHexsim("det" + std::to_string(i),
                                {"run", scenario, "--out", dir, "--quiet"});
      ASSERT_EQ(run.code(), kRunPassed) << run.err();
      truth.push_back(ReadBytes(dir + "/truth.csv"));
      estimate.push_back(ReadBytes(dir + "/estimate.csv"));
      control.push_back(ReadBytes(dir + "/control.csv"));
      camera.push_back(ReadBytes(dir + "/camera.csv"));
      events.push_back(StableEvents(ReadBytes(dir + "/events.log")));
    }
  }
  // 10 s at the 200 Hz Cortex rate; about 45 Hz of IMU frames for most of it.
  EXPECT_GE(std::count(truth[0].begin(), truth[0].end(), '\n'), 2000);
  EXPECT_GE(std::count(estimate[0].begin(), estimate[0].end(), '\n'), 300);
  for (int i = 1; i < 5; ++i) {
    EXPECT_TRUE(truth[i] == truth[0]) << "truth.csv of run " << i << " differs from run 0";
    EXPECT_TRUE(estimate[i] == estimate[0]) << "estimate.csv of run " << i << " differs from run 0";
    EXPECT_TRUE(control[i] == control[0]) << "control.csv of run " << i << " differs from run 0";
    EXPECT_TRUE(camera[i] == camera[0]) << "camera.csv of run " << i << " differs from run 0";
    EXPECT_EQ(events[i], events[0]) << "events.log of run " << i << " differs from run 0";
  }
  EXPECT_NE(events[0].find(" stats: "), std::string::npos);

  // The comparison can fail: another seed gives other noise, hence other files.
  const std::string dir = Scratch() + "/det_seed";
  HexsimRun other = RunHexsim("det_seed", {"run", scenario, "--out", dir, "--quiet", "--seed", "6"});
  ASSERT_EQ(other.code(), kRunPassed) << other.err();
  EXPECT_FALSE(ReadBytes(dir + "/truth.csv") == truth[0]);
  EXPECT_FALSE(ReadBytes(dir + "/estimate.csv") == estimate[0]);
}

// Lockstep keeps a B confirm for the write of the next D: one serial write per
// answered frame, and hexfsw still gets every confirm in time (docs/lockstep.md rule 1).
TEST(RunnerTest, EverySerialWriteInLockstepAsksForAnAnswerAndNoConfirmIsLost) {
  const std::string scenario = WriteFile("writes.yaml", kFlight);
  const std::string dir = Scratch() + "/writes";
  HexsimRun run = RunHexsim("writes", {"run", scenario, "--out", dir, "--quiet"});
  ASSERT_EQ(run.code(), kRunPassed) << run.err();
  const nlohmann::json counts = nlohmann::json::parse(ReadBytes(dir + "/metrics.json"))["counts"];
  const double answers = counts["lockstep_answers"].get<double>();
  const double extern_sent = counts["fsw_b"].get<double>();
  EXPECT_GT(answers, 400.0);
  // The first answer (hexfsw's first frame) follows no write.
  EXPECT_EQ(counts["serial_writes"].get<double>(), answers - 1.0);
  // Each b is confirmed before the next D is answered; the last b's B may still be waiting.
  EXPECT_GE(counts["fsw_B"].get<double>(), extern_sent - 1.0);
  EXPECT_LE(counts["fsw_B"].get<double>(), extern_sent);
  EXPECT_EQ(counts["fsw_B_missing"].get<double>(), 0.0);
  EXPECT_EQ(counts["fsw_B_unexpected"].get<double>(), 0.0);
}

// hexfsw's listener lets a newer connection replace the Ground Station's: hexsim's
// link notices the loss after an answer and reconnects, and camera fixes go on.
TEST(RunnerTest, TheGroundStationReconnectsWhenItsConnectionIsTakenOver) {
  const std::string scenario = WriteFile("takeover.yaml", kFlight);
  const std::string dir = Scratch() + "/takeover";
  HexsimRun run = StartHexsim("takeover", {"run", scenario, "--out", dir, "--quiet",
                                           "--set", "duration_s=200"});
  ASSERT_TRUE(WaitForTruthRows(dir, 2000, 20.0));  // 10 simulated seconds flown
  std::smatch port;
  const std::string stdout_text = ReadBytes(dir + "/hexfsw.stdout");
  ASSERT_TRUE(std::regex_search(stdout_text, port, std::regex(R"(gs listening on tcp://127\.0\.0\.1:([0-9]+))")));
  const int intruder = ::socket(AF_INET, SOCK_STREAM, 0);
  ASSERT_GE(intruder, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(std::stoi(port[1])));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::connect(intruder, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  const size_t rows_at_takeover = LineCount(dir + "/truth.csv");
  ASSERT_TRUE(run.Wait(60.0));
  ::close(intruder);
  ASSERT_EQ(run.code(), kRunPassed) << run.err();
  EXPECT_LT(rows_at_takeover, 200u * 150u) << "the run ended before the takeover";
  // Camera fixes are fused to the end of the flight.
  const CsvTable camera = CsvTable::Read(dir + "/camera.csv");
  const std::vector<double> t = camera.Column("t_s");
  const std::vector<std::string> status = camera.TextColumn("status");
  double last_fused_s = 0.0;
  for (size_t i = 0; i < t.size(); ++i) {
    if (status[i] == "fused") last_fused_s = t[i];
  }
  EXPECT_GT(last_fused_s, 199.0);
}

// --- hexfsw failures ---------------------------------------------------------

TEST(RunnerTest, HexfswKilledMidRunEndsTheRunWithExitCode3AndItsStderrTail) {
  const std::string scenario = WriteFile("kill.yaml", kFlight);
  const std::string dir = Scratch() + "/killed";
  HexsimRun run = StartHexsim("killed", {"run", scenario, "--out", dir, "--quiet",
                                         "--set", "duration_s=600"});
  const pid_t fsw = FindFswChild(run.process->pid(), 10.0);
  ASSERT_GT(fsw, 0) << "no hexfsw child of hexsim found";
  // Two simulated seconds flown (truth.csv is flushed every second), then SIGKILL.
  ASSERT_TRUE(WaitForTruthRows(dir, 400, 20.0));
  ASSERT_EQ(::kill(fsw, SIGKILL), 0);
  ASSERT_TRUE(run.Wait(20.0));

  EXPECT_EQ(run.code(), kRunFswFailed);
  const std::string err = run.err();
  EXPECT_NE(err.find("hexfsw crashed at t="), std::string::npos) << err;
  EXPECT_NE(err.find("killed by signal"), std::string::npos) << err;
  EXPECT_NE(err.find("its stderr ends:"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir + "/metrics.json")) << "an aborted run must not claim metrics";
  ExpectLogsAndNoOrphans(dir, fsw);
}

TEST(RunnerTest, HexfswStoppedMidRunTimesOutWithExitCode3) {
  const std::string scenario = WriteFile("stop.yaml", kFlight);
  const std::string dir = Scratch() + "/stopped";
  HexsimRun run = StartHexsim("stopped", {"run", scenario, "--out", dir, "--quiet", "--timeout",
                                          "2", "--set", "duration_s=600"});
  const pid_t fsw = FindFswChild(run.process->pid(), 10.0);
  ASSERT_GT(fsw, 0) << "no hexfsw child of hexsim found";
  ASSERT_TRUE(WaitForTruthRows(dir, 400, 20.0));
  ASSERT_EQ(::kill(fsw, SIGSTOP), 0);
  const auto stopped_at = std::chrono::steady_clock::now();
  ASSERT_TRUE(run.Wait(30.0));
  const double waited_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - stopped_at).count();

  EXPECT_EQ(run.code(), kRunFswFailed);
  const std::string err = run.err();
  EXPECT_NE(err.find("hexfsw did not answer within 2 s of wall time"), std::string::npos) << err;
  EXPECT_NE(err.find("its stderr ends:"), std::string::npos) << err;
  // The timeout is honoured (with room for a loaded machine); the stopped child is
  // ended, not waited on forever.
  EXPECT_GE(waited_s, 1.9);
  EXPECT_LT(waited_s, 15.0);
  ExpectLogsAndNoOrphans(dir, fsw);
}

TEST(RunnerTest, FswThatNeverStartsTimesOutWithExitCode3) {
  const std::string scenario = WriteFile("mute.yaml", kFlight);
  // A flight-software stand-in that never opens its Ground Station port.
  // It keeps its arguments (and so the run directory) in its command line.
  const std::string fake = WriteFile("mute_fsw.sh", "#!/bin/sh\nwhile :; do sleep 0.05; done\n");
  fs::permissions(fake, fs::perms::owner_all);
  const std::string dir = Scratch() + "/mute";
  const auto start = std::chrono::steady_clock::now();
  HexsimRun run = RunHexsim("mute", {"run", scenario, "--out", dir, "--quiet", "--timeout", "2",
                                     "--fsw", fake});
  const double waited_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_EQ(run.code(), kRunFswFailed);
  EXPECT_NE(run.err().find("did not report its Ground Station port within"), std::string::npos)
      << run.err();
  EXPECT_LT(waited_s, 15.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_TRUE(ProcessesMentioning(fake).empty()) << "the stand-in still runs";
}


TEST(RunnerTest, InterruptEndsBothProcessesWithExitCode130AndFlushedLogs) {
  const std::string scenario = WriteFile("interrupt.yaml", kFlight);
  const std::string dir = Scratch() + "/interrupted";
  HexsimRun run = StartHexsim("interrupted", {"run", scenario, "--out", dir, "--quiet",
                                              "--set", "duration_s=600"});
  const pid_t fsw = FindFswChild(run.process->pid(), 10.0);
  ASSERT_GT(fsw, 0);
  ASSERT_TRUE(WaitForTruthRows(dir, 400, 20.0));
  ASSERT_EQ(::kill(run.process->pid(), SIGINT), 0);
  ASSERT_TRUE(run.Wait(20.0));
  EXPECT_EQ(run.code(), kRunInterrupted);
  EXPECT_NE(run.err().find("interrupted"), std::string::npos) << run.err();
  EXPECT_TRUE(Gone(fsw, 2.0));
  EXPECT_TRUE(ProcessesMentioning(dir).empty());
  EXPECT_GT(LineCount(dir + "/truth.csv"), 400u);
  EXPECT_GT(LineCount(dir + "/estimate.csv"), 50u);
}

// The targets of a running process's open fds (readlink of /proc/PID/fd/N): fd -> target.
std::map<int, std::string> OpenFds(pid_t pid) {
  std::map<int, std::string> fds;
  for (const auto& entry : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd")) {
    std::error_code error;
    const fs::path target = fs::read_symlink(entry.path(), error);
    if (!error) fds[std::stoi(entry.path().filename().string())] = target.string();
  }
  return fds;
}

TEST(RunnerTest, HexfswHoldsNoneOfHexsimsOwnFiles) {
  // GIVEN a run in flight, with a Ground Station link capture
  const std::string scenario = WriteFile("fds.yaml", kFlight);
  const std::string dir = Scratch() + "/fds";
  const std::string capture = Scratch() + "/fds_link.bin";
  HexsimRun run = StartHexsim("fds", {"run", scenario, "--out", dir, "--quiet", "--gs-capture",
                                      capture, "--set", "duration_s=600"});
  const pid_t fsw = FindFswChild(run.process->pid(), 10.0);
  ASSERT_GT(fsw, 0);
  ASSERT_TRUE(WaitForTruthRows(dir, 200, 20.0));
  // WHEN hexfsw's open fds are listed
  const std::map<int, std::string> fds = OpenFds(fsw);
  std::string serial;
  {
    std::string cmdline = ReadBytes("/proc/" + std::to_string(fsw) + "/cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    std::smatch match;
    if (std::regex_search(cmdline, match, std::regex(" --serial ([^ ]+) "))) serial = match[1].str();
  }
  ASSERT_EQ(::kill(run.process->pid(), SIGINT), 0);
  ASSERT_TRUE(run.Wait(20.0));
  // THEN it holds its stdio and its own files, none of hexsim's: not hexsim's logs, not
  // the capture, not the pty's master nor a second fd of its slave
  ASSERT_FALSE(serial.empty());
  int serial_fds = 0;
  for (const auto& [fd, target] : fds) {
    for (const char* name : {"/sim_events.log", "/truth.csv", "/mocap.csv", "/hexfsw.stdout",
                             "/hexfsw.stderr", "/scenario.yaml"}) {
      if (fd <= 2 && (std::string(name) == "/hexfsw.stdout" || std::string(name) == "/hexfsw.stderr")) continue;
      EXPECT_NE(target, dir + name) << "fd " << fd;
    }
    EXPECT_NE(target, capture) << "fd " << fd;
    EXPECT_NE(target, "/dev/ptmx") << "fd " << fd;
    if (target == serial) ++serial_fds;
  }
  EXPECT_EQ(serial_fds, 1) << "hexfsw's own fd of " << serial;
}

// --- hexsim's own files on a full disk ------------------------------------------

// A run into a directory where `file` is a link to /dev/full: every write to it fails
// with ENOSPC.
HexsimRun RunWithFullFile(const std::string& file, const std::string& dir) {
  const std::string scenario = WriteFile("full.yaml", kFlight);
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::create_symlink("/dev/full", dir + "/" + file);
  return RunHexsim("full_" + file, {"run", scenario, "--out", dir, "--quiet", "--set", "duration_s=3"});
}

TEST(RunnerTest, AFailedWriteOfHexsimsOwnLogsFailsTheRunNamingTheFile) {
  for (const std::string file : {"truth.csv", "mocap.csv", "sim_events.log", "scenario.yaml",
                                 "fsw_config.yaml", "metrics.json"}) {
    SCOPED_TRACE(file);
    // GIVEN a run directory whose `file` cannot be written
    const std::string dir = Scratch() + "/full_" + file;
    // WHEN a run flies into it
    const HexsimRun run = RunWithFullFile(file, dir);
    // THEN the run fails with exit code 4, naming the file and the system error
    EXPECT_EQ(run.code(), kRunLogWriteFailed) << run.err();
    EXPECT_NE(run.err().find("cannot write " + dir + "/" + file + ": " + std::strerror(ENOSPC)),
              std::string::npos)
        << run.err();
    // AND hexfsw is gone, and what was written elsewhere is kept
    EXPECT_TRUE(ProcessesMentioning(dir).empty()) << "a process of run " << dir << " remains";
    if (file == "truth.csv" || file == "mocap.csv" || file == "metrics.json") {
      EXPECT_GT(LineCount(dir + "/estimate.csv"), 1u);
      EXPECT_NE(ReadBytes(dir + "/sim_events.log").find(" ERROR hexsim: cannot write " + dir + "/" + file),
                std::string::npos)
          << ReadBytes(dir + "/sim_events.log");
    }
    if (file != "truth.csv" && file != "scenario.yaml" && file != "fsw_config.yaml") {
      EXPECT_GT(LineCount(dir + "/truth.csv"), 100u);
    }
  }
}

TEST(RunnerTest, AnEventLogThatCannotBeCreatedFailsTheRunBeforeHexfswStarts) {
  // GIVEN a run directory where sim_events.log is a folder
  const std::string dir = Scratch() + "/events_folder";
  fs::remove_all(dir);
  fs::create_directories(dir + "/sim_events.log");
  // WHEN a run flies into it
  const HexsimRun run =
      RunHexsim("events_folder", {"run", WriteFile("events_folder.yaml", kFlight), "--out", dir, "--quiet"});
  // THEN it is exit code 4 naming the file and the system error, and nothing flew
  EXPECT_EQ(run.code(), kRunLogWriteFailed) << run.err();
  EXPECT_NE(run.err().find("cannot write " + dir + "/sim_events.log: " + std::strerror(EISDIR)), std::string::npos)
      << run.err();
  EXPECT_FALSE(fs::exists(dir + "/estimate.csv"));
}

// --- Bad input ---------------------------------------------------------------

TEST(RunnerTest, UnknownScenarioKeyIsExitCode2NamingFileLineAndKey) {
  std::string text = kFlight;
  text.replace(text.find("environment:"), 12, "enviroment:");
  const std::string scenario = WriteFile("unknown_key.yaml", text);
  const std::string dir = Scratch() + "/unknown_key";
  HexsimRun run = RunHexsim("unknown_key", {"run", scenario, "--out", dir, "--quiet"});
  EXPECT_EQ(run.code(), kRunBadInput);
  const std::string err = run.err();
  EXPECT_NE(err.find(scenario + ":5:"), std::string::npos) << err;
  EXPECT_NE(err.find("enviroment"), std::string::npos) << err;
  EXPECT_NE(err.find("unknown key"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir + "/truth.csv")) << "no flight may start on bad input";
}

TEST(RunnerTest, ScenarioTypeErrorIsExitCode2NamingFileLineAndKey) {
  std::string text = kFlight;
  text.replace(text.find("duration_s: 10"), 14, "duration_s: ten");
  const std::string scenario = WriteFile("type_error.yaml", text);
  const std::string dir = Scratch() + "/type_error";
  HexsimRun run = RunHexsim("type_error", {"run", scenario, "--out", dir, "--quiet"});
  EXPECT_EQ(run.code(), kRunBadInput);
  const std::string err = run.err();
  EXPECT_NE(err.find(scenario + ":2:"), std::string::npos) << err;
  EXPECT_NE(err.find("duration_s"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir + "/truth.csv"));
}

TEST(RunnerTest, SetOverrideTypeErrorIsExitCode2NamingTheKey) {
  const std::string scenario = WriteFile("set_error.yaml", kFlight);
  const std::string dir = Scratch() + "/set_error";
  HexsimRun run = RunHexsim("set_error", {"run", scenario, "--out", dir, "--quiet", "--set",
                                          "environment.gust_std_m_s=[1, 2]"});
  EXPECT_EQ(run.code(), kRunBadInput);
  EXPECT_NE(run.err().find("gust_std_m_s"), std::string::npos) << run.err();
}

TEST(RunnerTest, BadFswOverrideIsExitCode2NamingTheScenarioLineBeforeHexfswStarts) {
  // GIVEN a scenario whose fsw: block (line 9) has a key hexfsw does not know
  std::string text = kFlight;
  text.replace(text.find("fsw:\n"), 5, "fsw:\n  control: {lqr: {q_pos_per_m3: [1, 1, 1]}}\n");
  const std::string scenario = WriteFile("fsw_error.yaml", text);
  const std::string dir = Scratch() + "/fsw_error";
  HexsimRun run = RunHexsim("fsw_error", {"run", scenario, "--out", dir, "--quiet"});
  // THEN hexsim run refuses it as bad input, naming the scenario's line, column and key
  // path, and no flight starts
  EXPECT_EQ(run.code(), kRunBadInput);
  const std::string err = run.err();
  EXPECT_NE(err.find("hexsim run: " + scenario + ":9:19: key 'fsw.control.lqr.q_pos_per_m3': unknown key"),
            std::string::npos)
      << err;
  EXPECT_EQ(err.find("fsw_config.yaml"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir + "/truth.csv"));
  EXPECT_TRUE(ProcessesMentioning(dir).empty());
}

TEST(RunnerTest, BadFswSetArgumentIsExitCode2NamingTheArgument) {
  const std::string scenario = WriteFile("fsw_set_error.yaml", kFlight);
  const std::string dir = Scratch() + "/fsw_set_error";
  HexsimRun run = RunHexsim("fsw_set_error", {"run", scenario, "--out", dir, "--quiet", "--set",
                                              "fsw.control.lqr.q_pos_per_m2=[-1, 1, 1]"});
  EXPECT_EQ(run.code(), kRunBadInput);
  EXPECT_NE(run.err().find("hexsim run: --set fsw.control.lqr.q_pos_per_m2=[-1, 1, 1]: key "
                           "'fsw.control.lqr.q_pos_per_m2[0]': value -1.0 is outside [0.0, "),
            std::string::npos)
      << run.err();
  EXPECT_FALSE(fs::exists(dir + "/truth.csv"));
}

TEST(RunnerTest, AnOverrideThatDoesNotGoWithTheFswConfigGivenIsRefusedAgainstThatConfig) {
  // GIVEN a scenario landing after 2 s without the camera, fine over the shipped
  // config (hold 1 s), and a base config that holds 2.5 s
  std::string text = kFlight;
  text.replace(text.find("fsw:\n"), 5, "fsw:\n  failsafe: {camera_lost_land_s: 2.0}\n");
  const std::string scenario = WriteFile("fsw_pair.yaml", text);
  const std::string base = WriteFile("fsw_pair_base.yaml", "failsafe:\n  camera_lost_hold_s: 2.5\n");
  const std::string dir = Scratch() + "/fsw_pair";
  HexsimRun run = RunHexsim("fsw_pair", {"run", scenario, "--out", dir, "--quiet", "--fsw-config", base});
  // THEN the run is refused against the config it would fly with
  EXPECT_EQ(run.code(), kRunBadInput);
  EXPECT_NE(run.err().find(base + ":2:3: key 'fsw.failsafe.camera_lost_hold_s': must not exceed "
                                  "failsafe.camera_lost_land_s"),
            std::string::npos)
      << run.err();
  EXPECT_FALSE(fs::exists(dir + "/truth.csv"));
}

// --- Failsafe outcomes of the regression flights -----------------------------

// The end of a flight as its logs tell it.
struct FlightEnd {
  std::vector<std::string> modes;  // control.csv modes in order, repeats removed
  double n_m = 0, e_m = 0, d_m = 0, tilt_rad = 0;
  double d_rest_m = 0;             // truth d of the first row (standing on the gear)
  double max_motor_unit = 0;       // largest motor speed in the last row
  double max_excursion_m = 0;      // largest horizontal distance from the start
};

FlightEnd ReadFlightEnd(const std::string& dir) {
  FlightEnd end;
  const CsvTable control = CsvTable::Read(dir + "/control.csv");
  for (const std::string& mode : control.TextColumn("mode")) {
    if (end.modes.empty() || end.modes.back() != mode) end.modes.push_back(mode);
  }
  const CsvTable truth = CsvTable::Read(dir + "/truth.csv");
  const std::vector<double>& n = truth.Column("n_m");
  const std::vector<double>& e = truth.Column("e_m");
  const size_t last = n.size() - 1;
  end.n_m = n[last];
  end.e_m = e[last];
  end.d_m = truth.Column("d_m")[last];
  end.d_rest_m = truth.Column("d_m")[0];
  end.tilt_rad = std::hypot(truth.Column("phi_rad")[last], truth.Column("theta_rad")[last]);
  for (int i = 1; i <= 6; ++i) {
    end.max_motor_unit =
        std::max(end.max_motor_unit, truth.Column("omega_" + std::to_string(i))[last]);
  }
  for (size_t i = 0; i < n.size(); ++i) {
    end.max_excursion_m = std::max(end.max_excursion_m, std::hypot(n[i] - n[0], e[i] - e[0]));
  }
  return end;
}

// Runs a regression scenario by name and returns its end.
FlightEnd FlyRegression(const std::string& name) {
  const std::string dir = Scratch() + "/" + name;
  HexsimRun run = RunHexsim(name, {"run", HEXSIM_SOURCE_DIR "/scenarios/regression/" + name + ".yaml",
                                   "--out", dir, "--quiet"});
  EXPECT_TRUE(run.code() == kRunPassed || run.code() == kRunExpectFailed) << run.err();
  return ReadFlightEnd(dir);
}

std::string Joined(const std::vector<std::string>& parts) {
  std::string text;
  for (const std::string& p : parts) text += (text.empty() ? "" : " ") + p;
  return text;
}

constexpr double kIdleMotorUnit = 15.0;  // Gas_Min 8 plus attitude-loop trim: idling

TEST(FailsafeTest, TakeoffAndLandingEndsIdleUprightWhereItStarted) {
  const FlightEnd end = FlyRegression("takeoff_landing");
  EXPECT_EQ(Joined(end.modes), "wait takeoff hover land idle");
  EXPECT_NEAR(end.d_m, end.d_rest_m, 0.03) << "not standing on the floor";
  EXPECT_LT(end.tilt_rad, 0.05);
  EXPECT_LT(std::hypot(end.n_m - 0.5, end.e_m + 0.5), 0.15) << "landed away from the take-off point";
  EXPECT_LT(end.max_motor_unit, kIdleMotorUnit);
}

TEST(FailsafeTest, MocapOutageLongerThanTheLandTimeLandsAndStaysDown) {
  // 4 s without fixes: hold after camera_lost_hold_s (1 s), failsafe landing after
  // camera_lost_land_s (3 s), idle at the floor; no take-off when the fixes return.
  const FlightEnd end = FlyRegression("fault_mocap_outage");
  EXPECT_EQ(Joined(end.modes), "wait takeoff hover failsafe idle");
  const std::string events = ReadBytes(Scratch() + "/fault_mocap_outage/events.log");
  const size_t hold = events.find("holding on dead reckoning");
  const size_t land = events.find("failsafe landing");
  ASSERT_NE(hold, std::string::npos);
  ASSERT_NE(land, std::string::npos);
  EXPECT_LT(hold, land);
  EXPECT_NEAR(end.d_m, end.d_rest_m, 0.03) << "not standing on the floor";
  EXPECT_LT(end.tilt_rad, 0.05) << "not upright";
  EXPECT_LT(end.max_excursion_m, 2.0) << "dead reckoning drifted too far";
  EXPECT_LT(end.max_motor_unit, kIdleMotorUnit);
}


TEST(FailsafeTest, ShortFaultsDoNotInterruptTheHover) {
  for (const char* name : {"fault_imu_hiccup", "fault_serial_stall", "fault_gs_clock_step",
                           "fault_gs_clock_step_large"}) {
    SCOPED_TRACE(name);
    const FlightEnd end = FlyRegression(name);
    EXPECT_EQ(Joined(end.modes), "wait takeoff hover");
    EXPECT_LT(end.tilt_rad, 0.1);
    EXPECT_NEAR(end.d_m, -1.0 + end.d_rest_m, 0.1) << "not at the 1 m hover";
  }
}

}  // namespace
}  // namespace hexsim::app

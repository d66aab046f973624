#include "sim/app/runner.h"

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <mutex>
#include <optional>
#include <regex>
#include <sstream>

#include "bridge/flightctrl/flightctrl_emulator.h"
#include "bridge/groundstation/gs_emulator.h"
#include "bridge/groundstation/mocap_csv.h"
#include "bridge/schema/yaml_schema.h"
#include "bridge/wire/check.h"
#include "bridge/wire/clock.h"
#include "bridge/wire/gs_signing.h"
#include "bridge/wire/line_file.h"
#include "bridge/wire/log_text.h"
#include "bridge/wire/mk_messages.h"
#include "bridge/wire/pty.h"
#include "bridge/wire/socket.h"
#include "sim/app/child_process.h"
#include "sim/app/fault_schedule.h"
#include "sim/app/progress.h"
#include "sim/app/truth_log.h"
#include "sim/app/wall_clock.h"
#include "sim/frames.h"

namespace hexsim::app {
namespace fs = std::filesystem;
namespace {

volatile sig_atomic_t g_stop_signal = 0;
void OnStopSignal(int signal) { g_stop_signal = signal; }

// The stop handlers of SIGINT and SIGTERM while any run flies: runs may fly at once on
// several threads of one process (the Python module), so the first run to start puts
// them in place and clears the stop flag, and the last one to end restores the
// handlers it found. A stop signal ends every run in flight.
class StopSignalScope {
 public:
  StopSignalScope() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (active_++ > 0) return;
    struct sigaction action {};
    action.sa_handler = OnStopSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
    signal(SIGPIPE, SIG_IGN);
    g_stop_signal = 0;
  }
  ~StopSignalScope() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (--active_ > 0) return;
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignalScope(const StopSignalScope&) = delete;
  StopSignalScope& operator=(const StopSignalScope&) = delete;

 private:
  static std::mutex mutex_;
  static int active_;
  static struct sigaction old_int_;
  static struct sigaction old_term_;
};
std::mutex StopSignalScope::mutex_;
int StopSignalScope::active_ = 0;
struct sigaction StopSignalScope::old_int_ {};
struct sigaction StopSignalScope::old_term_ {};

int64_t ToUs(double t_s) { return static_cast<int64_t>(std::llround(t_s * 1e6)); }

// The failure that ended a run early.
struct RunAbort {
  int exit_code;
  std::string message;
};

// hexsim's own event log: one flushed line per event. The first write that fails ends
// the file there; error() names it.
class EventLog {
 public:
  explicit EventLog(const std::string& path) : file_(path) {}
  void Write(double t_s, const char* level, const std::string& message) {
    file_.Printf("%.6f %s hexsim: %s\n", t_s, level, wire::OneLine(message).c_str());
    file_.Flush();
  }
  // "" while every line has reached the file.
  const std::string& error() const { return file_.error(); }

 private:
  wire::LineFile file_;
};

// One closed-loop flight.
class LockstepRun {
 public:
  LockstepRun(const Scenario& scenario, const RunConfig& config)
      : scenario_(scenario), config_(config), faults_(scenario.faults) {}

  RunOutcome Run();

 private:
  void Start();
  void StepOnce();
  void ApplyFaults(double t_s);
  // Writes the board's low-battery flag to the event log when it changes.
  void LogBoardBattery(double t_s);
  void DeliverDue(double t_s);
  void ReadFromFsw(double t_s, bool* got_bytes);
  void DrainGsLink(double t_s);
  // Writes tx_batch_ and waits for the answer it asks for; in lockstep, only once it
  // holds a frame other than a B confirm.
  void WriteBatch(double t_s);
  void WaitForAnswer(double t_s, bool first_frame);
  void CheckFswAlive(double t_s);
  // The first failure of hexsim's own logs ("" while none failed).
  std::string LogError() const;
  // Ends the run (kRunLogWriteFailed) once one of hexsim's own logs failed.
  void CheckLogs() const;
  void PrintProgress(double t_s, double wall_s, bool final_line);
  nlohmann::json Finish(double wall_s);

  const Scenario& scenario_;
  const RunConfig& config_;
  FaultSchedule faults_;
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<flightctrl::FlightCtrlEmulator> fc_;
  std::unique_ptr<groundstation::GroundStationEmulator> gs_;
  std::unique_ptr<wire::PtyPair> pty_;
  std::unique_ptr<wire::SimClockWriter> clock_;
  std::unique_ptr<wire::PacketLink> gs_link_;
  std::unique_ptr<ChildProcess> fsw_;
  std::unique_ptr<EventLog> events_;
  std::unique_ptr<TruthLog> truth_;
  std::unique_ptr<groundstation::MocapCsvWriter> mocap_;  // mocap.csv: what the GS stage reads
  uint64_t mocap_samples_ = 0;
  double next_cortex_s_ = 0.0;
  double next_flush_s_ = 1.0;
  ProgressPacer progress_pacer_{0.25};  // a progress line every 0.25 s of wall time
  double wall_start_s_ = 0.0;
  uint64_t frames_dropped_by_faults_ = 0;
  uint64_t answers_awaited_ = 0;
  uint64_t serial_writes_ = 0;
  std::vector<uint8_t> tx_batch_;  // serial bytes due and not yet written
  bool tx_batch_due_ = false;      // tx_batch_ holds a frame that must go out now
  bool board_low_battery_ = false; // the board's low-battery flag, as last logged
  // RunConfig::gs_capture_path, when set (stdio, not a std::ofstream, to open it
  // close-on-exec: hexfsw must not hold it).
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> gs_capture_{nullptr, &std::fclose};
  std::string gs_capture_error_;  // the capture's first failed write, "" while none
};

void LockstepRun::Start() {
  fs::create_directories(config_.out_dir);
  const std::string& out = config_.out_dir;
  // The event log, the effective scenario and flight-software config, before anything
  // can fail (OutputError when one cannot be written: exit code 4, Run).
  events_ = std::make_unique<EventLog>(out + "/sim_events.log");
  wire::WriteWholeFile(out + "/scenario.yaml", DumpScenario(scenario_));
  WriteEffectiveFswConfig(scenario_, config_.fsw_config_path, out + "/fsw_config.yaml");

  // The world and the two emulators.
  world_ = sim::World::Load(config_.room_model_path, scenario_.world);
  PlaceVehicle(scenario_, world_.get());
  // The board's accelerometer is calibrated in the room's gravity.
  flightctrl::FlightCtrlParams fc_params = scenario_.flightctrl;
  fc_params.gravity_m_s2 = world_->gravity_m_s2();
  fc_ = std::make_unique<flightctrl::FlightCtrlEmulator>(fc_params, scenario_.imu, scenario_.rc,
                                                          scenario_.seed);
  gs_ = std::make_unique<groundstation::GroundStationEmulator>(scenario_.ground_station);
  // The link key: the given file, or one derived from the seed and written beside the logs.
  std::string gs_key_path;
  if (!config_.insecure_gs) {
    gs_key_path = config_.gs_key_path.empty() ? out + "/gs.key" : config_.gs_key_path;
    const wire::gs::SigningKey key = config_.gs_key_path.empty()
                                         ? wire::gs::DeriveSimulationKey(scenario_.seed)
                                         : wire::gs::ReadKeyFile(config_.gs_key_path);
    if (config_.gs_key_path.empty()) wire::gs::WriteKeyFile(gs_key_path, key, true);
    gs_->SignWith(key, config_.gs_link_id);
  }
  if (!config_.gs_capture_path.empty()) {
    gs_capture_.reset(std::fopen(config_.gs_capture_path.c_str(), "wbe"));
    if (gs_capture_ == nullptr) throw OutputError(wire::WriteErrorText(config_.gs_capture_path, errno));
  }
  for (const FaultSpec& f : faults_.faults()) {
    if (f.type == FaultType::kMocapOutage) gs_->cortex().ScheduleDropout(f.t_s, f.duration_s);
  }

  // The serial line, the sim clock and the flight software.
  pty_ = std::make_unique<wire::PtyPair>();
  clock_ = std::make_unique<wire::SimClockWriter>(out + "/sim_clock");
  clock_->Publish(0);
  clock_->PublishGsBytesSent(0);  // hexsim is the Ground Station: it keeps the count
  truth_ = std::make_unique<TruthLog>(out + "/truth.csv");
  mocap_ = std::make_unique<groundstation::MocapCsvWriter>(out + "/mocap.csv");
  const std::string fsw_stdout = out + "/hexfsw.stdout";
  const std::string fsw_stderr = out + "/hexfsw.stderr";
  std::remove(fsw_stdout.c_str());
  std::remove(fsw_stderr.c_str());
  std::remove((out + "/" + kFswClockFile).c_str());  // an earlier --realtime run's
  const std::string clock_spec =
      config_.realtime ? std::string("monotonic") : "sim:" + clock_->path();
  std::vector<std::string> argv = {
      config_.fsw_path, "--serial", pty_->slave_path(), "--gs", "tcp://127.0.0.1:0",
      "--config", out + "/fsw_config.yaml", "--log", out, "--clock", clock_spec};
  if (!gs_key_path.empty()) {
    argv.push_back("--gs-key");
    argv.push_back(gs_key_path);
  }
  std::string command;
  for (const auto& a : argv) command += a + " ";
  events_->Write(0.0, "INFO", "starting " + command);
  fsw_ = std::make_unique<ChildProcess>(argv, fsw_stdout, fsw_stderr);

  // The Ground Station connects to the listening socket hexfsw reports on stdout
  // ("gs listening on tcp://127.0.0.1:PORT").
  std::string url;
  ChildExit exit;
  switch (fsw_->WaitForOutput(std::regex(R"(gs listening on ((tcp|udp)://[0-9.]+:[0-9]+))"),
                              config_.answer_timeout_s, &url, &exit)) {
    case OutputWait::kMatched:
      break;
    case OutputWait::kExited:
      throw RunAbort{kRunFswFailed, "hexfsw exited during start-up (" + exit.Describe() +
                                        "); its stderr ends:\n" + fsw_->StderrTail(15)};
    case OutputWait::kTimedOut:
      throw RunAbort{kRunFswFailed, "hexfsw did not report its Ground Station port within " +
                                        std::to_string(config_.answer_timeout_s) +
                                        " s; its stderr ends:\n" + fsw_->StderrTail(15)};
  }
  gs_link_ = wire::ConnectLink(url);
  if (!gs_link_->WaitConnected(static_cast<int>(config_.answer_timeout_s * 1000))) {
    throw RunAbort{kRunFswFailed, "cannot connect the Ground Station to hexfsw at " + url};
  }
  events_->Write(0.0, "INFO", "ground station connected to " + url +
                                 (config_.insecure_gs ? ", link unsigned" : ", link signed"));
}

void LockstepRun::ApplyFaults(double t_s) {
  for (const FaultTransition& change : faults_.Advance(t_s)) {
    const FaultSpec& f = *change.fault;
    switch (f.type) {
      case FaultType::kMotorFailure:
        world_->SetMotorFailed(f.motor - 1, change.starts);
        break;
      case FaultType::kGsClockStep:
        if (change.starts) gs_->ground_station().StepClock(t_s, f.value_s);
        break;
      case FaultType::kMocapOutage:  // scheduled in the Cortex stage at the start
      case FaultType::kImuHiccup:    // looked up as frames go out
      case FaultType::kSerialStall:  // looked up as bytes cross the line
        break;
    }
    events_->Write(t_s, change.starts ? "WARN" : "INFO", DescribeTransition(change));
  }
}

void LockstepRun::LogBoardBattery(double t_s) {
  if (fc_->low_battery() == board_low_battery_) return;
  board_low_battery_ = fc_->low_battery();
  std::ostringstream text;
  text << std::fixed << std::setprecision(2) << "board low-battery warning "
       << (board_low_battery_ ? "on" : "off") << ": battery " << world_->battery().voltage_V
       << " V, threshold " << fc_->low_voltage_threshold_V() << " V";
  events_->Write(t_s, board_low_battery_ ? "WARN" : "INFO", text.str());
}

void LockstepRun::CheckFswAlive(double t_s) {
  ChildExit exit;
  if (fsw_->Poll(&exit)) {
    std::ostringstream text;
    text << "hexfsw " << (exit.signaled ? "crashed" : "exited") << " at t=" << std::fixed
         << std::setprecision(3) << t_s << " s (" << exit.Describe() << "); its stderr ends:\n"
         << fsw_->StderrTail(15);
    throw RunAbort{kRunFswFailed, text.str()};
  }
}

void LockstepRun::ReadFromFsw(double t_s, bool* got_bytes) {
  uint8_t buffer[4096];
  for (;;) {
    const wire::IoResult r = pty_->ReadMaster(buffer, sizeof(buffer));
    if (r.status == wire::IoStatus::kOk && r.bytes > 0) {
      *got_bytes = true;
      // A stalled line loses what hexfsw sends.
      if (faults_.Active(FaultType::kSerialStall, t_s)) continue;
      fc_->OnRxBytes(buffer, r.bytes, t_s);
      // Read once per wake: what is still on its way is read at the next one (the
      // caller waits until the whole answer is in).
      if (r.bytes < sizeof(buffer)) return;
      continue;
    }
    if (r.status == wire::IoStatus::kWouldBlock || r.status == wire::IoStatus::kOk) return;
    // The slave side closed: hexfsw is gone or closed its port.
    CheckFswAlive(t_s);
    return;
  }
}

void LockstepRun::DrainGsLink(double t_s) {
  uint8_t buffer[4096];
  gs_link_->Service(t_s);
  for (;;) {
    const size_t n = gs_link_->Receive(buffer, sizeof(buffer));
    if (n == 0) return;
    gs_->OnVehicleBytes(buffer, n, t_s);
  }
}

void LockstepRun::WaitForAnswer(double t_s, bool first_frame) {
  // Lockstep: no physics step until hexfsw has answered (docs/lockstep.md).
  const double deadline = WallNow_s() + config_.answer_timeout_s;
  const uint64_t frames_before = fc_->rx_counters().framing.frames_ok;
  auto answered = [&] {
    return first_frame ? fc_->rx_counters().framing.frames_ok > frames_before
                       : !fc_->awaiting_answer();
  };
  // The Ground Station socket is watched in the same poll(2): hexfsw queues its packets
  // before the one write of its serial answer (docs/lockstep.md rule 4), so a poll that
  // returns with answer bytes reports the socket as it is after them; if no poll of
  // this wait saw it readable, hexfsw sent nothing this time.
  bool gs_readable = false;
  while (!answered()) {
    if (g_stop_signal != 0) return;
    pollfd fds[2] = {{pty_->master_fd(), POLLIN, 0}, {gs_link_->fd(), POLLIN, 0}};
    const nfds_t watched = !gs_readable && fds[1].fd >= 0 ? 2 : 1;
    if (::poll(fds, watched, 20) > 0) {
      if (watched == 2 && fds[1].revents != 0) gs_readable = true;
      if (fds[0].revents != 0) {
        bool got = false;
        ReadFromFsw(t_s, &got);
      }
      continue;
    }
    CheckFswAlive(t_s);
    if (WallNow_s() > deadline) {
      std::ostringstream text;
      text << "hexfsw did not answer within " << config_.answer_timeout_s
           << " s of wall time (waiting at t=" << std::fixed << std::setprecision(3) << t_s
           << " s for its " << (first_frame ? "first frame" : "answer to the last frame")
           << "); its stderr ends:\n"
           << fsw_->StderrTail(15);
      throw RunAbort{kRunFswFailed, text.str()};
    }
  }
  ++answers_awaited_;
  // A lost connection is noticed (and retried) in DrainGsLink too.
  if (gs_readable || !gs_link_->connected()) DrainGsLink(t_s);
}

void LockstepRun::DeliverDue(double t_s) {
  // Ground Station packets whose delivery time has come.
  std::vector<uint8_t> packet;
  while (gs_->PopDue(t_s, &packet)) {
    clock_->Publish(ToUs(t_s));
    if (gs_capture_ && gs_capture_error_.empty() &&
        (std::fwrite(packet.data(), 1, packet.size(), gs_capture_.get()) != packet.size() ||
         std::fflush(gs_capture_.get()) != 0)) {
      gs_capture_error_ = wire::WriteErrorText(config_.gs_capture_path, errno);
    }
    gs_link_->Send(packet.data(), packet.size());
    clock_->PublishGsBytesSent(gs_link_->stats().bytes_sent);
  }
  // Serial frames whose last byte has crossed the line, in one write: frames due in the
  // same step (a B confirm and the next D) arrive together, as they would from a UART.
  // In lockstep a B confirm waits for the next frame that goes out (docs/lockstep.md
  // rule 1).
  flightctrl::TxFrame frame;
  while (fc_->PopDueTx(t_s, &frame)) {
    const bool hiccup = frame.command == 'D' && faults_.Active(FaultType::kImuHiccup, t_s);
    if (hiccup || faults_.Active(FaultType::kSerialStall, t_s)) {
      // A lost frame is not awaited; frames already taken for this step still are.
      ++frames_dropped_by_faults_;
      fc_->LoseLastPopped();
      continue;
    }
    tx_batch_.insert(tx_batch_.end(), frame.frame.data(), frame.frame.data() + frame.frame.size);
    if (frame.command != wire::mk::cmd::kConfirm) tx_batch_due_ = true;
  }
  WriteBatch(t_s);
}

void LockstepRun::WriteBatch(double t_s) {
  if (tx_batch_.empty() || (!config_.realtime && !tx_batch_due_)) return;
  tx_batch_due_ = false;
  ++serial_writes_;
  clock_->Publish(ToUs(t_s));
  const wire::IoResult r = pty_->WriteAllMaster(tx_batch_.data(), tx_batch_.size(),
                                                static_cast<int>(config_.answer_timeout_s * 1000));
  tx_batch_.clear();
  if (r.status != wire::IoStatus::kOk) {
    CheckFswAlive(t_s);
    throw RunAbort{kRunFswFailed, wire::DescribeIo(r, "pty " + pty_->slave_path())};
  }
  if (fc_->awaiting_answer()) WaitForAnswer(t_s, false);
}

void LockstepRun::StepOnce() {
  fc_->BeforePhysicsStep(*world_);
  if (std::vector<SetpointChange>* changes = config_.setpoint_changes) {
    if (changes->empty() || changes->back().omega_des != world_->motor_setpoints()) {
      const long step = std::lround(world_->time_s() / world_->timestep_s());
      changes->push_back({step, world_->motor_setpoints()});
    }
  }
  world_->Step();
  fc_->AfterPhysicsStep(*world_);
  const double t = world_->time_s();
  ApplyFaults(t);
  LogBoardBattery(t);

  // The Cortex stage at the MoCap rate: truth.csv and the Ground Station's input.
  if (t + 1e-9 >= next_cortex_s_) {
    next_cortex_s_ += 1.0 / scenario_.mocap_rate_hz;
    const sim::TruthState truth = world_->Truth();
    const groundstation::CortexSample ned = groundstation::ToNed(truth);
    truth_->Write(truth, ned);
    if (const std::optional<groundstation::CortexSample> sample = gs_->OnCortexTruth(ned)) {
      mocap_->Write(*sample, mocap_samples_++);
    }
  }
  // hexfsw only ever sends in answer to a frame (docs/lockstep.md), so its bytes are
  // read while an answer is awaited, never polled for on every step.
  DeliverDue(t);
  if (t >= next_flush_s_) {
    truth_->Flush();
    mocap_->Flush();
    CheckLogs();
    next_flush_s_ += 1.0;
  }
}

std::string LockstepRun::LogError() const {
  std::string error = events_ ? events_->error() : "";
  if (error.empty() && truth_) error = truth_->Error();
  if (error.empty() && mocap_) error = mocap_->error();
  if (error.empty()) error = gs_capture_error_;
  return error;
}

void LockstepRun::CheckLogs() const {
  // A run whose own logs are incomplete gets no verdict: its metrics would judge part
  // of the flight.
  if (std::string error = LogError(); !error.empty()) throw RunAbort{kRunLogWriteFailed, error};
}

void LockstepRun::PrintProgress(double t_s, double wall_s, bool final_line) {
  if (!config_.progress || !progress_pacer_.Due(wall_s, final_line)) return;
  ProgressStatus status;
  status.scenario = scenario_.name;
  status.t_s = t_s;
  status.duration_s = scenario_.duration_s;
  status.wall_s = wall_s - wall_start_s_;
  const sim::TruthState truth = world_->Truth();
  status.p_ned_m = groundstation::ToNed(truth).p_ned_m;
  status.on_ground = truth.on_ground;
  status.external_control = fc_->external_control_active();
  status.faults = faults_.ActiveNames(t_s);
  // Over the previous line, erasing what is left of it.
  std::fprintf(stderr, "\r%s\033[K%s", FormatProgress(status).c_str(), final_line ? "\n" : "");
  std::fflush(stderr);
}

nlohmann::json LockstepRun::Finish(double wall_s) {
  nlohmann::json m = ComputeErrorMetrics(config_.out_dir, scenario_.metrics);
  m["scenario"] = scenario_.name;
  m["seed"] = scenario_.seed;
  m["sim_time_s"] = world_->time_s();
  m["wall_time_s"] = wall_s;
  m["realtime_factor"] = world_->time_s() / std::max(1e-9, wall_s);
  // Where the flight ended: expect bounds can ask for "landed upright, motors idle".
  {
    const sim::TruthState truth = world_->Truth();
    const groundstation::CortexSample ned = groundstation::ToNed(truth);
    double omega_max = 0.0;
    for (double w : truth.omega) omega_max = std::max(omega_max, w);
    const bool upright = std::cos(ned.euler_rad.x()) * std::cos(ned.euler_rad.y()) > 0.9;
    m["final"] = {{"n_m", ned.p_ned_m.x()},       {"e_m", ned.p_ned_m.y()},
                  {"d_m", ned.p_ned_m.z()},       {"tilt_rad", std::acos(std::min(1.0,
                      std::cos(ned.euler_rad.x()) * std::cos(ned.euler_rad.y())))},
                  {"upright", upright},           {"on_ground", truth.on_ground},
                  {"motor_max_unit", omega_max}};
  }
  const sim::VehicleParams& vp = world_->params();
  m["vehicle"] = {{"mass_kg", vp.mass_kg}, {"k_F", vp.k_F}, {"lambda_1", vp.lambda_1}};

  // Counts: camera updates from hexfsw's camera.csv, frames from the board's decoder,
  // hexfsw's own counters from its events.log.
  nlohmann::json counts;
  try {
    counts = CountCameraStatuses(config_.out_dir + "/camera.csv");
  } catch (const InputError& e) {
    events_->Write(world_->time_s(), "WARN", e.what());
  }
  const flightctrl::FlightCtrlRxCounters& rx = fc_->rx_counters();
  counts["serial_frames_from_fsw"] = rx.framing.frames_ok;
  counts["serial_frames_rejected"] = rx.rejected();
  counts["extern_control_frames"] = rx.extern_control;
  counts["debug_frames_sent"] = fc_->tx_counters().debug_out;
  counts["frames_dropped_by_faults"] = frames_dropped_by_faults_;
  counts["lockstep_answers"] = answers_awaited_;
  counts["serial_writes"] = serial_writes_;
  counts.update(ReadFswCounters(config_.out_dir + "/events.log"));
  const groundstation::GroundStationStats& gs = gs_->ground_station().stats();
  counts["gs_packets_sent"] = gs.packets_sent;
  counts["gs_packets_dropped"] = gs.dropped_random + gs.dropped_outage;
  counts["gs_poses_suppressed"] = gs.poses_suppressed;
  const wire::gs::DecoderStats& uplink = gs_->ground_station().uplink_decoder_stats();
  counts["gs_uplink_rejected"] = uplink.total_rejected();
  m["counts"] = counts;
  if (!scenario_.dispersed.empty()) m["dispersed"] = DispersedMetrics(scenario_.dispersed);

  AddExpectVerdict(scenario_.expect, &m);
  return m;
}

RunOutcome LockstepRun::Run() {
  RunOutcome outcome;
  wall_start_s_ = WallNow_s();
  std::optional<StopSignalScope> stop_signals(std::in_place);
  try {
    Start();
    WaitForAnswer(0.0, true);
    outcome.startup_wall_s = WallNow_s() - wall_start_s_;
    // In real time sim time 0 is now, and each step waits for its instant; the run
    // directory keeps that instant for mapping hexfsw's monotonic log times onto sim time.
    const RealtimePacer pacer(WallNow_s());
    if (config_.realtime) WriteFswClock(config_.out_dir, pacer.wall_at_sim_zero_s());
    const double dt = world_->timestep_s();
    const long steps = std::lround(scenario_.duration_s / dt);
    for (long i = 0; i < steps && g_stop_signal == 0; ++i) {
      if (config_.realtime) pacer.WaitUntil(world_->time_s() + dt);
      StepOnce();
      PrintProgress(world_->time_s(), WallNow_s(), false);
    }
    outcome.flight_wall_s = WallNow_s() - wall_start_s_ - outcome.startup_wall_s;
    PrintProgress(world_->time_s(), WallNow_s(), true);
    if (g_stop_signal != 0) {
      outcome.exit_code = kRunInterrupted;
      outcome.message = std::string("interrupted by ") + strsignal(g_stop_signal);
      events_->Write(world_->time_s(), "WARN", outcome.message);
    }
  } catch (const RunAbort& abort) {
    outcome.exit_code = abort.exit_code;
    outcome.message = abort.message;
    if (events_) events_->Write(world_ ? world_->time_s() : 0.0, "ERROR", abort.message);
  } catch (const OutputError& e) {  // a file of the run directory (scenario.yaml, fsw_clock.json, ...)
    outcome.exit_code = kRunLogWriteFailed;
    outcome.message = e.what();
    if (events_) events_->Write(world_ ? world_->time_s() : 0.0, "ERROR", outcome.message);
  }
  // End hexfsw cleanly so it flushes its logs; it dies with us in any case.
  if (fsw_) {
    outcome.fsw_peak_rss_mb = fsw_->PeakRssMb();
    const ChildExit exit = fsw_->Terminate(SIGTERM, 5.0);
    outcome.fsw_exit = exit;
    outcome.fsw_stderr_tail = fsw_->StderrTail(15);
    if (events_) events_->Write(world_->time_s(), "INFO", "hexfsw ended: " + exit.Describe());
    // hexfsw's exit code 6 (fsw/flight_software.h kExitLogsLost): it flew on but lost
    // log rows, so metrics from its logs would judge an incomplete flight.
    constexpr int kFswLogsLost = 6;
    if (exit.exited && exit.code == kFswLogsLost && outcome.exit_code == kRunPassed) {
      outcome.exit_code = kRunFswFailed;
      outcome.message = "hexfsw lost log rows (exit code 6: a log write failed, see its events.log); "
                        "no verdict on incomplete logs";
      if (events_) events_->Write(world_->time_s(), "ERROR", outcome.message);
    }
  }
  if (truth_) truth_->Close();  // Finish() reads it
  if (mocap_) mocap_->Close();
  gs_capture_.reset();
  stop_signals.reset();
  // A log that failed only in its last second (or at its close) fails the run too; one
  // that failed after another failure is named beside it.
  if (const std::string error = LogError(); !error.empty() && outcome.message.find(error) == std::string::npos) {
    if (outcome.exit_code == kRunPassed) {
      outcome.exit_code = kRunLogWriteFailed;
      outcome.message = error;
    } else {
      outcome.message += "\n" + error;
    }
  }

  outcome.wall_time_s = WallNow_s() - wall_start_s_;
  outcome.sim_time_s = world_ ? world_->time_s() : 0.0;
  if (outcome.exit_code == kRunPassed) {
    outcome.metrics = Finish(outcome.wall_time_s);
    std::ostringstream text;
    text << std::setw(2) << outcome.metrics << "\n";
    try {
      wire::WriteWholeFile(config_.out_dir + "/metrics.json", text.str());
      if (!outcome.metrics["pass"].get<bool>()) outcome.exit_code = kRunExpectFailed;
    } catch (const OutputError& e) {
      outcome.exit_code = kRunLogWriteFailed;
      outcome.message = e.what();
      if (events_) events_->Write(outcome.sim_time_s, "ERROR", outcome.message);
    }
  }
  return outcome;
}

}  // namespace

void PlaceVehicle(const Scenario& scenario, sim::World* world) {
  // The initial state is given in NED (sim/frames.h).
  const Eigen::Vector3d p_world = sim::WorldFromNed(scenario.initial.p_ned_m);
  const double yaw_world = sim::WorldYawFromNedYaw(scenario.initial.psi_rad);
  if (scenario.initial.on_floor) {
    world->ResetOnFloor(p_world.x(), p_world.y(), yaw_world);
  } else {
    // In the air at hover speed, omega_h = sqrt(m g / 6 k_F) (eq. (1)).
    const sim::VehicleParams& vp = world->params();
    const double omega_h = std::sqrt(vp.mass_kg * world->gravity_m_s2() / (6.0 * vp.k_F));
    world->Reset(p_world, yaw_world, omega_h);
  }
}

std::string SelfExecutablePath() {
  char self[4096];
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof(self) - 1);
  if (n <= 0) return "hexsim";
  self[n] = '\0';
  return self;
}

std::string DefaultFswPath() {
  return (fs::path(SelfExecutablePath()).parent_path() / "hexfsw").string();
}

void WriteEffectiveFswConfig(const Scenario& scenario, const std::string& base_config_path,
                             const std::string& out_path) {
  const YAML::Node config = EffectiveFswConfig(scenario, base_config_path);
  std::ostringstream text;
  text << "# Effective hexfsw configuration for scenario '" << scenario.name << "':\n# "
       << base_config_path << " with the scenario's fsw overrides.\n"
       << config << "\n";
  wire::WriteWholeFile(out_path, text.str());
}

RunOutcome RunScenario(const Scenario& scenario, const RunConfig& config) {
  LockstepRun run(scenario, config);
  return run.Run();
}

}  // namespace hexsim::app

#include "fsw/flight_software.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "bridge/wire/clock.h"
#include "bridge/wire/mk_frame.h"
#include "bridge/wire/mk_messages.h"
#include "bridge/wire/serial_port.h"
#include "bridge/wire/gs_signing.h"
#include "bridge/wire/socket.h"
#include "fsw/board_units.h"
#include "fsw/config.h"
#include "fsw/estimation/ground_anchor.h"
#include "fsw/estimation/state_model.h"
#include "fsw/fc_session.h"
#include "fsw/flight_manager.h"
#include "fsw/gs_client.h"
#include "fsw/gs_transport.h"
#include "fsw/inputs_log.h"
#include "fsw/log_rows.h"
#include "fsw/logging.h"
#include "fsw/vehicle_io.h"

namespace hexsim::fsw {

const char* const kFswVersion = HEXSIM_VERSION;

namespace {

namespace mk = wire::mk;

// How long one wait for serial bytes may last before timeouts are checked (wall clock);
// it bounds how late a D silence or a signal is noticed.
constexpr int kPollMs = 50;
// Longest wait for room in the serial output buffer.
constexpr int kWriteTimeoutMs = 200;
// Vehicle-time period of the counters line in events.log.
constexpr double kStatsPeriodS = 10.0;

std::string Fixed(double value, int digits) {
  std::ostringstream out;
  out.precision(digits);
  out << std::fixed << value;
  return out.str();
}

// One run of the flight software with its inputs (live devices or a record) and logs.
class App {
 public:
  App(const FswConfig& config, std::unique_ptr<RunLog> log, std::unique_ptr<InputRecorder> recorder,
      std::unique_ptr<GsClient> gs, std::unique_ptr<VehicleIo> io, bool gs_on_arrival)
      : config_(config),
        gs_on_arrival_(gs_on_arrival),
        log_(std::move(log)),
        recorder_(std::move(recorder)),
        gs_(std::move(gs)),
        io_(std::move(io)),
        session_(config.serial),
        decoder_(mk::FrameDecoderParams{mk::kFcAddress}),
        estimator_(config.estimator),
        anchor_(GroundAnchorParams{config.estimator.init_average_samples}),
        flight_(config) {}

  /// Runs the loop; an exception is logged, the board released, and exit code 1 returned.
  /// The logs are closed (fsync'd) on the way out; a clean stop that lost log rows is
  /// exit code 6.
  int Run() {
    int code = kExitInternal;
    try {
      code = Loop();
    } catch (const RecordEnded&) {
      // A replay whose record ends before the flight did: it ends where the record does.
      code = kExitOk;
    } catch (const ReplayError& e) {
      // A replay whose record is corrupt or out of step: bad input.
      Event(recorder_->last_t_us() * 1e-6, EventLevel::kError, "replay", e.what());
      std::fprintf(stderr, "hexfsw: --replay: %s\n", e.what());
      code = kExitBadInput;
    } catch (const std::exception& e) {
      const double t_s = EndTime();
      SendRelease();
      Event(t_s, EventLevel::kError, "hexfsw", std::string("internal error: ") + e.what());
      std::fprintf(stderr, "hexfsw: internal error: %s\n", e.what());
    }
    if (!log_->Close(EndTime()) && code == kExitOk) {
      std::fprintf(stderr, "hexfsw: log rows were lost (see events.log), exit code %d\n", kExitLogsLost);
      code = kExitLogsLost;
    }
    return code;
  }

 private:
  int Loop();
  double Now() { return io_->NowUs() * 1e-6; }
  // The clock on the way out: a replay whose record ended, or is corrupt, has none left
  // and keeps its last reading.
  double EndTime() {
    try {
      return Now();
    } catch (const std::runtime_error&) {
      return recorder_->last_t_us() * 1e-6;
    }
  }
  bool SendBurst(const std::vector<mk::Message>& burst);
  std::optional<int> HandleFrame(const mk::Frame& frame, double t_s);
  void AnswerDebug(const mk::DebugOut& debug, double t_s, std::vector<mk::Message>* burst);
  void AfterAnswer(double t_s);
  std::string UseCamera(double t_s, const CameraMeasurement& m);
  int LinkLost(double t_s, const std::string& why);
  void SendRelease();
  void LogStats(double t_s);
  void Event(double t_s, EventLevel level, const std::string& source, const std::string& text) {
    log_->Event(t_s, level, source, text);
  }

  bool WaitForInput(int timeout_ms);
  std::optional<int> ReadAndHandle();

  const FswConfig& config_;
  const bool gs_on_arrival_;  // read Ground Station packets when they arrive (camera.gs_read)
  std::unique_ptr<RunLog> log_;
  std::unique_ptr<InputRecorder> recorder_;  // inputs.log, fed by io_ and gs_
  std::unique_ptr<GsClient> gs_;
  std::unique_ptr<VehicleIo> io_;
  FcSession session_;
  mk::FrameDecoder decoder_;
  Estimator estimator_;
  const GroundAnchor anchor_;         // the estimator's policy while resting on the floor
  GroundAnchorState anchor_state_;
  double last_fix_t_img_s_ = -1.0;    // image time of the newest fix in time (CameraInTime), -1: none
  double thrust_scale_ = 1.0;         // the estimator's latest thrust scale (kept when it is lost)
  // The rotor speeds the motors have reached by the latest frame, eq. (15) with each
  // frame's setpoints held until the next (the board reports setpoints, not speeds), and
  // those setpoints and their frame's time (-1: no frame yet).
  RotorVec rotor_speed_lagged_ = RotorVec::Zero();
  RotorVec rotor_setpoint_held_ = RotorVec::Zero();
  double rotor_lag_t_s_ = -1.0;
  FlightManager flight_;
  std::vector<uint8_t> tx_;
  std::vector<mk::Frame> rx_frames_;
  std::vector<CameraMeasurement> cameras_;  // read since the last D frame, fused after its answer
  ControlRow pending_control_;              // its control.csv row, written after the answer
  ImuSample frame_imu_;                     // its IMU sample, fed to the estimator after the answer
  uint64_t undecodable_ = 0;
  double next_stats_t_s_ = 0.0;
  bool stats_started_ = false;
};

// Encodes the frames and writes them in one write() call.
bool App::SendBurst(const std::vector<mk::Message>& burst) {
  tx_.clear();
  uint8_t frame[mk::kMaxFrameBytes];
  for (const mk::Message& message : burst) {
    const size_t size = mk::Encode(message, mk::kFcAddress, frame, sizeof(frame));
    tx_.insert(tx_.end(), frame, frame + size);
  }
  if (tx_.empty()) return true;
  const wire::IoResult result = io_->WriteSerial(tx_.data(), tx_.size(), kWriteTimeoutMs);
  return result.status == wire::IoStatus::kOk;
}

// Best effort on the way out: hand control back to the RC pilot (Config bit 0 clear).
void App::SendRelease() {
  if (!io_->serial_open()) return;
  mk::ExternControl release;
  release.frame = session_.next_frame();
  const mk::EncodedFrame frame = mk::Encode(release);
  io_->WriteSerial(frame.data(), frame.size, kWriteTimeoutMs);
}

int App::LinkLost(double t_s, const std::string& why) {
  SendRelease();
  Event(t_s, EventLevel::kError, "fc_link", "serial link lost: " + why);
  LogStats(t_s);
  log_->Flush();
  std::fprintf(stderr, "hexfsw: serial link lost: %s\n", why.c_str());
  return kExitLinkLost;
}

void App::LogStats(double t_s) {
  StatsLine stats;
  stats.serial = session_.counters();
  stats.serial_rx_rejected = decoder_.stats().rejected();
  stats.serial_rx_undecodable = undecodable_;
  stats.gs = gs_->counters();
  stats.gs_rejected = gs_->decoder_stats().total_rejected();
  stats.gs_decoder = gs_->decoder_stats();
  stats.gs_link = gs_->link_stats();
  stats.gs_clock_steps = gs_->time_sync().clock_steps();
  stats.estimator = estimator_.counters();
  stats.ground_anchors = anchor_state_.anchors;
  if (gs_->has_clock_offset()) stats.gs_offset_s = gs_->offset_s(t_s);
  Event(t_s, EventLevel::kInfo, "stats", FormatStatsLine(stats));
}

// The answer to one D frame, in the order of docs/lockstep.md: everything the
// ExternControl command needs, and nothing more, so that the board gets its answer
// as early as possible. The slower work (the estimator's full update with the frame's
// IMU sample, camera fusion, logs) follows the answer in AfterAnswer().
void App::AnswerDebug(const mk::DebugOut& debug, double t_s, std::vector<mk::Message>* burst) {
  // 1. Ground Station packets are read first (those not read on arrival), so camera
  //    fixes land at a deterministic frame; they are fused after the answer
  //    (AfterAnswer), in time for the next one.
  gs_->Drain(t_s, &cameras_);
  // 2. The IMU frame, then the flight state machine and the controller. The command
  //    uses the estimator's prediction to this frame (PredictOutput), held where the
  //    vehicle rests while it rests on the floor (ground anchor); the full update with
  //    this sample (covariance, accelerometer update) follows the answer.
  const BoardSample board = FromDebugOut(debug, t_s, config_.units.debug);
  frame_imu_ = board.imu;
  const EstimatorOutput estimate = anchor_.BeginFrame(
      flight_.resting(), estimator_.PredictOutput(board.imu), estimator_.state(), &anchor_state_);
  bool armed = true;
  for (int i = 0; i < 6; ++i) armed = armed && board.imu.motors[i] >= config_.flight.armed_motor_min_unit;
  // The newest camera fix in use: fused or initialised earlier, or fused later by the
  // estimator when the IMU passed its time.
  if (estimate.cam_age_s >= 0.0) {
    last_fix_t_img_s_ = std::max(last_fix_t_img_s_, estimate.t_s - estimate.cam_age_s);
  }
  const double last_fused_t_s = last_fix_t_img_s_;
  if (estimate.initialized) thrust_scale_ = estimate.x[kThrustScale];
  flight_.NoteBatteryVoltage(t_s, board.voltage_V);
  const FlightStep step = flight_.Step(t_s, estimate, armed, last_fused_t_s);
  if (!step.event.empty()) Event(t_s, EventLevel::kInfo, "flight", step.event);
  const ExternControlFields fields =
      step.motors_on ? ToExternControl(step.command, config_.vehicle, config_.units.extern_control,
                                       thrust_scale_)
                     : ExternControlFields{};
  // 3. Ground Station packets due now, before the serial answer.
  gs_->SendDue(t_s);
  // 4. The serial burst: housekeeping, then the ExternControl frame last.
  session_.AnswerDebug(t_s, MakeExternControl(fields, 0, true), burst);
  pending_control_ = MakeControlRow(t_s, step.reference, step.command, fields,
                                    session_.last_frame(), step.mode);
}

// Fuses one camera packet when it has a vehicle time and is new; returns what became
// of it, as camera.csv names it.
std::string App::UseCamera(double t_s, const CameraMeasurement& m) {
  if (m.duplicate) return "duplicate";
  if (!m.has_time) return "no_clock";
  const FlightManager::LiftoffNote note = flight_.NoteCameraFix(m.t_img_s, m.p_ned_m[2]);
  if (!note.event.empty()) Event(t_s, EventLevel::kInfo, "flight", note.event);
  if (note.liftoff_t_s >= 0.0) estimator_.ReleaseFloor(note.liftoff_t_s);
  // At rest on the floor each fix re-anchors the filter: a fresh start from the fix
  // (ground anchor).
  if (std::optional<Estimator> fresh =
          anchor_.ReanchorForFix(config_.estimator, estimator_.initialized(), &anchor_state_)) {
    estimator_ = std::move(*fresh);
  }
  if (!flight_.airborne()) estimator_.HoldOnFloor();
  const CameraStatus status = estimator_.AddCamera(CameraFix{m.t_img_s, m.p_ned_m, m.psi_rad});
  // A fix the camera delivered in time keeps the camera alive, also when the filter's
  // own restart kept it from being fused.
  if (CameraInTime(status)) last_fix_t_img_s_ = std::max(last_fix_t_img_s_, m.t_img_s);
  return ToString(status);
}

// After the answer to the D frame at `t_s` has been written: feeds the frame's IMU
// sample to the estimator (prediction with covariance, accelerometer update), fuses the
// camera packets read at that frame (through the delayed-update buffer) and writes the
// frame's log rows.
// Uses no clock: everything is stamped `t_s`, so the logs do not depend on how long this
// takes while the board runs on.
void App::AfterAnswer(double t_s) {
  // The frame's IMU sample; while resting on the floor the filter then restarts where
  // the vehicle rests, on that floor (ground anchor).
  // The body-z specific force the motors' thrust alone gives, with the learned scale, at
  // the speeds the motors have reached: when the setpoints fall (after a braking spike,
  // or when a landing's estimate meets the floor) the motors stay above them for about
  // 1 / k_m, and the setpoints' thrust would read the difference as the floor's push.
  if (rotor_lag_t_s_ < 0.0 || !(t_s > rotor_lag_t_s_)) {
    rotor_speed_lagged_ = frame_imu_.motors;
  } else {
    rotor_speed_lagged_ = RotorSpeedsAfterLag(rotor_speed_lagged_, rotor_setpoint_held_,
                                              config_.vehicle.k_m_per_s, t_s - rotor_lag_t_s_);
  }
  rotor_setpoint_held_ = frame_imu_.motors;
  rotor_lag_t_s_ = t_s;
  const double f_z_thrust_m_s2 = -thrust_scale_ * config_.vehicle.k_F_N_per_unit2 /
                                 config_.vehicle.mass_kg * rotor_speed_lagged_.squaredNorm();
  const FlightManager::LiftoffNote note =
      flight_.NoteSpecificForce(t_s, frame_imu_.f_body_m_s2[2], f_z_thrust_m_s2);
  if (!note.event.empty()) Event(t_s, EventLevel::kInfo, "flight", note.event);
  if (note.liftoff_t_s >= 0.0) estimator_.ReleaseFloor(note.liftoff_t_s);
  if (!flight_.airborne()) estimator_.HoldOnFloor();
  const ImuStepFilter filter = AddImuObserved(&estimator_, frame_imu_);
  if (const std::optional<RestRestart> restart =
          anchor_.AfterImu(frame_imu_, filter, &anchor_state_)) {
    const StateCov P_rest = estimator_.covariance();
    estimator_.InitializeAt(frame_imu_, restart->x, P_rest);
    estimator_.SetFloor(restart->floor_d_m);
  }
  // The camera packets read at the frame, each with its camera.csv row.
  for (const CameraMeasurement& m : cameras_) log_->Camera(MakeCameraRow(t_s, m, UseCamera(t_s, m)));
  cameras_.clear();
  // The estimate at t_s with every measurement received up to t_s.
  const EstimatorOutput estimate = estimator_.Output();
  if (estimate.initialized) log_->Estimate(MakeEstimateRow(t_s, estimate));
  log_->Control(pending_control_);
  // The counters line every kStatsPeriodS, at a D frame's time, so that events.log
  // comes out the same in every lockstep run.
  // Packets the signed link rejected: one line per report period at most.
  if (std::optional<std::string> report = gs_->RejectReport(t_s)) {
    Event(t_s, EventLevel::kWarn, "gs_link", *report);
  }
  if (!stats_started_ || t_s >= next_stats_t_s_) {
    if (stats_started_) LogStats(t_s);
    stats_started_ = true;
    next_stats_t_s_ = t_s + kStatsPeriodS;
  }
}

// Handles one frame from the board; returns an exit code when the run must end.
std::optional<int> App::HandleFrame(const mk::Frame& frame, double t_s) {
  mk::Message message;
  const mk::DecodeStatus status = mk::Decode(frame, &message);
  if (status != mk::DecodeStatus::kOk) {
    ++undecodable_;
    return std::nullopt;
  }
  std::vector<mk::Message> burst;
  const FcEvent event = session_.OnMessage(message, t_s, &burst);
  switch (event) {
    case FcEvent::kRefused: {
      const std::string why = session_.refusal();
      Event(t_s, EventLevel::kError, "fc_link", "refusing to fly: " + why);
      log_->Flush();
      std::fprintf(stderr, "hexfsw: refusing to fly: %s\n", why.c_str());
      return kExitRefused;
    }
    case FcEvent::kHandshakeDone: {
      const mk::Version& v = session_.version();
      Event(t_s, EventLevel::kInfo, "fc_link",
            "FlightCtrl firmware " + std::to_string(v.sw_major) + "." + std::to_string(v.sw_minor) +
                " protocol " + std::to_string(v.proto_major) + "." + std::to_string(v.proto_minor) +
                ", debug layout recognised; subscribing to D every " +
                std::to_string(config_.serial.debug_interval_10ms) + " x 10.24 ms");
      for (uint8_t error : v.hardware_error) {
        if (error != 0) {
          Event(t_s, EventLevel::kWarn, "fc_link", "board reports hardware error bits");
          break;
        }
      }
      break;
    }
    case FcEvent::kDebug:
      AnswerDebug(std::get<mk::DebugOut>(message), t_s, &burst);
      break;
    case FcEvent::kNone:
      break;
  }
  const bool sent = burst.empty() || SendBurst(burst);
  // The frame's fusion and log rows follow the answer, and are kept when it failed.
  if (event == FcEvent::kDebug) AfterAnswer(t_s);
  if (!sent) return LinkLost(t_s, "cannot write to " + io_->serial_path());
  return std::nullopt;
}

// Reads the serial bytes there are and handles their frames, stamped with the time of
// the read; returns an exit code when the run must end.
std::optional<int> App::ReadAndHandle() {
  uint8_t buffer[4096];
  int64_t t_us = 0;
  const wire::IoResult result = io_->ReadSerial(buffer, sizeof(buffer), &t_us);
  const double t_s = t_us * 1e-6;
  if (result.status == wire::IoStatus::kDisconnected || result.status == wire::IoStatus::kError) {
    return LinkLost(t_s, wire::DescribeIo(result, io_->serial_path()));
  }
  rx_frames_.clear();
  decoder_.Feed(buffer, result.bytes, [&](const mk::Frame& frame) { rx_frames_.push_back(frame); });
  for (const mk::Frame& frame : rx_frames_) {
    if (const std::optional<int> code = HandleFrame(frame, t_s)) return code;
  }
  return std::nullopt;
}

// Waits up to `timeout_ms` for serial bytes; true when there are some. With gs_read
// on arrival, Ground Station packets that arrive meanwhile are read at once, stamped
// with the time they came (time-sync replies need it), and kept for the next D frame.
bool App::WaitForInput(int timeout_ms) {
  const InputWake wake = io_->Wait(timeout_ms, gs_on_arrival_);
  if (wake.gs) gs_->Drain(Now(), &cameras_);
  return wake.serial;
}

int App::Loop() {
  const double t_start_s = Now();
  Event(t_start_s, EventLevel::kInfo, "gs_link",
        gs_on_arrival_ ? "Ground Station packets read on arrival"
                       : "Ground Station packets read at each D frame (lockstep order)");
  Event(t_start_s, EventLevel::kInfo, "fc_link",
        "serial " + io_->serial_path() + " at " + std::to_string(io_->baud()) + " baud; sending v");
  if (!SendBurst(session_.Start(t_start_s))) {
    return LinkLost(t_start_s, "cannot write to " + io_->serial_path());
  }
  while (true) {
    // A replay ends where its record does.
    if (io_->ended()) return kExitOk;
    // Stop on SIGINT, SIGTERM, SIGHUP or SIGQUIT: give control back, flush, exit 0.
    if (const int signal_number = io_->StopSignal(); signal_number != 0) {
      // First what the board sent before the stop (a last `B`), so that the final
      // counters do not depend on when the signal came.
      while (io_->Wait(0, false).serial) {
        if (const std::optional<int> code = ReadAndHandle()) return *code;
      }
      const double t_s = Now();
      SendRelease();
      // The final counters, then the last line: which signal ended the run.
      LogStats(t_s);
      const char* abbrev = sigabbrev_np(signal_number);
      Event(t_s, EventLevel::kInfo, "hexfsw",
            std::string("stopped by signal ") + strsignal(signal_number) + " (SIG" +
                (abbrev ? abbrev : std::to_string(signal_number).c_str()) + "), control released");
      log_->Flush();
      return kExitOk;
    }
    // Read what arrived; the receipt time stamps every frame in it.
    if (WaitForInput(kPollMs)) {
      if (const std::optional<int> code = ReadAndHandle()) return *code;
    }
    if (io_->ended()) return kExitOk;
    // Timeouts, in the configured clock.
    const double t_s = Now();
    if (session_.phase() == FcPhase::kRunning) {
      if (t_s - session_.last_debug_t_s() > config_.failsafe.d_frame_silence_s) {
        return LinkLost(t_s, "no D frame for " + Fixed(t_s - session_.last_debug_t_s(), 3) + " s");
      }
    } else {
      if (session_.StartupTimedOut(t_s)) {
        const std::string why = "no answer from the FlightCtrl on " + io_->serial_path() + " within " +
                                Fixed(config_.serial.startup_timeout_s, 1) + " s";
        Event(t_s, EventLevel::kError, "fc_link", why);
        log_->Flush();
        std::fprintf(stderr, "hexfsw: start-up failed: %s\n", why.c_str());
        return kExitStartup;
      }
      std::vector<mk::Message> retry;
      if (session_.RetryDue(t_s, &retry)) {
        Event(t_s, EventLevel::kWarn, "fc_link", "no answer yet, resending the request");
        if (!SendBurst(retry)) return LinkLost(t_s, "cannot write to " + io_->serial_path());
      }
    }
  }
}

// Prints the effective configuration and records it in the log directory.
void PublishConfig(const FswConfig& config, const std::string& config_path, RunLog* log, double t_s) {
  const std::string text = DumpConfig(config);
  std::printf("# hexfsw effective configuration (from %s)\n%s", config_path.c_str(), text.c_str());
  std::fflush(stdout);
  log->WriteFile("fsw.yaml", text);
  log->Event(t_s, EventLevel::kInfo, "config", "loaded " + config_path);
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) log->Event(t_s, EventLevel::kInfo, "config", line);
}

// The events.log lines of the Ground Station listener, once it listens at `url`.
void LogListening(RunLog* log, double t_s, const std::string& url, bool keyed) {
  log->Event(t_s, EventLevel::kInfo, "gs_link", "listening on " + url);
  if (keyed) {
    log->Event(t_s, EventLevel::kInfo, "gs_link",
               "packets signed with the --gs-key key; unsigned ones are refused");
  } else {
    log->Event(t_s, EventLevel::kWarn, "gs_link",
               "packets unsigned (no --gs-key): any process that reaches the port can send poses");
  }
}

// The inputs.log header (docs/inputs_log.md).
std::vector<wire::InputHeaderEntry> InputsHeader(const FswConfig& config, const std::string& config_path,
                                           const std::string& serial_path, int baud,
                                           const std::string& gs_url, bool keyed, bool gs_on_arrival,
                                           const std::string& clock_spec, int64_t t0_us) {
  return {{"hexfsw_version", kFswVersion},
          {"config_path", config_path},
          {"config", DumpConfig(config)},
          {"serial", serial_path},
          {"baud", std::to_string(baud)},
          {"gs_url", gs_url},
          {"gs_keyed", keyed ? "true" : "false"},
          {"gs_read", gs_on_arrival ? "on_arrival" : "lockstep"},
          {"clock", clock_spec},
          {"t0_us", std::to_string(t0_us)}};
}

// Loads the configuration; nullopt (the message printed) when it is bad input.
std::optional<FswConfig> LoadFswConfig(const FswOptions& options) {
  try {
    return LoadConfig(options.config_path, options.overrides);
  } catch (const ConfigError& e) {
    std::fprintf(stderr, "hexfsw: configuration error: %s\n", e.what());
    return std::nullopt;
  }
}

// Opens the log directory; nullptr (the message printed) when it cannot.
std::unique_ptr<RunLog> OpenLogs(const FswOptions& options, const FswConfig& config) {
  try {
    // A replay's logs are not fsync'd: they can be made again, and it runs fast.
    auto log = std::make_unique<RunLog>(options.log_dir, config.log, options.replay_path.empty());
    log->SetEcho(stderr, EventLevel::kWarn);
    return log;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexfsw: cannot open the logs: %s\n", e.what());
    return nullptr;
  }
}

// `hexfsw --replay`: the loop on the recorded inputs (docs/replay.md).
int RunReplay(const FswOptions& options, const volatile std::sig_atomic_t* stop_signal) {
  const std::optional<FswConfig> loaded = LoadFswConfig(options);
  if (!loaded) return kExitBadInput;
  const FswConfig& config = *loaded;
  std::vector<uint8_t> bytes;
  {
    std::FILE* file = std::fopen(options.replay_path.c_str(), "rb");
    if (!file) {
      std::fprintf(stderr, "hexfsw: --replay %s: %s\n", options.replay_path.c_str(), std::strerror(errno));
      return kExitBadInput;
    }
    uint8_t chunk[1 << 16];
    for (size_t n; (n = std::fread(chunk, 1, sizeof(chunk), file)) > 0;) bytes.insert(bytes.end(), chunk, chunk + n);
    std::fclose(file);
  }
  wire::InputLogReader reader(std::move(bytes));
  if (!reader.ok()) {
    std::fprintf(stderr, "hexfsw: --replay %s: %s\n", options.replay_path.c_str(), reader.error().c_str());
    return kExitBadInput;
  }
  if (reader.HeaderValue("hexfsw_version") != kFswVersion) {
    std::fprintf(stderr, "hexfsw: --replay %s: recorded by hexfsw %s, replayed by %s\n",
                 options.replay_path.c_str(), reader.HeaderValue("hexfsw_version").c_str(), kFswVersion);
  }
  std::unique_ptr<RunLog> log = OpenLogs(options, config);
  if (!log) return kExitStartup;
  auto recorder = std::make_unique<InputRecorder>(log.get());
  const int64_t t0_us = std::atoll(reader.HeaderValue("t0_us").c_str());
  const double t0_s = t0_us * 1e-6;
  const bool keyed = reader.HeaderValue("gs_keyed") == "true";
  const bool gs_on_arrival = reader.HeaderValue("gs_read") == "on_arrival";
  const std::string gs_url = reader.HeaderValue("gs_url");
  LogListening(log.get(), t0_s, gs_url, keyed);
  try {
    PublishConfig(config, options.config_path, log.get(), t0_s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexfsw: cannot write the logs: %s\n", e.what());
    return kExitStartup;
  }
  try {
    auto io = std::make_unique<ReplayIo>(&reader, recorder.get(), stop_signal);
    recorder->Header(t0_us, InputsHeader(config, options.config_path, io->serial_path(), io->baud(), gs_url,
                                         keyed, gs_on_arrival, reader.HeaderValue("clock"), t0_us));
    const ReplayIo* replay_io = io.get();
    auto transport = std::make_unique<RecordedTransport>(io.get(), keyed, gs_url);
    auto gs = std::make_unique<GsClient>(std::move(transport), config.camera, config.gs_link);
    App app(config, std::move(log), std::move(recorder), std::move(gs), std::move(io), gs_on_arrival);
    const int code = app.Run();
    if (reader.truncated()) {
      std::fprintf(stderr,
                   "hexfsw: --replay %s: warning: the file ends inside a record at byte %zu (%zu bytes "
                   "cut short): replayed up to the last whole record\n",
                   options.replay_path.c_str(), reader.truncated_offset(), reader.size() - reader.truncated_offset());
    } else if (replay_io->ended_early()) {
      std::fprintf(stderr,
                   "hexfsw: --replay %s: warning: the record ends before the flight did (hexfsw stopped "
                   "without its last lines): replayed to its end\n",
                   options.replay_path.c_str());
    } else if (code == kExitOk && reader.offset() != reader.size()) {
      std::fprintf(stderr, "hexfsw: --replay %s: warning: the replay ended at byte %zu of %zu\n",
                   options.replay_path.c_str(), reader.offset(), reader.size());
    }
    return code;
  } catch (const ReplayError& e) {
    std::fprintf(stderr, "hexfsw: --replay %s: %s\n", options.replay_path.c_str(), e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexfsw: internal error: %s\n", e.what());
    return kExitInternal;
  }
}

}  // namespace

int RunFlightSoftware(const FswOptions& options, const volatile std::sig_atomic_t* stop_signal) {
  if (!options.replay_path.empty()) return RunReplay(options, stop_signal);
  // Configuration and clock: bad input is exit code 2.
  const std::optional<FswConfig> loaded = LoadFswConfig(options);
  if (!loaded) return kExitBadInput;
  const FswConfig& config = *loaded;
  std::unique_ptr<wire::Clock> clock;
  try {
    clock = wire::MakeClock(options.clock_spec);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "hexfsw: --clock: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexfsw: cannot open the clock: %s\n", e.what());
    return kExitStartup;
  }
  // Devices and files: failures are exit code 3.
  std::unique_ptr<RunLog> log = OpenLogs(options, config);
  if (!log) return kExitStartup;
  auto recorder = std::make_unique<InputRecorder>(log.get());
  const int64_t t0_us = clock->NowUs();
  const double t0_s = t0_us * 1e-6;
  // The link key: a non-loopback listener needs one unless --insecure-gs says otherwise.
  std::optional<wire::gs::SigningKey> key;
  if (!options.gs_key_path.empty()) {
    try {
      key = wire::gs::ReadKeyFile(options.gs_key_path);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "hexfsw: --gs-key: %s\n", e.what());
      return kExitBadInput;
    }
  }
  bool loopback = true;  // a malformed URL is reported by the listener below
  try {
    loopback = wire::ParseLinkUrl(options.gs_url).host.rfind("127.", 0) == 0;
  } catch (const std::invalid_argument&) {
  }
  if (!key && !options.insecure_gs && !loopback) {
    std::fprintf(stderr,
                 "hexfsw: --gs %s listens beyond this computer without a link key: anyone on the "
                 "network could steer the vehicle. Give --gs-key FILE (made by `hexgs keygen FILE`, "
                 "the same file on the Ground Station), or --insecure-gs to accept unsigned "
                 "packets anyway\n",
                 options.gs_url.c_str());
    return kExitBadInput;
  }
  std::unique_ptr<ChannelTransport> transport;
  try {
    transport = std::make_unique<ChannelTransport>(options.gs_url, key ? &*key : nullptr,
                                                   static_cast<uint8_t>(config.gs_link.link_id),
                                                   LinkGuardOf(config.gs_link));
  } catch (const std::invalid_argument& e) {
    log->Event(t0_s, EventLevel::kError, "gs_link", std::string("--gs: ") + e.what());
    std::fprintf(stderr, "hexfsw: --gs: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    log->Event(t0_s, EventLevel::kError, "gs_link", e.what());
    std::fprintf(stderr, "hexfsw: cannot listen for the Ground Station: %s\n", e.what());
    return kExitStartup;
  }
  const std::string gs_url = transport->connect_url();
  std::printf("gs listening on %s\n", gs_url.c_str());
  std::fflush(stdout);
  LogListening(log.get(), t0_s, gs_url, key.has_value());
  try {
    PublishConfig(config, options.config_path, log.get(), t0_s);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexfsw: cannot write the logs: %s\n", e.what());
    return kExitStartup;
  }
  std::unique_ptr<wire::SerialPort> port;
  try {
    port = std::make_unique<wire::SerialPort>(options.serial_device, wire::SerialPortParams{options.baud});
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "hexfsw: --baud: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    log->Event(t0_s, EventLevel::kError, "fc_link", e.what());
    std::fprintf(stderr, "hexfsw: cannot open the serial port: %s\n", e.what());
    return kExitStartup;
  }
  // The flight: every remaining failure is logged before the exit.
  try {
    const auto* sim_clock = dynamic_cast<const wire::SimClockReader*>(clock.get());
    const bool gs_on_arrival =
        config.camera.gs_read == CameraConfig::GsRead::kOnArrival ||
        (config.camera.gs_read == CameraConfig::GsRead::kAuto && sim_clock == nullptr);
    if (sim_clock != nullptr && !gs_on_arrival) transport->UseLockstepByteCount(sim_clock);
    // Everything received from here on is recorded in inputs.log.
    recorder->Header(t0_us, InputsHeader(config, options.config_path, port->path(), port->baud(), gs_url,
                                         key.has_value(), gs_on_arrival, options.clock_spec, t0_us));
    transport->RecordTo(recorder.get());
    auto io = std::make_unique<LiveIo>(std::move(clock), std::move(port), stop_signal, recorder.get());
    io->SetGsFd(transport.get());
    auto gs = std::make_unique<GsClient>(std::move(transport), config.camera, config.gs_link);
    App app(config, std::move(log), std::move(recorder), std::move(gs), std::move(io), gs_on_arrival);
    return app.Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hexfsw: internal error: %s\n", e.what());
    return kExitInternal;
  }
}

}  // namespace hexsim::fsw

// Test helper: the simulator side of a software-in-the-loop run for testing the real
// hexfsw binary: physics (sim::World), the FlightCtrl emulator on a pty, optionally the
// Ground Station emulator on a loopback socket, and the sim clock, stepped in lockstep
// with the hexfsw child process by the rules of docs/lockstep.md.
#pragma once

#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "bridge/flightctrl/flightctrl_emulator.h"
#include "bridge/groundstation/gs_emulator.h"
#include "bridge/wire/clock.h"
#include "bridge/wire/gs_stream.h"
#include "bridge/wire/mk_debug_layout.h"
#include "bridge/wire/pty.h"
#include "bridge/wire/socket.h"
#include "sim/app/child_process.h"
#include "sim/model_params.h"
#include "sim/world.h"
#include "test/scratch_dir.h"
#include "test/timeout_scale.h"

namespace hexsim::fsw::testing {

namespace mk = wire::mk;

inline constexpr int kAnswerTimeoutMs = 10000 * HEXSIM_TIMEOUT_SCALE;  // wall clock; generous for a loaded machine

/// Returns the whole file at `path` ("" when missing).
inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

/// The exit code of a child that exited, 128 + the signal for one a signal ended (the
/// shell's convention).
inline int ExitStatus(const app::ChildExit& exit) { return exit.exited ? exit.code : 128 + exit.signal; }

/// Returns the number of lines of `text`.
inline size_t CountLines(const std::string& text) {
  size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

/// The simulator side of a software-in-the-loop run, stepped in lockstep with hexfsw.
class LockstepRig {
 public:
  /// Loads the room, puts the vehicle on the floor at the origin, and builds the board
  /// with `rc` (by default never armed) and noise-free sensors.
  explicit LockstepRig(const flightctrl::RcScript& rc = DisarmedScript())
      : dir_(scratch::NewDir("hexfsw_lockstep")), clock_(dir_ + "/clock") {
    world_ = sim::World::Load(sim::DefaultRoomModelPath());
    world_->ResetOnFloor(0.0, 0.0, 0.0);
    emulator_ = std::make_unique<flightctrl::FlightCtrlEmulator>(
        flightctrl::FlightCtrlParams{}, flightctrl::NoiseFreeImuParams(), rc, 7);
    clock_.Publish(0);
  }

  /// A script that never arms the board.
  static flightctrl::RcScript DisarmedScript() {
    flightctrl::RcScript rc;
    rc.arm_time_s = std::numeric_limits<double>::infinity();
    return rc;
  }

  /// Starts hexfsw on the pty slave with the sim clock and the default config plus
  /// `overrides` (--set); when `with_ground_station`, connects a Ground Station emulator.
  void StartHexfsw(const std::vector<std::string>& overrides = {}, bool with_ground_station = false) {
    std::vector<std::string> argv = {
        std::string(HEXSIM_BIN_DIR) + "/hexfsw", "--serial", pty_.slave_path(), "--gs",
        "tcp://127.0.0.1:0", "--config", std::string(HEXSIM_SOURCE_DIR) + "/fsw/config/default.yaml",
        "--log", log_dir(), "--clock", "sim:" + dir_ + "/clock"};
    for (const std::string& o : overrides) {
      argv.push_back("--set");
      argv.push_back(o);
    }
    child_ = std::make_unique<app::ChildProcess>(argv, dir_ + "/hexfsw.stdout", dir_ + "/hexfsw.stderr");
    if (!with_ground_station) return;
    const std::string url = WaitForFswStdout("gs listening on ", kAnswerTimeoutMs).value_or("");
    gs_ = std::make_unique<groundstation::GroundStationEmulator>();
    gs_link_ = std::make_unique<wire::gs::PacketChannel>(wire::ConnectLink(url));
    gs_link_->link().WaitConnected(kAnswerTimeoutMs);
  }

  /// Waits up to `timeout_ms` (wall clock) for a line of hexfsw's stdout that contains
  /// `text` and returns the rest of that line after it; nullopt on timeout or when
  /// hexfsw ended without printing it.
  std::optional<std::string> WaitForFswStdout(const std::string& text, int timeout_ms) {
    for (int waited_ms = 0;; waited_ms += 5) {
      // Whether it still runs is asked before the file is read, so that nothing it
      // printed before it ended is missed.
      app::ChildExit exit;
      const bool ended = child_->Poll(&exit);
      std::istringstream lines(FswStdout());
      for (std::string line; std::getline(lines, line) && !lines.eof();) {
        const size_t at = line.find(text);
        if (at != std::string::npos) return line.substr(at + text.size());
      }
      if (ended || waited_ms >= timeout_ms) return std::nullopt;
      usleep(5000);
    }
  }

  /// Waits up to `timeout_ms` (wall clock) for hexfsw to end and returns its ExitStatus,
  /// or -1 when it still runs.
  int WaitHexfswExit(int timeout_ms) {
    app::ChildExit exit;
    return child_->Wait(timeout_ms * 1e-3, &exit) ? ExitStatus(exit) : -1;
  }

  /// Sends hexfsw SIGTERM and returns its ExitStatus (SIGKILL ends it after
  /// kAnswerTimeoutMs, and the status then says so).
  int StopHexfsw() { return ExitStatus(child_->Terminate(SIGTERM, kAnswerTimeoutMs * 1e-3)); }

  /// Sends hexfsw `signal_number` (it keeps running or ends as that signal makes it).
  void SignalHexfsw(int signal_number) { ::kill(child_->pid(), signal_number); }

  /// Hands the board what hexfsw wrote after the last step (a release frame on its way
  /// out), waiting up to `timeout_ms` for the first bytes, then steps physics for
  /// 0.05 s (sending hexfsw nothing) so that the board takes them.
  void DeliverRemainingBytes(int timeout_ms) {
    uint8_t buffer[1024];
    while (pty_.WaitMasterReadable(timeout_ms)) {
      const wire::IoResult r = pty_.ReadMaster(buffer, sizeof(buffer));
      if (r.status != wire::IoStatus::kOk || r.bytes == 0) break;
      emulator_->OnRxBytes(buffer, r.bytes, world_->time_s());
      timeout_ms = 0;
    }
    const double t_end_s = world_->time_s() + 0.05;
    while (world_->time_s() < t_end_s) {
      emulator_->BeforePhysicsStep(*world_);
      world_->Step();
      emulator_->AfterPhysicsStep(*world_);
    }
  }

  /// The directory hexfsw logs to (--log): DIR/log unless set before StartHexfsw().
  std::string log_dir() const { return log_dir_.empty() ? dir_ + "/log" : log_dir_; }
  /// Makes hexfsw log to `path` (for example a small file system of the test's own).
  void SetLogDir(const std::string& path) { log_dir_ = path; }

  /// The sim time of the last step.
  double time_s() const { return world_->time_s(); }

  /// What hexfsw printed so far.
  std::string FswStdout() const { return ReadFile(dir_ + "/hexfsw.stdout"); }
  std::string FswStderr() const { return ReadFile(dir_ + "/hexfsw.stderr"); }

  /// Rewrites the board's `A` answer for `index` to carry `label` instead.
  void CorruptLabel(uint8_t index, const std::string& label) { bad_label_ = {index, label}; }

  /// Rule 3: at time 0 the simulator waits for hexfsw's first frame.
  bool WaitFirstFrame() {
    if (!ReadUntil([&] { return emulator_->rx_counters().framing.frames_ok > 0; })) return false;
    pty_.CloseSlave();  // from now on hexfsw's exit shows as a hang-up on the master
    return true;
  }

  /// Steps physics to `t_end_s`, delivering due frames and packets and waiting for each
  /// answer. Returns false when hexfsw stopped answering (the reason is in `failure`).
  bool RunUntil(double t_end_s) {
    while (world_->time_s() < t_end_s - 1e-9) {
      emulator_->BeforePhysicsStep(*world_);
      world_->Step();
      emulator_->AfterPhysicsStep(*world_);
      const double t_s = world_->time_s();
      const int64_t t_us = static_cast<int64_t>(std::llround(t_s * 1e6));
      if (gs_) {
        // MoCap at 200 Hz; Ground Station packets at their delivery time.
        if (t_us % 5000 == 0) gs_->OnCortexTruth(world_->Truth());
        std::vector<uint8_t> packet;
        while (gs_->PopDue(t_s, &packet)) {
          clock_.Publish(t_us);
          gs_link_->SendBytes(packet.data(), packet.size());
        }
      }
      flightctrl::TxFrame frame;
      while (emulator_->PopDueTx(t_s, &frame)) {
        // Rule 1: publish the delivery instant, then write the bytes.
        clock_.Publish(t_us);
        const mk::EncodedFrame bytes = MaybeCorrupt(frame);
        if (pty_.WriteAllMaster(bytes.data(), bytes.size, 2000).status != wire::IoStatus::kOk) {
          failure = "cannot write to the pty";
          return false;
        }
        if (frame.command == 'D') ++debug_delivered;
        // Rule 2: do not step until the answer has arrived.
        if (frame.expects_answer && !ReadUntil([&] { return !emulator_->awaiting_answer(); }, t_s)) {
          failure = "no answer to '" + std::string(1, frame.command) + "' at t = " + std::to_string(t_s);
          return false;
        }
        // Rule 4: what hexfsw sent the Ground Station before its `b` is there now.
        if (gs_) DrainVehicleBytes(t_s);
      }
    }
    return true;
  }

  /// The vehicle's truth now.
  sim::TruthState Truth() const { return world_->Truth(); }

  flightctrl::FlightCtrlEmulator& emulator() { return *emulator_; }
  groundstation::GroundStationEmulator* ground_station() { return gs_.get(); }
  wire::PtyPair& pty() { return pty_; }
  const std::string& dir() const { return dir_; }

  int debug_delivered = 0;
  std::string failure;

 private:
  // Reads what hexfsw writes and hands it to the board at sim time `t_s` until `done()`.
  template <class Done>
  bool ReadUntil(Done done, double t_s = 0.0) {
    uint8_t buffer[1024];
    while (!done()) {
      if (!pty_.WaitMasterReadable(kAnswerTimeoutMs)) return false;
      const wire::IoResult r = pty_.ReadMaster(buffer, sizeof(buffer));
      if (r.status == wire::IoStatus::kDisconnected || r.status == wire::IoStatus::kError) return false;
      emulator_->OnRxBytes(buffer, r.bytes, t_s);
    }
    return true;
  }

  void DrainVehicleBytes(double t_s) {
    gs_link_->Service(t_s);
    uint8_t buffer[4096];
    for (size_t n; (n = gs_link_->link().Receive(buffer, sizeof(buffer))) > 0;) {
      gs_->OnVehicleBytes(buffer, n, t_s);
    }
  }

  mk::EncodedFrame MaybeCorrupt(const flightctrl::TxFrame& frame) const {
    if (!bad_label_ || frame.command != 'A') return frame.frame;
    mk::FrameDecoder decoder;
    mk::Label label;
    decoder.Push(frame.frame.data(), frame.frame.size);
    if (!decoder.has_frame() || !mk::DecodeAs(decoder.frame(), &label) || label.index != bad_label_->first) {
      return frame.frame;
    }
    return mk::Encode(mk::MakeLabel(label.index, bad_label_->second));
  }

  std::string dir_;
  std::string log_dir_;  // --log when set
  wire::SimClockWriter clock_;
  wire::PtyPair pty_;
  std::unique_ptr<sim::World> world_;
  std::unique_ptr<flightctrl::FlightCtrlEmulator> emulator_;
  std::unique_ptr<app::ChildProcess> child_;
  std::unique_ptr<groundstation::GroundStationEmulator> gs_;
  std::unique_ptr<wire::gs::PacketChannel> gs_link_;
  std::optional<std::pair<uint8_t, std::string>> bad_label_;
};

}  // namespace hexsim::fsw::testing

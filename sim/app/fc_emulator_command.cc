#include "sim/app/fc_emulator_command.h"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <deque>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "bridge/flightctrl/flightctrl_emulator.h"
#include "bridge/flightctrl/flightctrl_link.h"
#include "bridge/hexgs/mocap_pose.h"
#include "bridge/wire/clock.h"
#include "bridge/wire/socket.h"
#include "sim/model_params.h"
#include "sim/vehicle_params.h"
#include "sim/world.h"

namespace hexsim::app {
namespace {

volatile std::sig_atomic_t g_stop = 0;

void OnStopSignal(int) { g_stop = 1; }

// Answer latency of the PC: each `D` queued must be answered by one `b` (the lockstep
// rule, docs/lockstep.md); the k-th `b` taken answers the k-th `D`.
class AnswerDeadlines {
 public:
  explicit AnswerDeadlines(double deadline_s) : deadline_s_(deadline_s) {}

  // Called after every physics step with the board's counters at `t_s`.
  void Update(const flightctrl::FlightCtrlEmulator& emu, double t_s) {
    for (; debug_seen_ < emu.tx_counters().debug_out; ++debug_seen_) queued_s_.push_back(t_s);
    for (; answers_seen_ < emu.rx_counters().extern_control; ++answers_seen_) {
      if (queued_s_.empty()) continue;  // a `b` not answering a `D` (none in force)
      const double latency_s = t_s - queued_s_.front();
      queued_s_.pop_front();
      ++answered_;
      sum_s_ += latency_s;
      max_s_ = std::max(max_s_, latency_s);
      if (latency_s > deadline_s_) ++late_;
    }
  }

  // Deadlines missed so far, including `D` frames still unanswered past the deadline.
  uint64_t late(double t_s) const {
    uint64_t n = late_;
    for (double q : queued_s_) n += t_s - q > deadline_s_ ? 1 : 0;
    return n;
  }
  double mean_ms() const { return answered_ > 0 ? 1e3 * sum_s_ / answered_ : 0.0; }
  double max_ms() const { return 1e3 * max_s_; }

 private:
  double deadline_s_;
  uint64_t debug_seen_ = 0;
  uint64_t answers_seen_ = 0;
  uint64_t answered_ = 0;
  uint64_t late_ = 0;
  double sum_s_ = 0.0;
  double max_s_ = 0.0;
  std::deque<double> queued_s_;
};

// One status line: sim time, arming, external control, the link counters, the answer
// latency and the MoCap frames sent.
void PrintStatus(const flightctrl::FlightCtrlEmulator& emu, const flightctrl::FlightCtrlLink& link,
                 const AnswerDeadlines& answers, uint64_t mocap_sent, double lag_s) {
  const flightctrl::FlightCtrlRxCounters& rx = emu.rx_counters();
  std::fprintf(stderr,
               "t=%.1f s armed=%d external=%d gas=%.0f D=%llu rx_frames=%llu rejected=%llu tx_dropped=%llu "
               "answer_ms=%.1f/%.1f late=%llu mocap=%llu lag=%.3f s\n",
               emu.now_s(), emu.armed() ? 1 : 0, emu.external_control_active() ? 1 : 0,
               emu.inner_loop().gas_in_use_unit(), static_cast<unsigned long long>(emu.tx_counters().debug_out),
               static_cast<unsigned long long>(rx.framing.frames_ok),
               static_cast<unsigned long long>(rx.rejected()),
               static_cast<unsigned long long>(link.counters().tx_dropped), answers.mean_ms(), answers.max_ms(),
               static_cast<unsigned long long>(answers.late(emu.now_s())),
               static_cast<unsigned long long>(mocap_sent), lag_s);
}

// The room's MoCap system: one pose datagram per frame, in the room's native frame.
class MocapStream {
 public:
  MocapStream(const std::string& url, double rate_hz, const std::string& record_path)
      : link_(wire::ConnectLink(url)), period_s_(1.0 / rate_hz) {
    if (!record_path.empty()) record_ = std::make_unique<hexgs::PoseCsvWriter>(record_path);
  }

  // Sends the frames due by the world's time (the first at t = 0).
  void Update(const sim::World& world) {
    if (world.time_s() + 1e-9 < next_s_) return;
    next_s_ += period_s_;
    const sim::TruthState truth = world.Truth();
    hexgs::MocapPose pose;
    pose.sequence = ++sequence_;
    pose.t_source_s = truth.t_s;
    pose.p_mocap_m = truth.p_world_m;
    pose.q_mocap_body = truth.q_world_flu;
    const std::string datagram = hexgs::FormatPoseDatagram(pose);
    if (link_->Send(reinterpret_cast<const uint8_t*>(datagram.data()), datagram.size())) ++sent_;
    if (record_) record_->Write(pose);
  }

  uint64_t sent() const { return sent_; }
  // Flushes the record. One that cannot be written is said once; the stream goes on.
  void Flush() {
    if (!record_) return;
    record_->Flush();
    if (!record_->error().empty() && !record_failed_) {
      std::cerr << "hexsim fc-emulator: " << record_->error() << "; the stream goes on without the record\n";
      record_failed_ = true;
    }
  }
  // Flushes and closes the record; true when all of it was written.
  bool CloseRecord() {
    if (record_) record_->Close();
    Flush();
    return !record_failed_;
  }

 private:
  std::unique_ptr<wire::PacketLink> link_;
  std::unique_ptr<hexgs::PoseCsvWriter> record_;
  double period_s_;
  double next_s_ = 0.0;
  uint64_t sequence_ = 0;
  uint64_t sent_ = 0;
  bool record_failed_ = false;
};

}  // namespace

void AddFcEmulatorOptions(CLI::App* cmd, FcEmulatorOptions* o) {
  CLI::Option* pty = cmd->add_flag("--pty", o->pty, "Create a pty and print its slave path");
  CLI::Option* dev = cmd->add_option("--device", o->device_path, "Serve this serial device instead");
  pty->excludes(dev);
  dev->excludes(pty);
  cmd->add_option("--model", o->model_path, "Room model (default: models/mocap_room.xml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--baud", o->baud, "Serial rate")->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the IMU noise")->capture_default_str();
  cmd->add_option("--duration", o->duration_s, "Stop after this much time [s]; 0 = until Ctrl-C")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--arm-time", o->arm_time_s, "RC: start the motors at this time [s]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--throttle", o->throttle_unit, "RC: throttle stick [motor units]")
      ->check(CLI::Range(0.0, 255.0))
      ->capture_default_str();
  cmd->add_flag("--external-switch-off", o->external_switch_off, "RC: external-control switch off");
  cmd->add_flag("--noise-free", o->noise_free, "IMU without noise, biases, vibration or quantisation");
  cmd->add_option("--clock", o->clock_path, "Also publish sim time to this sim-clock file");
  cmd->add_option("--status-interval", o->status_interval_s, "Print a status line this often [s]; 0 = never")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--mocap-url", o->mocap_url, "Also send the room's MoCap pose stream to this udp:// URL");
  cmd->add_option("--mocap-rate", o->mocap_rate_hz, "MoCap frame rate of the pose stream [Hz]")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  cmd->add_option("--mocap-record", o->mocap_record_path, "Also record the pose stream to this pose CSV");
  cmd->add_option("--answer-deadline", o->answer_deadline_s,
                  "A b answering a D later than this counts as a missed deadline [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->callback([o]() {
    if (!o->pty && o->device_path.empty()) {
      throw CLI::ValidationError("--pty/--device", "fc-emulator needs --pty or --device PATH");
    }
  });
}

CLI::App* SetupFcEmulator(CLI::App& app, FcEmulatorOptions* o) {
  CLI::App* cmd = app.add_subcommand(
      "fc-emulator", "Run the emulated FlightCtrl board in real time on a pty or a serial device");
  AddFcEmulatorOptions(cmd, o);
  return cmd;
}

int RunFcEmulator(const FcEmulatorOptions& o) {
  // Board, physics and port; any bad input ends here with exit code 2.
  std::unique_ptr<sim::World> world;
  std::unique_ptr<flightctrl::FlightCtrlEmulator> emu;
  std::unique_ptr<wire::SimClockWriter> clock;
  std::unique_ptr<flightctrl::FlightCtrlLink> link;
  std::unique_ptr<MocapStream> mocap;
  try {
    world = sim::World::Load(o.model_path.empty() ? sim::DefaultRoomModelPath() : o.model_path);
    world->ResetOnFloor(0.0, 0.0, 0.0);
    flightctrl::FlightCtrlParams params;
    params.baud = o.baud;
    params.gas_min_unit = world->params().motor_min;
    params.gas_max_unit = world->params().motor_max;
    params.gravity_m_s2 = world->gravity_m_s2();
    flightctrl::RcScript rc;
    rc.arm_time_s = o.arm_time_s;
    rc.throttle_unit = o.throttle_unit;
    rc.external_switch_on = !o.external_switch_off;
    const flightctrl::ImuParams imu = o.noise_free ? flightctrl::NoiseFreeImuParams() : flightctrl::ImuParams{};
    emu = std::make_unique<flightctrl::FlightCtrlEmulator>(params, imu, rc, o.seed);
    if (!o.clock_path.empty()) clock = std::make_unique<wire::SimClockWriter>(o.clock_path);
    link = o.pty ? flightctrl::FlightCtrlLink::CreatePty(emu.get(), clock.get())
                 : flightctrl::FlightCtrlLink::OpenDevice(emu.get(), o.device_path, clock.get());
    if (!o.mocap_url.empty()) mocap = std::make_unique<MocapStream>(o.mocap_url, o.mocap_rate_hz, o.mocap_record_path);
  } catch (const std::exception& e) {
    std::cerr << "hexsim fc-emulator: " << e.what() << "\n";
    return 2;
  }
  std::printf("%s: %s\n", o.pty ? "pty" : "device", link->device_path().c_str());
  if (mocap) std::printf("mocap: %s\n", o.mocap_url.c_str());
  std::fflush(stdout);

  g_stop = 0;
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);

  // Real-time loop: step the physics up to the wall clock, serve the port in between.
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = Clock::now();
  const double dt_s = world->timestep_s();
  double next_status_s = o.status_interval_s;
  AnswerDeadlines answers(o.answer_deadline_s);
  const auto mocap_sent = [&]() { return mocap ? mocap->sent() : 0; };
  int exit_code = 0;
  while (!g_stop) {
    const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    const double target_s = o.duration_s > 0.0 ? std::min(wall_s, o.duration_s) : wall_s;
    while (world->time_s() + dt_s <= target_s + 1e-12) {
      emu->BeforePhysicsStep(*world);
      world->Step();
      emu->AfterPhysicsStep(*world);
      answers.Update(*emu, world->time_s());
      if (mocap) mocap->Update(*world);
      const flightctrl::LinkStatus tx = link->Transmit(world->time_s());
      if (tx != flightctrl::LinkStatus::kOk && !o.pty) {
        std::cerr << "hexsim fc-emulator: " << link->last_error() << "\n";
        return 1;
      }
    }
    const flightctrl::LinkStatus rx = link->Receive(world->time_s());
    if (rx != flightctrl::LinkStatus::kOk && !o.pty) {
      std::cerr << "hexsim fc-emulator: " << link->last_error() << "\n";
      exit_code = 1;
      break;
    }
    if (o.status_interval_s > 0.0 && world->time_s() >= next_status_s) {
      PrintStatus(*emu, *link, answers, mocap_sent(), wall_s - world->time_s());
      next_status_s += o.status_interval_s;
      if (mocap) mocap->Flush();
    }
    if (o.duration_s > 0.0 && world->time_s() + dt_s > o.duration_s + 1e-12) break;
    // Sleep until the next step is due or bytes arrive.
    const double ahead_s = world->time_s() + dt_s -
                           std::chrono::duration<double>(Clock::now() - t0).count();
    if (ahead_s > 0.0) link->WaitReadable(static_cast<int>(ahead_s * 1000.0) + 1);
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (mocap && !mocap->CloseRecord() && exit_code == 0) exit_code = 4;
  PrintStatus(*emu, *link, answers, mocap_sent(), 0.0);
  return exit_code;
}

}  // namespace hexsim::app

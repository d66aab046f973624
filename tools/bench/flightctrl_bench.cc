// FlightCtrl emulator benchmark: the cost of one IMU frame - the sensor model, building
// and encoding the `D` frame, and writing it to a real pty - plus its parts and one
// inner-loop cycle. The goal figure (per_imu_frame_us < 5) is taken as the board runs
// in lockstep: a client process waits for each D and answers it, and the answer is read
// outside the timing. The same frames drained by the writing thread itself are printed
// for comparison. Prints figures as key=value.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <vector>

#include "bridge/flightctrl/flightctrl_emulator.h"
#include "bridge/flightctrl/flightctrl_link.h"
#include "bridge/wire/mk_messages.h"
#include "bridge/wire/pty_answerer.h"
#include "bridge/wire/serial_port.h"

namespace {

using Clock = std::chrono::steady_clock;
using hexsim::flightctrl::FlightCtrlEmulator;
using hexsim::flightctrl::FlightCtrlLink;
using hexsim::flightctrl::FlightCtrlParams;
using hexsim::flightctrl::ImuModel;
using hexsim::flightctrl::ImuParams;
using hexsim::flightctrl::ImuTruth;
using hexsim::flightctrl::InnerLoop;
using hexsim::flightctrl::RcScript;
using hexsim::flightctrl::StickSetpoint;
namespace mk = hexsim::wire::mk;

// Results are stored here so that the timed loops are not optimised away.
volatile double g_sink = 0.0;

double Ns(Clock::duration d) { return std::chrono::duration<double, std::nano>(d).count(); }

// Hover-like truth with motors running (so the vibration model is exercised).
ImuTruth HoverTruth() {
  ImuTruth t;
  t.w_frd_rad_s = Eigen::Vector3d(0.01, -0.02, 0.005);
  t.f_frd_m_s2 = Eigen::Vector3d(0.05, -0.03, -9.81);
  t.omega_unit.fill(138.7);
  t.battery_V = 14.8;
  return t;
}

// How the client side of the pty is drained while frames are timed.
enum class ClientPattern {
  kAnsweringProcess,  // another process waits for each D and answers it (lockstep, hexfsw)
  kSameThreadDrain,   // the benchmark thread reads the slave right after each write
};

struct FrameCost {
  double frame_us = 0.0;  // Sense + Transmit per frame
  double board_us = 0.0;  // the part before the write
  double write_ns = 0.0;  // the write(2)
  uint64_t written = 0, dropped = 0;
};

// Sense (IMU sample, D due -> build, encode, queue) then Transmit (pop, write) for
// `frames` IMU frames of a board on a real pty, timing only those two calls. A D is
// requested every 10.24 ms and the board is sensed every 17 ms of sim time, so each
// Sense sends one D on an idle line.
FrameCost MeasureFrames(const RcScript& rc, const ImuTruth& truth, int frames, ClientPattern pattern) {
  FlightCtrlEmulator board(FlightCtrlParams{}, ImuParams{}, rc, 2);
  std::unique_ptr<FlightCtrlLink> link = FlightCtrlLink::CreatePty(&board);
  const mk::EncodedFrame request = mk::Encode(mk::DebugRequest{1}, mk::kFcAddress);
  const mk::EncodedFrame answer = mk::Encode(mk::ExternControl{}, mk::kFcAddress);  // Frame 0: no B
  std::unique_ptr<hexsim::wire::PtyAnswerer> answerer;
  std::unique_ptr<hexsim::wire::SerialPort> client;
  if (pattern == ClientPattern::kAnsweringProcess) {
    // Another process waits for each whole D frame and answers it with one ExternControl.
    answerer = std::make_unique<hexsim::wire::PtyAnswerer>(
        link->device_path(), 94, std::vector<uint8_t>(answer.data(), answer.data() + answer.size), frames);
  } else {
    client = std::make_unique<hexsim::wire::SerialPort>(link->device_path());
  }
  std::vector<uint8_t> drain(4096);
  FrameCost cost;
  double frame_ns_total = 0.0, write_ns_total = 0.0;
  for (int i = 0; i < frames; ++i) {
    const double t = 0.017 * (i + 1);
    if (i % 100 == 0) board.OnRxBytes(request.data(), request.size, t - 0.016);  // renew the subscription
    board.Control(t);
    const Clock::time_point f0 = Clock::now();
    board.Sense(t, truth);
    const Clock::time_point f1 = Clock::now();
    link->Transmit(t + 0.0164);
    const Clock::time_point f2 = Clock::now();
    frame_ns_total += Ns(f2 - f0);
    write_ns_total += Ns(f2 - f1);
    if (pattern == ClientPattern::kAnsweringProcess) {
      // Wait for the answer (not timed), as the lockstep runner does.
      while (link->counters().rx_bytes < static_cast<uint64_t>(answer.size) * (i + 1)) {
        if (!link->WaitReadable(2000)) {
          std::fprintf(stderr, "flightctrl_bench: the client did not answer frame %d\n", i);
          std::exit(1);
        }
        link->Receive(t + 0.0165);
      }
    } else {
      while (client->Read(drain.data(), drain.size()).bytes > 0) {
      }
    }
  }
  if (answerer && !answerer->Finish()) {
    std::fprintf(stderr, "flightctrl_bench: the answering process failed\n");
    std::exit(1);
  }
  cost.frame_us = frame_ns_total / frames / 1000.0;
  cost.write_ns = write_ns_total / frames;
  cost.board_us = (frame_ns_total - write_ns_total) / frames / 1000.0;
  cost.written = link->counters().tx_frames;
  cost.dropped = link->counters().tx_dropped;
  return cost;
}

}  // namespace

int main() {
  const int kFrames = 20000;
  const ImuTruth truth = HoverTruth();

  // Sensor model alone, per sample.
  ImuModel imu(ImuParams{}, 1);
  const Clock::time_point a0 = Clock::now();
  double sink = 0.0;
  for (int i = 0; i < kFrames * 10; ++i) {
    sink += imu.Update(truth.w_frd_rad_s, truth.f_frd_m_s2, truth.omega_unit, 0.001).f_frd_m_s2.z();
  }
  const double imu_update_ns = Ns(Clock::now() - a0) / (kFrames * 10);

  // Inner loop alone, per cycle.
  InnerLoop loop(FlightCtrlParams{});
  StickSetpoint sp;
  sp.gas_unit = 139.0;
  const Clock::time_point l0 = Clock::now();
  for (int i = 0; i < kFrames * 10; ++i) sink += loop.Step(imu.reading(), sp, true, 0.002048)[0];
  const double loop_step_ns = Ns(Clock::now() - l0) / (kFrames * 10);

  // D frame build + encode alone.
  RcScript rc;
  rc.arm_time_s = 0.0;
  FlightCtrlEmulator emu(FlightCtrlParams{}, ImuParams{}, rc, 1);
  const Clock::time_point e0 = Clock::now();
  size_t bytes = 0;
  for (int i = 0; i < kFrames * 10; ++i) bytes += mk::Encode(emu.MakeDebugOut(), mk::kFcAddress).size;
  const double encode_ns = Ns(Clock::now() - e0) / (kFrames * 10);

  // Whole IMU frame through a real pty, in the two ways a client can drain it.
  const FrameCost lockstep = MeasureFrames(rc, truth, kFrames, ClientPattern::kAnsweringProcess);
  const FrameCost same_thread = MeasureFrames(rc, truth, kFrames, ClientPattern::kSameThreadDrain);
  std::printf("imu_update_ns=%.1f\n", imu_update_ns);
  std::printf("inner_loop_step_ns=%.1f\n", loop_step_ns);
  std::printf("d_frame_build_encode_ns=%.1f\n", encode_ns);
  std::printf("board_part_us=%.3f (sensor model + build + encode + queue + pop)\n", lockstep.board_us);
  std::printf("pty_write_ns=%.1f (the write(2) to the pty master, kernel time)\n", lockstep.write_ns);
  std::printf("per_imu_frame_us=%.3f (goal < 5; sensor model + build + encode + queue + write; "
              "a client process answers every D, as hexfsw does in lockstep)\n",
              lockstep.frame_us);
  std::printf("per_imu_frame_us_same_thread_drain=%.3f (pty_write_ns=%.1f; the client is drained by "
              "the writing thread right after each write, racing the kernel's pty worker)\n",
              same_thread.frame_us, same_thread.write_ns);
  std::printf("frames_written=%llu of %d, dropped=%llu\n",
              static_cast<unsigned long long>(lockstep.written), kFrames,
              static_cast<unsigned long long>(lockstep.dropped));
  g_sink = sink + static_cast<double>(bytes);
  return 0;
}

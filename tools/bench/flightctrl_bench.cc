// FlightCtrl emulator benchmark: the cost of one IMU frame - the sensor model, building
// and encoding the `D` frame, and writing it to a real pty (the client side drains it,
// outside the timing) - plus its parts and one inner-loop cycle. Prints figures as
// key=value; the goal for per_imu_frame_us is < 5.
#include <chrono>
#include <cstdio>
#include <memory>
#include <vector>

#include "bridge/flightctrl/flightctrl_emulator.h"
#include "bridge/flightctrl/flightctrl_link.h"
#include "bridge/wire/mk_messages.h"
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
  return t;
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

  // Whole IMU frame through a real pty: Sense (IMU sample, D due -> build, encode,
  // queue), then Transmit (pop, write). A D is requested every 10.24 ms and the
  // board is sensed every 17 ms of sim time, so each Sense sends one D on an idle line.
  FlightCtrlEmulator board(FlightCtrlParams{}, ImuParams{}, rc, 2);
  std::unique_ptr<FlightCtrlLink> link = FlightCtrlLink::CreatePty(&board);
  hexsim::wire::SerialPort client(link->device_path());
  const mk::EncodedFrame request = mk::Encode(mk::DebugRequest{1}, mk::kFcAddress);
  std::vector<uint8_t> drain(4096);
  double frame_ns_total = 0.0, write_ns_total = 0.0;
  int frames = 0;
  for (int i = 0; i < kFrames; ++i) {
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
    // Drain the client side (not timed).
    while (client.Read(drain.data(), drain.size()).bytes > 0) {
    }
    ++frames;
  }
  const uint64_t sent = link->counters().tx_frames;
  std::printf("imu_update_ns=%.1f\n", imu_update_ns);
  std::printf("inner_loop_step_ns=%.1f\n", loop_step_ns);
  std::printf("d_frame_build_encode_ns=%.1f\n", encode_ns);
  std::printf("board_part_us=%.3f (sensor model + build + encode + queue + pop)\n",
              (frame_ns_total - write_ns_total) / frames / 1000.0);
  std::printf("pty_write_ns=%.1f (the write(2) to the pty master, kernel time)\n", write_ns_total / frames);
  std::printf("per_imu_frame_us=%.3f (goal < 5; sensor model + build + encode + queue + write)\n",
              frame_ns_total / frames / 1000.0);
  std::printf("frames_written=%llu of %d, dropped=%llu\n", static_cast<unsigned long long>(sent), frames,
              static_cast<unsigned long long>(link->counters().tx_dropped));
  g_sink = sink + static_cast<double>(bytes);
  return 0;
}

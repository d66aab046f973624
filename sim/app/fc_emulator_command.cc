#include "sim/app/fc_emulator_command.h"

#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "bridge/flightctrl/flightctrl_emulator.h"
#include "bridge/flightctrl/flightctrl_link.h"
#include "bridge/wire/clock.h"
#include "sim/model_params.h"
#include "sim/vehicle_params.h"
#include "sim/world.h"

namespace hexsim::app {
namespace {

volatile std::sig_atomic_t g_stop = 0;

void OnStopSignal(int) { g_stop = 1; }

// One status line: sim time, arming, external control and the link counters.
void PrintStatus(const flightctrl::FlightCtrlEmulator& emu, const flightctrl::FlightCtrlLink& link,
                 double lag_s) {
  const flightctrl::FlightCtrlRxCounters& rx = emu.rx_counters();
  std::fprintf(stderr,
               "t=%.1f s armed=%d external=%d gas=%.0f D=%llu rx_frames=%llu rejected=%llu tx_dropped=%llu "
               "lag=%.3f s\n",
               emu.now_s(), emu.armed() ? 1 : 0, emu.external_control_active() ? 1 : 0,
               emu.inner_loop().gas_in_use_unit(), static_cast<unsigned long long>(emu.tx_counters().debug_out),
               static_cast<unsigned long long>(rx.framing.frames_ok),
               static_cast<unsigned long long>(rx.rejected()),
               static_cast<unsigned long long>(link.counters().tx_dropped), lag_s);
}

}  // namespace

CLI::App* SetupFcEmulator(CLI::App& app, FcEmulatorOptions* o) {
  CLI::App* cmd = app.add_subcommand(
      "fc-emulator", "Run the emulated FlightCtrl board in real time on a pty or a serial device");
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
  cmd->callback([o]() {
    if (!o->pty && o->device_path.empty()) {
      throw CLI::ValidationError("--pty/--device", "fc-emulator needs --pty or --device PATH");
    }
  });
  return cmd;
}

int RunFcEmulator(const FcEmulatorOptions& o) {
  // Board, physics and port; any bad input ends here with exit code 2.
  std::unique_ptr<sim::World> world;
  std::unique_ptr<flightctrl::FlightCtrlEmulator> emu;
  std::unique_ptr<wire::SimClockWriter> clock;
  std::unique_ptr<flightctrl::FlightCtrlLink> link;
  try {
    world = sim::World::Load(o.model_path.empty() ? sim::DefaultRoomModelPath() : o.model_path);
    world->ResetOnFloor(0.0, 0.0, 0.0);
    flightctrl::FlightCtrlParams params;
    params.baud = o.baud;
    params.gas_min_unit = world->params().motor_min;
    params.gas_max_unit = world->params().motor_max;
    flightctrl::RcScript rc;
    rc.arm_time_s = o.arm_time_s;
    rc.throttle_unit = o.throttle_unit;
    rc.external_switch_on = !o.external_switch_off;
    const flightctrl::ImuParams imu = o.noise_free ? flightctrl::NoiseFreeImuParams() : flightctrl::ImuParams{};
    emu = std::make_unique<flightctrl::FlightCtrlEmulator>(params, imu, rc, o.seed);
    if (!o.clock_path.empty()) clock = std::make_unique<wire::SimClockWriter>(o.clock_path);
    link = o.pty ? flightctrl::FlightCtrlLink::CreatePty(emu.get(), clock.get())
                 : flightctrl::FlightCtrlLink::OpenDevice(emu.get(), o.device_path, clock.get());
  } catch (const std::exception& e) {
    std::cerr << "hexsim fc-emulator: " << e.what() << "\n";
    return 2;
  }
  std::printf("%s: %s\n", o.pty ? "pty" : "device", link->device_path().c_str());
  std::fflush(stdout);

  g_stop = 0;
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);

  // Real-time loop: step the physics up to the wall clock, serve the port in between.
  using Clock = std::chrono::steady_clock;
  const Clock::time_point t0 = Clock::now();
  const double dt_s = world->timestep_s();
  double next_status_s = o.status_interval_s;
  int exit_code = 0;
  while (!g_stop) {
    const double wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    const double target_s = o.duration_s > 0.0 ? std::min(wall_s, o.duration_s) : wall_s;
    while (world->time_s() + dt_s <= target_s + 1e-12) {
      emu->BeforePhysicsStep(*world);
      world->Step();
      emu->AfterPhysicsStep(*world);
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
      PrintStatus(*emu, *link, wall_s - world->time_s());
      next_status_s += o.status_interval_s;
    }
    if (o.duration_s > 0.0 && world->time_s() + dt_s > o.duration_s + 1e-12) break;
    // Sleep until the next step is due or bytes arrive.
    const double ahead_s = world->time_s() + dt_s -
                           std::chrono::duration<double>(Clock::now() - t0).count();
    if (ahead_s > 0.0) link->WaitReadable(static_cast<int>(ahead_s * 1000.0) + 1);
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  PrintStatus(*emu, *link, 0.0);
  return exit_code;
}

}  // namespace hexsim::app

// `hexsim fc-emulator`: the emulated FlightCtrl board with the physics running in real
// time, on a pty it creates (its slave path is printed) or on a serial device, so any
// program - hexfsw, a terminal, a MikroKopter tool - can talk to it as to the real
// board. Wall-clock pacing lives here and nowhere else.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

namespace hexsim::app {

/// Options of `hexsim fc-emulator`.
struct FcEmulatorOptions {
  bool pty = false;             ///< create a pty and print its slave path
  std::string device_path;      ///< or serve an existing serial device
  std::string model_path;       ///< room model; default models/mocap_room.xml
  int baud = 57600;             ///< serial rate
  uint64_t seed = 1;            ///< seeds the IMU noise
  double duration_s = 0.0;      ///< stop after this much sim time; 0 = until SIGINT/SIGTERM
  double arm_time_s = 1.0;      ///< RC: motors start at this time
  double throttle_unit = 200.0; ///< RC: throttle stick level [motor units]
  bool external_switch_off = false;  ///< RC: external-control switch off
  bool noise_free = false;      ///< IMU without noise, bias, vibration or quantisation
  std::string clock_path;       ///< also publish sim time to this sim-clock file
  double status_interval_s = 0.0;  ///< print a status line to stderr this often; 0 = never
  /// Also send the simulated room's MoCap pose stream (bridge/hexgs/mocap_pose.h, the
  /// room's native frame: world x north, y west, z up; body FLU) to this UDP URL.
  std::string mocap_url;
  double mocap_rate_hz = 200.0;  ///< MoCap frame rate of that stream
  std::string mocap_record_path; ///< also record the stream to this pose CSV
  /// A `b` answering a `D` later than this after the `D` was queued counts as a missed
  /// ExternControl deadline (so does a `D` never answered) [s].
  double answer_deadline_s = 0.05;
};

/// Adds the options of the emulated board (every FcEmulatorOptions field) to `cmd`;
/// shared by `fc-emulator` and `gs-emulator`.
void AddFcEmulatorOptions(CLI::App* cmd, FcEmulatorOptions* options);

/// Adds the `fc-emulator` subcommand to `app`; it fills `options` when parsed
/// (exactly one of --pty and --device is required).
CLI::App* SetupFcEmulator(CLI::App& app, FcEmulatorOptions* options);

/// Runs the emulated board until the duration has passed or SIGINT/SIGTERM arrives;
/// with `mocap_url` set it also sends one pose datagram per MoCap frame of its world.
/// Status lines (and the final one) report the answer latency of `b` to `D` and the
/// number of missed deadlines (`late=`).
/// Returns 0 on a clean stop, 2 on bad input (missing device, bad model, bad option
/// value, a --mocap-record file that cannot be created; the message names the path or
/// option), 1 when the device disappears, and 4 when the --mocap-record file could not
/// be written to the end (said once when it happens; the stream goes on).
int RunFcEmulator(const FcEmulatorOptions& options);

}  // namespace hexsim::app

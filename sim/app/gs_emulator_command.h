// `hexsim gs-emulator`: the simulated room as the hardware path sees it: the emulated
// FlightCtrl board on a pty (or serial device) with the physics in real time, and the
// room's MoCap system sending the UDP pose stream (bridge/hexgs/mocap_pose.h) that
// `hexgs` relays to hexfsw. Board and MoCap must share one world, so this is one
// process: `fc-emulator` with the pose stream switched on (docs/hardware.md).
#pragma once

#include <CLI/CLI.hpp>
#include <string>

#include "sim/app/fc_emulator_command.h"

namespace hexsim::app {

/// Options of `hexsim gs-emulator`: those of fc-emulator, with the pose stream on.
struct GsEmulatorOptions {
  FcEmulatorOptions board;  ///< board, physics and MoCap stream options
};

/// Adds the `gs-emulator` subcommand to `app`; it fills `options` when parsed. Takes
/// every fc-emulator option; --mocap-url defaults to udp://127.0.0.1:5010, and exactly
/// one of --pty and --device is required.
CLI::App* SetupGsEmulator(CLI::App& app, GsEmulatorOptions* options);

/// Runs the board and the MoCap stream in real time (see RunFcEmulator for the exit
/// codes: 0 clean stop, 1 device gone, 2 bad input).
int RunGsEmulator(const GsEmulatorOptions& options);

}  // namespace hexsim::app

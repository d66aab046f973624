// The hexfsw application: opens the serial port, the Ground Station listener, the clock
// and the logs, runs the FlightCtrl handshake and then answers every `D` frame by the
// lockstep rule of docs/lockstep.md:
//   1. drain the Ground Station socket and feed camera fixes to the estimator,
//   2. feed the IMU frame to the estimator, step the flight state machine and controller,
//   3. send the due Ground Station packets (time-sync requests, camera triggers),
//   4. write one serial burst: optional `d` renewal, then the `b` ExternControl.
// A frame's time is the clock reading when its bytes were read.
//
// Every input the loop takes (serial bytes, Ground Station packets, clock readings, the
// stop) is recorded in inputs.log (fsw/inputs_log.h), and `--replay` runs the same loop
// on such a record instead of the devices (fsw/vehicle_io.h, docs/replay.md).
#pragma once

#include <csignal>
#include <string>
#include <vector>

namespace hexsim::fsw {

/// hexfsw's process exit codes.
enum ExitCode : int {
  kExitOk = 0,        ///< stopped by SIGINT, SIGTERM, SIGHUP or SIGQUIT (or --help)
  kExitInternal = 1,  ///< unexpected internal error
  kExitBadInput = 2,  ///< bad configuration file, --set override, command-line value or key
                      ///< file, or a non-loopback --gs without --gs-key or --insecure-gs
  kExitStartup = 3,   ///< cannot start: serial device, socket, clock file, log directory, handshake timeout
  kExitRefused = 4,   ///< refused to fly: unknown board version or debug label layout
  kExitLinkLost = 5,  ///< serial link lost (read/write error, device gone, `D` silence)
  /// Stopped as for kExitOk, but log rows were lost: a write, flush or fsync of a log
  /// file failed (a full disk, an I/O error; events.log or stderr says which and when).
  /// The flight itself went on. (Another failure's code takes precedence.)
  kExitLogsLost = 6,
};

/// This hexfsw's version, as inputs.log records it.
extern const char* const kFswVersion;

/// The command line of hexfsw.
struct FswOptions {
  std::string replay_path;             ///< --replay: an inputs.log to run on instead of the devices
  std::string serial_device;           ///< --serial
  int baud = 57600;                    ///< --baud
  std::string gs_url;                  ///< --gs
  std::string gs_key_path;             ///< --gs-key: the link key file, empty: unsigned
  bool insecure_gs = false;            ///< --insecure-gs: unsigned on a non-loopback address
  std::string config_path;             ///< --config
  std::string log_dir;                 ///< --log
  std::string clock_spec = "monotonic";  ///< --clock: monotonic | sim:PATH
  std::vector<std::string> overrides;  ///< --set key.path=value, in order
};

/// Runs hexfsw until it is stopped (`*stop_signal` becomes non-zero: the number of
/// the signal received) or fails, and returns the exit code. Messages for the
/// operator go to stderr; stdout carries the "gs listening on URL" line and the
/// effective configuration. With `replay_path` it runs on that record instead, as fast
/// as it can, until the record ends (exit code 2 for a corrupt record, naming the byte
/// offset; a record cut short is replayed up to its last whole record, with a warning).
/// Never throws.
int RunFlightSoftware(const FswOptions& options, const volatile std::sig_atomic_t* stop_signal);

}  // namespace hexsim::fsw

// hexfsw: the HexaKopter flight software. The same binary flies the real vehicle
// (--serial /dev/ttyUSB0 --clock monotonic) and the simulated one (a pty from hexsim
// and --clock sim:PATH); see fsw/flight_software.h for the exit codes.
#include <CLI/CLI.hpp>

#include <csignal>
#include <cstdio>

#include "bridge/wire/serial_port.h"
#include "fsw/flight_software.h"

namespace {

volatile std::sig_atomic_t g_stop_signal = 0;

void OnStopSignal(int signal_number) { g_stop_signal = signal_number; }

// SIGINT, SIGTERM, SIGHUP (the SSH session or terminal gone) and SIGQUIT end the run
// cleanly: control released, logs flushed and fsync'd, a last events.log line naming the
// signal. No SA_RESTART, so a blocking wait returns at once. (SIGQUIT would otherwise
// dump core with the board still under the computer's control.)
void InstallSignalHandlers() {
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  for (int signal_number : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaction(signal_number, &action, nullptr);
  // A Ground Station that goes away must not kill the flight software.
  std::signal(SIGPIPE, SIG_IGN);
}

}  // namespace

int main(int argc, char** argv) {
  hexsim::fsw::FswOptions options;
  CLI::App app{"hexfsw: HexaKopter flight software (EKF + flatness/LQR control)"};
  app.add_option("--replay", options.replay_path,
                 "run on a recorded flight's inputs (RUN_DIR/inputs.log) instead of the devices, as "
                 "fast as possible; --serial, --gs and --clock are then not used")
      ->check(CLI::ExistingFile);
  app.add_option("--serial", options.serial_device,
                 "serial device of the FlightCtrl (e.g. /dev/ttyUSB0); required unless --replay");
  app.add_option("--baud", options.baud, "serial baud rate")
      ->check(CLI::Validator(
          [](std::string& text) {
            int baud = 0;
            try {
              baud = std::stoi(text);
            } catch (const std::exception&) {
              return std::string("not a number: " + text);
            }
            return hexsim::wire::IsStandardBaud(baud) ? std::string()
                                                      : "not a standard baud rate: " + text;
          },
          "BAUD"))
      ->capture_default_str();
  app.add_option("--gs", options.gs_url,
                 "Ground Station listen URL, tcp://HOST:PORT or udp://HOST:PORT; required unless --replay");
  app.add_option("--gs-key", options.gs_key_path,
                 "Ground Station link key (32 bytes, mode 0600; `hexgs keygen FILE`): sign and "
                 "require signed packets");
  app.add_flag("--insecure-gs", options.insecure_gs,
               "accept unsigned Ground Station packets on a non-loopback --gs address");
  app.add_option("--config", options.config_path, "configuration YAML (fsw/config/default.yaml)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--log", options.log_dir, "log directory (created when missing)")->required();
  app.add_option("--clock", options.clock_spec, "time source: monotonic | sim:PATH")
      ->capture_default_str();
  app.add_option("--set", options.overrides, "override one config value, KEY.PATH=VALUE (repeatable)");
  try {
    app.parse(argc, argv);
    if (options.replay_path.empty()) {
      if (options.serial_device.empty()) throw CLI::RequiredError("--serial");
      if (options.gs_url.empty()) throw CLI::RequiredError("--gs");
    }
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return hexsim::fsw::kExitBadInput;
  }
  InstallSignalHandlers();
  return hexsim::fsw::RunFlightSoftware(options, &g_stop_signal);
}

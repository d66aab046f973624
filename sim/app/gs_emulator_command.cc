#include "sim/app/gs_emulator_command.h"

namespace hexsim::app {

CLI::App* SetupGsEmulator(CLI::App& app, GsEmulatorOptions* o) {
  CLI::App* cmd = app.add_subcommand(
      "gs-emulator", "Run the simulated room in real time: the board on a pty and the MoCap UDP pose stream");
  o->board.mocap_url = "udp://127.0.0.1:5010";
  AddFcEmulatorOptions(cmd, &o->board);
  // The stream is what this subcommand is for: an empty URL is a mistake.
  cmd->get_option("--mocap-url")->capture_default_str()->check(CLI::Validator(
      [](std::string& url) { return url.rfind("udp://", 0) == 0 ? std::string() : "not a udp:// URL: " + url; },
      "udp://HOST:PORT"));
  return cmd;
}

int RunGsEmulator(const GsEmulatorOptions& o) { return RunFcEmulator(o.board); }

}  // namespace hexsim::app

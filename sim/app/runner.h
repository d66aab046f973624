// Closed-loop software-in-the-loop runs: the physics, the emulated FlightCtrl on a
// pty, the emulated Ground Station on a loopback socket, and the unchanged hexfsw
// binary as a child process, stepped in lockstep (docs/lockstep.md).
#pragma once

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>
#include <vector>

#include "sim/app/child_process.h"
#include "sim/app/scenario.h"
#include "sim/world.h"

namespace hexsim::app {

/// Exit codes of `hexsim run` (and of RunScenario's outcome).
enum RunExitCode : int {
  kRunPassed = 0,        ///< the flight completed and every expect bound held
  kRunExpectFailed = 1,  ///< the flight completed but an expect bound failed
  kRunBadInput = 2,      ///< bad scenario, config or flag
  kRunFswFailed = 3,     ///< hexfsw exited, crashed or stopped answering
  kRunLogWriteFailed = 4, ///< hexsim could not write a file of the run directory (full disk, I/O error)
  kRunInterrupted = 130, ///< Ctrl-C (SIGINT) or SIGTERM
};

/// True when a `hexsim run` child that wrote metrics saying `pass` ended as such a run
/// must: exit code 0 for a pass, 1 for failed bounds (anything else: hexfsw lost, bad
/// input, a crash, a signal).
inline bool ExitMatchesVerdict(const ChildExit& exit, bool pass) {
  return exit.exited && exit.code == (pass ? kRunPassed : kRunExpectFailed);
}

/// The motor setpoints in effect from physics step `step` (0 = the first) on.
struct SetpointChange {
  long step = 0;
  sim::RotorArray omega_des{};
};

/// How to run a loaded scenario.
struct RunConfig {
  std::string out_dir;                ///< run directory (created)
  std::string fsw_path;               ///< the hexfsw executable
  std::string fsw_config_path;        ///< base config (fsw/config/default.yaml)
  std::string room_model_path;        ///< models/mocap_room.xml
  bool realtime = false;              ///< pace simulation time to the wall clock
  double answer_timeout_s = 10.0;     ///< wall-clock limit on any wait for hexfsw
  bool progress = false;              ///< print a progress line (on a terminal)
  /// The Ground Station link key file; empty: a key derived from the scenario's seed
  /// (gs::DeriveSimulationKey; sim runs are no security boundary but must repeat) is
  /// written to <out_dir>/gs.key with mode 0600. Either way hexfsw gets it (--gs-key)
  /// and every packet both ways is signed.
  std::string gs_key_path;
  bool insecure_gs = false;           ///< fly the link unsigned (no key at all)
  uint8_t gs_link_id = 1;             ///< the emulated Ground Station's signing link id
  /// When set, every byte written to hexfsw's Ground Station socket is also appended
  /// to this file, as sent (the packet stream frames itself): a capture of the link.
  std::string gs_capture_path;
  /// When set, receives the motor setpoints of every physics step where they changed,
  /// so that a benchmark can replay the same physics without the loop (hexsim bench).
  std::vector<SetpointChange>* setpoint_changes = nullptr;
};

/// What a run produced.
struct RunOutcome {
  int exit_code = kRunPassed;
  std::string message;        ///< why the run ended early, empty when it completed
  nlohmann::json metrics;     ///< the content of metrics.json (when the run completed)
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;     ///< the whole run: start-up, flight, shutdown
  double startup_wall_s = 0.0;  ///< until hexfsw answered its first frame
  double flight_wall_s = 0.0;   ///< the lockstep flight itself: first to last physics step
  double fsw_peak_rss_mb = 0.0;  ///< hexfsw's own peak resident set size
  /// How hexfsw ended (its exit once the run stopped it, or the exit or crash that
  /// ended the run), and the last lines of its stderr; unset when it never started.
  ChildExit fsw_exit;
  std::string fsw_stderr_tail;
};

/// Runs `scenario` to its end (or to the first failure) and writes the run directory of
/// docs/run_outputs.md. Several runs may fly at once on different threads, each with its
/// own `config.out_dir`; SIGINT or SIGTERM ends every run in flight. Never throws for a failing hexfsw: the outcome says which
/// failure it was, with hexfsw's stderr tail in the message. Throws InputError or
/// sim::ModelError for bad input found before the flight starts.
RunOutcome RunScenario(const Scenario& scenario, const RunConfig& config);

/// Writes `scenario`'s flight-software overrides merged into the base config at
/// `base_config_path` to `out_path` (EffectiveFswConfig, sim/app/scenario.h). Throws
/// InputError as EffectiveFswConfig does, OutputError when `out_path` cannot be written.
void WriteEffectiveFswConfig(const Scenario& scenario, const std::string& base_config_path,
                             const std::string& out_path);

/// Puts the vehicle of `world` in the scenario's initial state: on the floor, or in the
/// air at hover speed (scenario.initial, NED, converted to MuJoCo's world).
void PlaceVehicle(const Scenario& scenario, sim::World* world);

/// The running executable's path (/proc/self/exe).
std::string SelfExecutablePath();
/// hexfsw next to the running hexsim executable.
std::string DefaultFswPath();

}  // namespace hexsim::app

// The progress line `hexsim run` keeps up to date on a terminal. It shows only what
// hexsim itself knows: the simulation and wall time, where the simulated vehicle is
// (truth), whether the board takes hexfsw's commands, and the faults in effect.
#pragma once

#include <Eigen/Core>

#include <string>

namespace hexsim::app {

/// Everything one progress line shows.
struct ProgressStatus {
  std::string scenario;                               ///< scenario name
  double t_s = 0.0;                                   ///< simulation time
  double duration_s = 0.0;                            ///< the flight's length
  double wall_s = 0.0;                                ///< wall time since the run started
  Eigen::Vector3d p_ned_m = Eigen::Vector3d::Zero();  ///< true position, room NED
  bool on_ground = true;                              ///< landing gear touching the floor
  bool external_control = false;                      ///< the board flies hexfsw's commands
  std::string faults;                                 ///< faults in effect, "" when none
};

/// The progress line, without line ends: "NAME  t=  12.34/30 s  rtf=  45.6x  ned
/// +1.00 -0.50 -1.20 m  air     ext=on " (ground or air; ext on or off), followed by
/// "  fault: NAMES" while faults are in effect. The real-time factor is t_s / wall_s.
std::string FormatProgress(const ProgressStatus& status);

/// When a progress line is due: at the first call, then once `period_s` of wall time
/// has passed since the last line, and always for the final line.
class ProgressPacer {
 public:
  /// Precondition: period_s >= 0.
  explicit ProgressPacer(double period_s);
  /// True when a line is due at wall time `wall_s` (then it counts as printed).
  bool Due(double wall_s, bool final_line);

 private:
  double period_s_;
  double last_wall_s_;
};

}  // namespace hexsim::app

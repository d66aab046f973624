#include "sim/app/progress.h"

#include <algorithm>
#include <cstdio>
#include <limits>

#include "bridge/wire/check.h"

namespace hexsim::app {

std::string FormatProgress(const ProgressStatus& status) {
  char text[160];
  std::snprintf(text, sizeof(text),
                "  t=%7.2f/%.0f s  rtf=%6.1fx  ned %+5.2f %+5.2f %+5.2f m  %-6s  ext=%s",
                status.t_s, status.duration_s,
                status.t_s / std::max(1e-9, status.wall_s), status.p_ned_m.x(),
                status.p_ned_m.y(), status.p_ned_m.z(), status.on_ground ? "ground" : "air",
                status.external_control ? "on " : "off");
  std::string line = status.scenario + text;
  if (!status.faults.empty()) line += "  fault: " + status.faults;
  return line;
}

ProgressPacer::ProgressPacer(double period_s)
    : period_s_(period_s), last_wall_s_(-std::numeric_limits<double>::infinity()) {
  HEXSIM_CHECK(period_s >= 0.0);
}

bool ProgressPacer::Due(double wall_s, bool final_line) {
  if (!final_line && wall_s - last_wall_s_ < period_s_) return false;
  last_wall_s_ = wall_s;
  return true;
}

}  // namespace hexsim::app

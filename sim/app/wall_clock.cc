#include "sim/app/wall_clock.h"

#include <time.h>

namespace hexsim::app {

double WallNow_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

}  // namespace hexsim::app

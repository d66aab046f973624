#include "sim/app/wall_clock.h"

#include <time.h>

#include <cerrno>
#include <cmath>

namespace hexsim::app {

double WallNow_s() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

void RealtimePacer::WaitUntil(double sim_time_s) const {
  // An absolute sleep on CLOCK_MONOTONIC: the wake-up does not drift with the time
  // spent between the reading and the call.
  const double due_s = wall_at_sim_zero_s_ + sim_time_s;
  if (due_s <= WallNow_s()) return;
  timespec due{};
  due.tv_sec = static_cast<time_t>(std::floor(due_s));
  due.tv_nsec = static_cast<long>((due_s - std::floor(due_s)) * 1e9);
  if (due.tv_nsec >= 1000000000L) due.tv_nsec = 999999999L;
  // A signal (the Ctrl-C the runner handles) interrupts the sleep: sleep on.
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &due, nullptr) == EINTR) {
  }
}

}  // namespace hexsim::app

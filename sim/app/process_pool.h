// Runs many child processes, a bounded number at once: the scenarios of `hexsim test`,
// the runs of `hexsim sweep`.
#pragma once

#include <functional>
#include <memory>

#include "sim/app/child_process.h"

namespace hexsim::app {

/// How one job of RunProcessPool ended.
struct PoolJobEnd {
  ChildExit exit;          ///< how its process ended (after the kill, on a timeout)
  bool timed_out = false;  ///< it ran longer than the pool's timeout and was killed
  double wall_s = 0.0;     ///< wall time from its start to its end
};

/// Runs jobs 0..count-1 in order, at most `parallel` (>= 1) at once: `start(i)` starts
/// job i's process, `done(i, end)` is called once it has ended (in the order they end).
/// A job still running `timeout_s` of wall time after its start (0: no limit) is ended
/// with SIGTERM, then SIGKILL after 2 s, and reported timed out. Exceptions from `start`
/// or `done` end the pool (the destructors of the running jobs' ChildProcess end them)
/// and propagate.
void RunProcessPool(size_t count, int parallel, double timeout_s,
                    const std::function<std::unique_ptr<ChildProcess>(size_t)>& start,
                    const std::function<void(size_t, const PoolJobEnd&)>& done);

}  // namespace hexsim::app

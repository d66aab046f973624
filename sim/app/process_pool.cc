#include "sim/app/process_pool.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <vector>

#include "sim/app/wall_clock.h"

namespace hexsim::app {

void RunProcessPool(size_t count, int parallel, double timeout_s,
                    const std::function<std::unique_ptr<ChildProcess>(size_t)>& start,
                    const std::function<void(size_t, const PoolJobEnd&)>& done) {
  struct Running {
    size_t job;
    std::unique_ptr<ChildProcess> process;
    double started_s;
  };
  std::vector<Running> running;
  size_t next = 0;
  while (next < count || !running.empty()) {
    while (running.size() < static_cast<size_t>(std::max(1, parallel)) && next < count) {
      running.push_back({next, start(next), WallNow_s()});
      ++next;
    }
    bool any_ended = false;
    for (auto it = running.begin(); it != running.end();) {
      PoolJobEnd end;
      const double now_s = WallNow_s();
      bool ended = it->process->Poll(&end.exit);
      if (!ended && timeout_s > 0.0 && now_s - it->started_s > timeout_s) {
        end.exit = it->process->Terminate(SIGTERM, 2.0);
        end.timed_out = true;
        ended = true;
      }
      if (!ended) {
        ++it;
        continue;
      }
      end.wall_s = WallNow_s() - it->started_s;
      const size_t job = it->job;
      it = running.erase(it);
      any_ended = true;
      done(job, end);
    }
    if (!any_ended) usleep(5000);
  }
}

}  // namespace hexsim::app

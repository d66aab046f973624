// The wall clock, for the few things in hexsim that are about real time: pacing a
// --realtime run, timeouts while waiting for a child process, and the figures of
// benchmarks and progress lines. Simulation code never reads it (simulation time is
// the clock, docs/lockstep.md).
#pragma once

namespace hexsim::app {

/// Seconds of CLOCK_MONOTONIC since an arbitrary epoch; never decreases. It is the
/// clock hexfsw reads with `--clock monotonic` (bridge/wire/clock.h's MonotonicClock).
double WallNow_s();

/// Paces simulation time to the wall clock: sim time t is due at the wall instant
/// wall_at_sim_zero_s() + t, one fixed offset for the whole run, so that times another
/// process on this machine stamps with CLOCK_MONOTONIC map onto sim time by it.
class RealtimePacer {
 public:
  /// Puts sim time 0 at the wall instant `wall_at_sim_zero_s` (a WallNow_s() reading).
  explicit RealtimePacer(double wall_at_sim_zero_s) : wall_at_sim_zero_s_(wall_at_sim_zero_s) {}

  /// The WallNow_s() instant of sim time 0.
  double wall_at_sim_zero_s() const { return wall_at_sim_zero_s_; }
  /// Sleeps until sim time `sim_time_s` is due; returns at once when it is already past
  /// (a run that fell behind catches up without sleeping).
  void WaitUntil(double sim_time_s) const;

 private:
  double wall_at_sim_zero_s_;
};

}  // namespace hexsim::app

// The wall clock, for the few things in hexsim that are about real time: pacing a
// --realtime run, timeouts while waiting for a child process, and the figures of
// benchmarks and progress lines. Simulation code never reads it (simulation time is
// the clock, docs/lockstep.md).
#pragma once

namespace hexsim::app {

/// Seconds of CLOCK_MONOTONIC since an arbitrary epoch; never decreases.
double WallNow_s();

}  // namespace hexsim::app

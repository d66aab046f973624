// The Ground Station emulator as the lockstep runner uses it: the Cortex stage and
// the Ground Station stage joined, fed with sim::TruthState, transport-agnostic.
//
// Per run (all times simulation seconds, non-decreasing):
//   emulator.OnCortexTruth(world.Truth());            // at the MoCap rate, 200 Hz
//   emulator.OnVehicleBytes(bytes, n, t_read_s);      // bytes hexfsw sent to the GS
//   while (emulator.PopDue(t_s, &packet)) Send(packet);  // whenever t_s reaches
//                                                      // emulator.NextEventTime()
// and write each packet to the flight software's socket at its delivery time.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "bridge/groundstation/cortex.h"
#include "bridge/groundstation/ground_station.h"
#include "sim/truth_state.h"

namespace hexsim::groundstation {

/// Parameters of both stages.
struct GroundStationEmulatorParams {
  CortexParams cortex;
  GroundStationParams ground_station;
};

/// Cortex stage + Ground Station stage. Deterministic for given seeds and calls.
class GroundStationEmulator {
 public:
  /// Throws std::invalid_argument naming the field for bad parameters.
  explicit GroundStationEmulator(const GroundStationEmulatorParams& params = {});

  /// Feeds MoCap truth at the MoCap rate; returns the Cortex sample it produced
  /// (nullopt when the sample was lost to a dropout).
  std::optional<CortexSample> OnCortexTruth(const sim::TruthState& truth) { return OnCortexTruth(ToNed(truth)); }
  /// The same for truth already converted: `truth_ned` = ToNed(truth).
  std::optional<CortexSample> OnCortexTruth(const CortexSample& truth_ned);

  /// Bytes the vehicle sent (triggers, time-sync requests), read at sim time `t_s`.
  void OnVehicleBytes(const uint8_t* data, size_t size, double t_s) {
    ground_station_.OnVehicleBytes(data, size, t_s);
  }

  /// Moves the next packet due by `t_s` into `*packet` (delivery order); false if none.
  bool PopDue(double t_s, std::vector<uint8_t>* packet) {
    return ground_station_.PopDue(t_s, packet);
  }

  /// Earliest sim time PopDue has work; +infinity when nothing is pending.
  double NextEventTime() const { return ground_station_.NextEventTime(); }

  /// The stages, for faults (ScheduleDropout, ScheduleOutage, StepClock) and counters.
  CortexStage& cortex() { return cortex_; }
  GroundStation& ground_station() { return ground_station_; }
  const CortexStage& cortex() const { return cortex_; }
  const GroundStation& ground_station() const { return ground_station_; }

 private:
  CortexStage cortex_;
  GroundStation ground_station_;
};

}  // namespace hexsim::groundstation

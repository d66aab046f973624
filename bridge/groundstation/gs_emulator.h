// The Ground Station emulator as the lockstep runner uses it: the Cortex stage and
// the Ground Station stage joined, fed with sim::TruthState, transport-agnostic.
//
// Per run (all times simulation seconds, non-decreasing):
//   emulator.OnCortexTruth(world.Truth());            // at the MoCap rate, 200 Hz
//   emulator.OnVehicleBytes(bytes, n, t_read_s);      // bytes hexfsw sent to the GS
//   while (emulator.PopDue(t_s, &packet)) Send(packet);  // whenever t_s reaches
//                                                      // emulator.NextEventTime()
// and write each packet to the flight software's socket at its delivery time.
//
// Signed link (SignWith): PopDue signs each packet as it leaves, stamped with the sim
// time of its delivery, so the report's corruption stages (noise, delay, drops, the two
// bugs) all act before signing, as they would on a real network before the receiver.
// The bytes from the vehicle must then be signed with the same key.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "bridge/groundstation/cortex.h"
#include "bridge/groundstation/ground_station.h"
#include "bridge/wire/gs_signing.h"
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

  /// Signs every packet from now on with `key` as link `link_id` and requires the
  /// vehicle's packets signed with it (see GroundStation::RequireSignatures).
  void SignWith(const wire::gs::SigningKey& key, uint8_t link_id);

  /// Moves the next packet due by `t_s` into `*packet` (delivery order), signed at
  /// `t_s` when SignWith was called; false if none.
  bool PopDue(double t_s, std::vector<uint8_t>* packet);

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
  std::unique_ptr<wire::gs::Signer> signer_;  // null: unsigned
};

}  // namespace hexsim::groundstation

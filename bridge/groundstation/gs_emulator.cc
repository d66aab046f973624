#include "bridge/groundstation/gs_emulator.h"

#include <cmath>

namespace hexsim::groundstation {

GroundStationEmulator::GroundStationEmulator(const GroundStationEmulatorParams& params)
    : cortex_(params.cortex), ground_station_(params.ground_station) {}

// A lost MoCap sample gives the Ground Station nothing new, but time still passes
// for the packets it is sending.
std::optional<CortexSample> GroundStationEmulator::OnCortexTruth(const CortexSample& truth) {
  std::optional<CortexSample> sample = cortex_.Process(truth);
  if (sample) {
    ground_station_.OnCortexSample(*sample);
  } else {
    ground_station_.AdvanceTo(truth.t_s);
  }
  return sample;
}

void GroundStationEmulator::SignWith(const wire::gs::SigningKey& key, uint8_t link_id) {
  signer_ = std::make_unique<wire::gs::Signer>(key, link_id);
  ground_station_.RequireSignatures(key);
}

// Signing is the last stage: the packet's timestamp is its delivery time.
bool GroundStationEmulator::PopDue(double t_s, std::vector<uint8_t>* packet) {
  if (!ground_station_.PopDue(t_s, packet)) return false;
  if (signer_) signer_->Sign(packet, static_cast<int64_t>(std::llround(t_s * 1e6)));
  return true;
}

}  // namespace hexsim::groundstation

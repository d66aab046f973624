// libFuzzer target for the time-sync estimator fed decoded replies, as the flight
// software feeds it.
//
// Input: records of 32 bytes, four little-endian int64: a reply's t1, t2, t3 [us] and
// the vehicle time t4 [us] it is received at. Each reply is encoded and decoded by the
// real packet code (what the decoder refuses never reaches the estimator), then given
// to the estimator. So the fuzzer controls every time field and their order.
// Invariants: no undefined behaviour (signed overflow, float-to-integer overflow)
// whatever the times; every reply is accepted or rejected (counted); the window never
// exceeds its size; a valid estimate has a finite offset and a non-negative uncertainty.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <variant>
#include <vector>

#include "bridge/wire/gs_packet.h"
#include "bridge/wire/time_sync.h"
#include "test/fuzz/fuzz_check.h"

namespace {

namespace gs = hexsim::wire::gs;

void Check(bool ok, const char* what) { hexsim::fuzz::Check(ok, "time_sync_fuzz", what); }

int64_t Int64At(const uint8_t* data) {
  uint64_t bits = 0;
  for (int i = 7; i >= 0; --i) bits = (bits << 8) | data[i];
  int64_t value = 0;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  constexpr size_t kRecordSize = 32;
  gs::TimeSyncParams params;
  params.window_size = 16;
  params.min_exchanges = 4;
  gs::TimeSyncEstimator estimator(params);
  uint64_t replies = 0, accepted = 0;
  for (size_t at = 0; at + kRecordSize <= size; at += kRecordSize) {
    const gs::TimeSyncReplyMsg sent{Int64At(data + at), Int64At(data + at + 8), Int64At(data + at + 16)};
    const int64_t t4_us = Int64At(data + at + 24);
    const std::vector<uint8_t> bytes = gs::Encode(gs::Packet{static_cast<uint32_t>(at), sent});
    gs::Packet packet;
    size_t consumed = 0;
    if (gs::Decode(bytes.data(), bytes.size(), gs::PacketLimits{}, &packet, &consumed) != gs::DecodeStatus::kOk) {
      continue;
    }
    const gs::TimeSyncReplyMsg& reply = std::get<gs::TimeSyncReplyMsg>(packet.body);
    ++replies;
    accepted += estimator.AddReply(reply, t4_us) ? 1 : 0;
    Check(estimator.estimate().exchanges <= params.window_size, "window within its size");
    if (estimator.valid()) {
      Check(std::isfinite(estimator.OffsetAt(t4_us)), "valid offset is finite");
      Check(!(estimator.OffsetStdAt(t4_us) < 0.0), "uncertainty is not negative");
    }
    // The conversions the flight software makes with the estimate.
    (void)estimator.GsToVehicleUs(reply.t3_gs_us);
    (void)estimator.VehicleToGsUs(t4_us);
  }
  Check(accepted + estimator.rejected() == replies, "every reply accepted or rejected");
  return 0;
}

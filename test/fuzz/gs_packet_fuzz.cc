// libFuzzer target for the Ground Station packet decoder (one datagram).
//
// The first input byte is a mode: odd, the target writes the right CRC-32 where the
// header's length puts it before decoding, so that the fuzzer reaches the payload
// checks (mutations otherwise fail the CRC); even, the rest is decoded as it is.
// Invariants on every input: Decode never reads past the input (ASan) and returns a
// defined status; an accepted packet is exactly PacketSize(type) bytes (and the
// signature block when it is signed), within the plausibility limits, and re-encodes
// to the bytes it came from, its flags and CRC aside when signed (the encoding is
// canonical: reserved bytes are zero, doubles are bit patterns).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "bridge/wire/gs_packet.h"
#include "test/fuzz/fuzz_check.h"

namespace {

namespace gs = hexsim::wire::gs;

void Check(bool ok, const char* what) { hexsim::fuzz::Check(ok, "gs_packet_fuzz", what); }

bool Within(const std::array<double, 3>& v, double limit) {
  for (double x : v) {
    if (!std::isfinite(x) || std::fabs(x) > limit) return false;
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* input, size_t input_size) {
  if (input_size == 0) return 0;
  std::vector<uint8_t> bytes(input + 1, input + input_size);
  if (input[0] & 1) hexsim::fuzz::FixCrcs(&bytes);
  const uint8_t* data = bytes.data();
  const size_t size = bytes.size();
  const gs::PacketLimits limits;
  gs::Packet packet;
  size_t consumed = 0;
  const gs::DecodeStatus status = gs::Decode(data, size, limits, &packet, &consumed);
  Check(static_cast<size_t>(status) < static_cast<size_t>(gs::DecodeStatus::kCount), "status is defined");
  Check(gs::ToString(status) != nullptr, "status has a name");
  Check(consumed <= gs::kMaxSignedPacketSize, "consumed at most one packet");
  if (status != gs::DecodeStatus::kOk) return 0;

  // A signed packet carries its signature block after the CRC (Decode does not check
  // it: that is the keyed stream's work, gs_signed_fuzz.cc).
  const bool is_signed = gs::IsSigned(data);
  const size_t unsigned_size = consumed - (is_signed ? gs::kSignatureSize : 0);
  Check(unsigned_size == gs::PacketSize(packet.type()) && consumed <= size, "accepted packet has its size");
  if (const auto* pose = std::get_if<gs::PoseMsg>(&packet.body)) {
    Check(Within(pose->p_ned_m, limits.max_abs_position_m), "position within limits");
    Check(Within(pose->v_frd_m_s, limits.max_abs_velocity_m_s), "velocity within limits");
    Check(Within(pose->w_frd_rad_s, limits.max_abs_rate_rad_s), "rate within limits");
    Check(Within(pose->euler_rad, 1e300), "angles finite");
  }
  if (const auto* reply = std::get_if<gs::TimeSyncReplyMsg>(&packet.body)) {
    Check(reply->t3_gs_us >= reply->t2_gs_us, "reply t3 >= t2");
  }
  // Re-encoded (unsigned), it has the same bytes but for the flags byte and the CRC.
  std::vector<uint8_t> again = gs::Encode(packet);
  Check(again.size() == unsigned_size, "accepted packet re-encodes to its size");
  if (is_signed) again[10] |= gs::kFlagSigned;
  const size_t crc_at = unsigned_size - gs::kCrcSize;
  Check(std::memcmp(again.data(), data, crc_at) == 0, "accepted packet re-encodes to its bytes");
  if (!is_signed) Check(std::memcmp(again.data(), data, unsigned_size) == 0, "and to its CRC");
  return 0;
}

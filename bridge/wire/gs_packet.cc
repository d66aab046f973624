#include "bridge/wire/gs_packet.h"

#include <cmath>
#include <cstring>
#include <type_traits>

#include "bridge/wire/check.h"
#include "bridge/wire/constants.h"

namespace hexsim::wire::gs {
namespace {

// CRC-32 table for the reflected IEEE polynomial, built once at compile time.
struct CrcTable {
  uint32_t entry[256];
  constexpr CrcTable() : entry() {
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1U) ? (0xEDB88320U ^ (c >> 1)) : (c >> 1);
      entry[i] = c;
    }
  }
};
constexpr CrcTable kCrcTable;

// Little-endian writers and readers; independent of the host's byte order.
void PutU16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
void PutU32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
void PutU64(uint8_t* p, uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
void PutI64(uint8_t* p, int64_t v) { PutU64(p, static_cast<uint64_t>(v)); }
void PutF64(uint8_t* p, double v) {
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  PutU64(p, bits);
}
uint16_t GetU16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
uint32_t GetU32(const uint8_t* p) {
  uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
uint64_t GetU64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}
int64_t GetI64(const uint8_t* p) { return static_cast<int64_t>(GetU64(p)); }
double GetF64(const uint8_t* p) {
  const uint64_t bits = GetU64(p);
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

void PutTriple(uint8_t* p, const std::array<double, 3>& v) {
  for (int i = 0; i < 3; ++i) PutF64(p + 8 * i, v[i]);
}
std::array<double, 3> GetTriple(const uint8_t* p) {
  return {GetF64(p), GetF64(p + 8), GetF64(p + 16)};
}

bool KnownType(uint8_t type) {
  return type >= static_cast<uint8_t>(PacketType::kPose) &&
         type <= static_cast<uint8_t>(PacketType::kTimeSyncReply);
}

// Payload encoders, one per message type.
void EncodePayload(const PoseMsg& m, uint8_t* p) {
  PutI64(p, m.stamp_gs_us);
  PutU32(p + 8, m.trigger_seq);
  PutU32(p + 12, 0);
  PutTriple(p + 16, m.p_ned_m);
  PutTriple(p + 40, m.euler_rad);
  PutTriple(p + 64, m.v_frd_m_s);
  PutTriple(p + 88, m.w_frd_rad_s);
}
void EncodePayload(const CameraTriggerMsg& m, uint8_t* p) {
  PutI64(p, m.t_vehicle_us);
  PutI64(p + 8, m.t_gs_us);
}
void EncodePayload(const TimeSyncRequestMsg& m, uint8_t* p) { PutI64(p, m.t1_vehicle_us); }
void EncodePayload(const TimeSyncReplyMsg& m, uint8_t* p) {
  PutI64(p, m.t1_vehicle_us);
  PutI64(p + 8, m.t2_gs_us);
  PutI64(p + 16, m.t3_gs_us);
}

bool AllFinite(const std::array<double, 3>& v) {
  return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]);
}
bool AllWithin(const std::array<double, 3>& v, double bound) {
  return std::fabs(v[0]) <= bound && std::fabs(v[1]) <= bound && std::fabs(v[2]) <= bound;
}

// A time field from the network, checked before any arithmetic on it.
bool TimeWithin(int64_t t_us, const PacketLimits& limits) {
  return t_us >= -limits.max_abs_time_us && t_us <= limits.max_abs_time_us;
}

// Payload decoders with their plausibility checks.
DecodeStatus DecodePose(const uint8_t* p, const PacketLimits& limits, PoseMsg* m) {
  if (GetU32(p + 12) != 0) return DecodeStatus::kBadLength;
  m->stamp_gs_us = GetI64(p);
  if (!TimeWithin(m->stamp_gs_us, limits)) return DecodeStatus::kOutOfRange;
  m->trigger_seq = GetU32(p + 8);
  m->p_ned_m = GetTriple(p + 16);
  m->euler_rad = GetTriple(p + 40);
  m->v_frd_m_s = GetTriple(p + 64);
  m->w_frd_rad_s = GetTriple(p + 88);
  if (!AllFinite(m->p_ned_m) || !AllFinite(m->euler_rad) || !AllFinite(m->v_frd_m_s) ||
      !AllFinite(m->w_frd_rad_s)) {
    return DecodeStatus::kNonFinite;
  }
  // ZYX Euler ranges: phi, psi in [-pi, pi] (psi = pi tolerated as the wrap point),
  // theta in [-pi/2, pi/2].
  const double phi = m->euler_rad[0], theta = m->euler_rad[1], psi = m->euler_rad[2];
  if (std::fabs(phi) > kPi || std::fabs(theta) > kPi / 2 || std::fabs(psi) > kPi ||
      !AllWithin(m->p_ned_m, limits.max_abs_position_m) ||
      !AllWithin(m->v_frd_m_s, limits.max_abs_velocity_m_s) ||
      !AllWithin(m->w_frd_rad_s, limits.max_abs_rate_rad_s)) {
    return DecodeStatus::kOutOfRange;
  }
  return DecodeStatus::kOk;
}

DecodeStatus DecodeReply(const uint8_t* p, const PacketLimits& limits, TimeSyncReplyMsg* m) {
  m->t1_vehicle_us = GetI64(p);
  m->t2_gs_us = GetI64(p + 8);
  m->t3_gs_us = GetI64(p + 16);
  if (!TimeWithin(m->t1_vehicle_us, limits) || !TimeWithin(m->t2_gs_us, limits) ||
      !TimeWithin(m->t3_gs_us, limits)) {
    return DecodeStatus::kOutOfRange;
  }
  return m->t3_gs_us >= m->t2_gs_us ? DecodeStatus::kOk : DecodeStatus::kOutOfRange;
}

}  // namespace

PacketType Packet::type() const {
  return static_cast<PacketType>(body.index() + 1);
}

const char* ToString(DecodeStatus status) {
  switch (status) {
    case DecodeStatus::kOk: return "ok";
    case DecodeStatus::kTruncated: return "truncated";
    case DecodeStatus::kBadMagic: return "bad_magic";
    case DecodeStatus::kBadVersion: return "bad_version";
    case DecodeStatus::kBadType: return "bad_type";
    case DecodeStatus::kBadLength: return "bad_length";
    case DecodeStatus::kBadCrc: return "bad_crc";
    case DecodeStatus::kNonFinite: return "non_finite";
    case DecodeStatus::kOutOfRange: return "out_of_range";
    case DecodeStatus::kUnsigned: return "unsigned";
    case DecodeStatus::kBadMac: return "bad_mac";
    case DecodeStatus::kReplayed: return "replayed";
    case DecodeStatus::kStale: return "stale";
    case DecodeStatus::kRateLimited: return "rate_limited";
    case DecodeStatus::kCount: break;
  }
  return "unknown";
}

uint32_t Crc32(const uint8_t* data, size_t size) {
  uint32_t c = 0xFFFFFFFFU;
  for (size_t i = 0; i < size; ++i) c = kCrcTable.entry[(c ^ data[i]) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

size_t PayloadSize(PacketType type) {
  switch (type) {
    case PacketType::kPose: return kPosePayloadSize;
    case PacketType::kCameraTrigger: return kCameraTriggerPayloadSize;
    case PacketType::kTimeSyncRequest: return kTimeSyncRequestPayloadSize;
    case PacketType::kTimeSyncReply: return kTimeSyncReplyPayloadSize;
  }
  HEXSIM_CHECK_MSG(false, "unknown packet type");
  return 0;
}

size_t PacketSize(PacketType type) { return kHeaderSize + PayloadSize(type) + kCrcSize; }

// Encode: header, payload by type, CRC over both.
size_t Encode(const Packet& packet, uint8_t* out, size_t capacity) {
  const PacketType type = packet.type();
  const size_t payload = PayloadSize(type);
  const size_t total = kHeaderSize + payload + kCrcSize;
  HEXSIM_CHECK_MSG(capacity >= total, "Encode: output buffer too small");
  out[0] = kMagic0;
  out[1] = kMagic1;
  out[2] = kVersion;
  out[3] = static_cast<uint8_t>(type);
  PutU32(out + 4, packet.sequence);
  PutU16(out + 8, static_cast<uint16_t>(payload));
  out[10] = 0;  // flags: unsigned
  out[11] = 0;
  std::visit([&](const auto& msg) { EncodePayload(msg, out + kHeaderSize); }, packet.body);
  PutU32(out + kHeaderSize + payload, Crc32(out, kHeaderSize + payload));
  return total;
}

void AppendEncoded(const Packet& packet, std::vector<uint8_t>* out) {
  const size_t old_size = out->size();
  out->resize(old_size + PacketSize(packet.type()));
  Encode(packet, out->data() + old_size, out->size() - old_size);
}

std::vector<uint8_t> Encode(const Packet& packet) {
  std::vector<uint8_t> bytes;
  AppendEncoded(packet, &bytes);
  return bytes;
}

// Header checks in wire order, so the first wrong field decides the status.
DecodeStatus CheckHeader(const uint8_t* data, size_t* packet_size) {
  if (data[0] != kMagic0 || data[1] != kMagic1) return DecodeStatus::kBadMagic;
  if (data[2] != kVersion) return DecodeStatus::kBadVersion;
  if (!KnownType(data[3])) return DecodeStatus::kBadType;
  const size_t payload = PayloadSize(static_cast<PacketType>(data[3]));
  if (GetU16(data + 8) != payload || (data[10] & ~kFlagSigned) != 0 || data[11] != 0) {
    return DecodeStatus::kBadLength;
  }
  *packet_size = kHeaderSize + payload + kCrcSize + (IsSigned(data) ? kSignatureSize : 0);
  return DecodeStatus::kOk;
}

DecodeStatus Decode(const uint8_t* data, size_t size, const PacketLimits& limits, Packet* out,
                    size_t* consumed) {
  *consumed = 0;
  if (size < kHeaderSize) {
    return (size >= 1 && data[0] != kMagic0) || (size >= 2 && data[1] != kMagic1)
               ? DecodeStatus::kBadMagic
               : DecodeStatus::kTruncated;
  }
  size_t total = 0;
  const DecodeStatus header = CheckHeader(data, &total);
  if (header != DecodeStatus::kOk) return header;
  *consumed = total;
  if (size < total) return DecodeStatus::kTruncated;

  // CRC before looking at any value.
  const size_t crc_at = kHeaderSize + PayloadSize(static_cast<PacketType>(data[3]));
  if (GetU32(data + crc_at) != Crc32(data, crc_at)) return DecodeStatus::kBadCrc;

  out->sequence = GetU32(data + 4);
  const uint8_t* p = data + kHeaderSize;
  switch (static_cast<PacketType>(data[3])) {
    case PacketType::kPose: {
      PoseMsg m;
      const DecodeStatus s = DecodePose(p, limits, &m);
      out->body = m;
      return s;
    }
    case PacketType::kCameraTrigger: {
      CameraTriggerMsg m;
      m.t_vehicle_us = GetI64(p);
      m.t_gs_us = GetI64(p + 8);
      out->body = m;
      const bool times_ok = TimeWithin(m.t_vehicle_us, limits) &&
                            (m.t_gs_us == kUnknownTime || TimeWithin(m.t_gs_us, limits));
      return times_ok ? DecodeStatus::kOk : DecodeStatus::kOutOfRange;
    }
    case PacketType::kTimeSyncRequest: {
      TimeSyncRequestMsg m;
      m.t1_vehicle_us = GetI64(p);
      out->body = m;
      return TimeWithin(m.t1_vehicle_us, limits) ? DecodeStatus::kOk : DecodeStatus::kOutOfRange;
    }
    case PacketType::kTimeSyncReply: {
      TimeSyncReplyMsg m;
      const DecodeStatus s = DecodeReply(p, limits, &m);
      out->body = m;
      return s;
    }
  }
  return DecodeStatus::kBadType;
}

}  // namespace hexsim::wire::gs

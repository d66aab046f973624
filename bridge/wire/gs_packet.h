// Ground Station link packets: the binary format shared by the Ground Station
// (emulator or relay) and the flight software.
//
// Byte layout, version 2. Every multi-byte field is little endian; doubles are
// IEEE-754 binary64, integers two's complement.
//
//   offset size field
//   ------ ---- ---------------------------------------------------------------
//   0      2    magic, the bytes 'H' 'G' (0x48 0x47)
//   2      1    version (kVersion = 2; version 1 had no flags and no signature)
//   3      1    type (PacketType)
//   4      4    u32 sequence number (per sender, see below)
//   8      2    u16 payload length in bytes (fixed per type, see PayloadSize)
//   10     1    flags: bit 0 kFlagSigned (a signature block follows the CRC); the
//               other bits must be 0
//   11     1    reserved, must be 0
//   12     L    payload (below)
//   12+L   4    u32 CRC-32 (IEEE 802.3: reflected polynomial 0xEDB88320, initial
//               value 0xFFFFFFFF, final XOR 0xFFFFFFFF) over bytes 0 .. 12+L-1
//   16+L   15   only when kFlagSigned: signature block (gs_signing.h): u8 link id,
//               u48 timestamp in 10 us units, 8-byte truncated HMAC-SHA-256 over
//               bytes 0 .. 16+L+6
//
// Payloads (offsets relative to the payload start):
//
//   kPose (ground -> vehicle), 112 bytes:
//     0   i64 stamp_gs_us     instant the pose was valid, Ground Station clock [us]
//     8   u32 trigger_seq     sequence number of the camera trigger this pose answers;
//                             0 for a pose pushed at the Ground Station's own rate
//     12  u32 reserved        must be 0
//     16  f64 n, e, d         position in NED [m]
//     40  f64 phi, theta, psi ZYX Euler angles of body FRD w.r.t. NED [rad]
//     64  f64 u, v, w         velocity of the body in body FRD [m/s]
//     88  f64 p, q, r         angular velocity in body FRD [rad/s]
//   kCameraTrigger (vehicle -> ground), 16 bytes:
//     0   i64 t_vehicle_us    instant the picture is taken, vehicle clock [us]
//     8   i64 t_gs_us         the vehicle's estimate of that instant in the Ground
//                             Station clock, or kUnknownTime when it has none [us]
//   kTimeSyncRequest (vehicle -> ground), 8 bytes:
//     0   i64 t1_vehicle_us   vehicle clock when the request was sent [us]
//   kTimeSyncReply (ground -> vehicle), 24 bytes:
//     0   i64 t1_vehicle_us   copied from the request
//     8   i64 t2_gs_us        Ground Station clock when the request arrived
//     16  i64 t3_gs_us        Ground Station clock when the reply left
//
// Sequence numbers: each sender numbers the packets it hands to the link, starting
// at 1, per type; so a gap in the pose sequence is a packet lost on the link. A
// trigger's sequence number is repeated in the `trigger_seq` of the pose answering
// it; a time-sync reply carries its request's sequence number in its header.
//
// A packet is accepted only when magic, version, type, length, flags, reserved fields
// and CRC are right and every value is finite and within PacketLimits (angles in their
// Euler ranges, |position|, |velocity|, |rate| below the limits, every time field
// within +-max_abs_time_us before any arithmetic on it, t3 >= t2). Whether the
// signature must be there and hold is the receiver's rule (gs_stream.h, gs_signing.h).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <variant>
#include <vector>

namespace hexsim::wire::gs {

inline constexpr uint8_t kMagic0 = 0x48;  ///< 'H'
inline constexpr uint8_t kMagic1 = 0x47;  ///< 'G'
inline constexpr uint8_t kVersion = 2;
inline constexpr uint8_t kFlagSigned = 0x01;  ///< header byte 10: a signature block follows
inline constexpr size_t kHeaderSize = 12;
inline constexpr size_t kCrcSize = 4;
inline constexpr size_t kMacSize = 8;          ///< truncated MAC [bytes]
inline constexpr size_t kTimestampSize = 6;    ///< u48 signing timestamp [bytes]
/// The signature block after a signed packet's CRC: link id, timestamp, MAC.
inline constexpr size_t kSignatureSize = 1 + kTimestampSize + kMacSize;
inline constexpr size_t kPosePayloadSize = 112;
inline constexpr size_t kCameraTriggerPayloadSize = 16;
inline constexpr size_t kTimeSyncRequestPayloadSize = 8;
inline constexpr size_t kTimeSyncReplyPayloadSize = 24;
/// The largest packet of any type (a pose): 12 + 112 + 4 = 128 bytes.
inline constexpr size_t kMaxPacketSize = kHeaderSize + kPosePayloadSize + kCrcSize;
/// The largest signed packet (a pose): 128 + 15 = 143 bytes.
inline constexpr size_t kMaxSignedPacketSize = kMaxPacketSize + kSignatureSize;
/// Marks an absent time in a camera trigger's `t_gs_us`.
inline constexpr int64_t kUnknownTime = std::numeric_limits<int64_t>::min();

/// Packet types (byte 3 of the header).
enum class PacketType : uint8_t {
  kPose = 1,
  kCameraTrigger = 2,
  kTimeSyncRequest = 3,
  kTimeSyncReply = 4,
};

/// One MoCap-derived pose: the report's timestamp plus twelve values (Section III-B2).
struct PoseMsg {
  int64_t stamp_gs_us = 0;    ///< instant the pose was valid, Ground Station clock [us]
  uint32_t trigger_seq = 0;   ///< sequence of the trigger answered, 0 when pushed
  std::array<double, 3> p_ned_m{};       ///< n, e, d [m]
  std::array<double, 3> euler_rad{};     ///< phi, theta, psi [rad], psi in [-pi, pi)
  std::array<double, 3> v_frd_m_s{};     ///< u, v, w, body FRD [m/s]
  std::array<double, 3> w_frd_rad_s{};   ///< p, q, r, body FRD [rad/s]
};

/// The vehicle says a picture is taken now (camera-trigger mode, report Section V).
struct CameraTriggerMsg {
  int64_t t_vehicle_us = 0;          ///< picture instant, vehicle clock [us]
  int64_t t_gs_us = kUnknownTime;    ///< vehicle's estimate of it in the GS clock [us]
};

/// NTP-style request: the vehicle's send time t1.
struct TimeSyncRequestMsg {
  int64_t t1_vehicle_us = 0;  ///< vehicle clock at send [us]
};

/// NTP-style reply: t1 echoed, Ground Station receive time t2 and send time t3.
struct TimeSyncReplyMsg {
  int64_t t1_vehicle_us = 0;  ///< copied from the request [us]
  int64_t t2_gs_us = 0;       ///< GS clock when the request arrived [us]
  int64_t t3_gs_us = 0;       ///< GS clock when the reply left [us]
};

/// A decoded or to-be-encoded packet: header sequence number plus one typed body.
struct Packet {
  uint32_t sequence = 0;  ///< header sequence number
  std::variant<PoseMsg, CameraTriggerMsg, TimeSyncRequestMsg, TimeSyncReplyMsg> body;

  /// The type that `body` holds.
  PacketType type() const;
};

/// Plausibility bounds a received packet must satisfy (all inclusive).
struct PacketLimits {
  double max_abs_position_m = 1000.0;    ///< |n|, |e|, |d|
  double max_abs_velocity_m_s = 100.0;   ///< |u|, |v|, |w|
  double max_abs_rate_rad_s = 100.0;     ///< |p|, |q|, |r|
  /// |t| of every time field (stamps, t1, t2, t3; kUnknownTime aside) [us]: about 3170
  /// years, so that sums and differences of four such values cannot overflow int64.
  int64_t max_abs_time_us = 100'000'000'000'000'000;
};

/// Why a packet was rejected (or kOk). Values index DecoderStats::rejected.
enum class DecodeStatus : uint8_t {
  kOk = 0,
  kTruncated,      ///< fewer bytes than the header's length says
  kBadMagic,       ///< first two bytes are not 'H' 'G'
  kBadVersion,     ///< version byte is not kVersion
  kBadType,        ///< unknown type byte
  kBadLength,      ///< payload length does not match the type, or reserved bytes or flags nonzero
  kBadCrc,         ///< CRC-32 mismatch
  kNonFinite,      ///< a double is NaN or infinite
  kOutOfRange,     ///< a value violates PacketLimits, or t3 < t2 in a reply
  kUnsigned,       ///< a keyed receiver got a packet without a signature
  kBadMac,         ///< the signature's MAC does not match (wrong key, altered bytes)
  kReplayed,       ///< the signing timestamp is not newer than the link id's last
  kStale,          ///< the signing timestamp is older than the stale window allows
  kRateLimited,    ///< dropped unchecked: more packets per second than the cap
  kCount           ///< number of statuses, not a status
};

/// A short lower-case name of `status` ("bad_crc", ...), for logs and counters.
const char* ToString(DecodeStatus status);

/// CRC-32 (IEEE 802.3, reflected 0xEDB88320, init and final XOR 0xFFFFFFFF) of
/// `size` bytes at `data`; Crc32("123456789") == 0xCBF43926.
uint32_t Crc32(const uint8_t* data, size_t size);

/// Payload length of packets of `type`.
size_t PayloadSize(PacketType type);

/// Total encoded length (header + payload + CRC) of unsigned packets of `type`.
size_t PacketSize(PacketType type);

/// Encodes `packet` unsigned into `out`, which must hold at least
/// PacketSize(packet.type()) bytes (precondition, checked, aborts); returns the number of
/// bytes written. Does not allocate. Values are written as given (no range check on the
/// sending side). Signer::Sign (gs_signing.h) signs the result.
size_t Encode(const Packet& packet, uint8_t* out, size_t capacity);

/// Appends the encoding of `packet` to `*out`.
void AppendEncoded(const Packet& packet, std::vector<uint8_t>* out);

/// Returns the encoding of `packet` as a new vector.
std::vector<uint8_t> Encode(const Packet& packet);

/// Decodes exactly one packet from the first bytes of `data` (e.g. one UDP datagram).
/// The signature block of a signed packet is framed (counted in `*consumed`) but not
/// checked here. On kOk fills `*out` and sets `*consumed` to the packet's length; on any error
/// leaves `*out` unspecified and sets `*consumed` to the number of bytes that the
/// header claims (or 0 when the header itself is unusable). Never throws, never
/// reads past `data + size`.
DecodeStatus Decode(const uint8_t* data, size_t size, const PacketLimits& limits, Packet* out,
                    size_t* consumed);

/// Checks the header fields in the first kHeaderSize bytes at `data` (magic, version,
/// type, length, flags, reserved) and returns kOk or the first violation; precondition:
/// `data` holds kHeaderSize bytes. On kOk sets `*packet_size` to the full length
/// (with the signature block when kFlagSigned is set).
DecodeStatus CheckHeader(const uint8_t* data, size_t* packet_size);

/// True when the header at `data` (kHeaderSize bytes, known good) has kFlagSigned.
inline bool IsSigned(const uint8_t* data) { return (data[10] & kFlagSigned) != 0; }

}  // namespace hexsim::wire::gs

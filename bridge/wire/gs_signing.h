// Signing of Ground Station link packets, after MAVLink 2's message signing
// (mavlink.io/en/guide/message_signing.html): a 32-byte secret shared by both ends, and
// on every packet a link id, a 48-bit timestamp that strictly increases per link id,
// and a truncated MAC. The MAC is libsodium's HMAC-SHA-256 (crypto_auth_hmacsha256).
//
// A signed packet (gs_packet.h: flag kFlagSigned set in the header) is followed, after
// its CRC, by a signature block of kSignatureSize bytes:
//
//   offset size field
//   ------ ---- ---------------------------------------------------------------
//   0      1    link id of the sender (u8)
//   1      6    timestamp, u48 little endian, in units of 10 us of the sender's clock
//   7      8    MAC: the first 8 bytes of HMAC-SHA-256(key, packet bytes from the
//               magic through the CRC, then link id and timestamp)
//
// The MAC is truncated to 8 bytes (64 bits; MAVLink keeps 48). The receiver caps the
// packets it checks per second (LinkGuardParams in gs_stream.h, 2000/s by default), so an
// online forger needs on average 2^63 / 2000 s, about 10^8 years, for one packet to
// pass; 6 bytes would give 2^47 / 2000 s, about 2000 years, also ample, but the two
// bytes cost nothing on this link. Offline the tag reveals nothing of the key.
//
// The receiver (Verifier) rejects, in this order: an unsigned packet (kUnsigned), a
// wrong MAC (kBadMac, compared in constant time), a timestamp not newer than the
// last accepted one of the same link id (kReplayed), and a timestamp older than the
// receiver's notion of the sender clock by more than stale_window_s (kStale). That
// notion is the newest accepted timestamp of any link id, advanced by the receiver's own
// clock since it was accepted; it catches packets held back and released later, and
// packets of a link id not seen before that are old. Until the first packet is accepted
// there is no notion, and a new link id's first packet is judged by staleness only.
//
// Timestamps: the sender's own clock mapped to 10 us units; a sender gives packets
// stamped in the same 10 us unit consecutive values (MAVLink does the same), so the
// timestamp stays strictly increasing. The simulator stamps sim time; hexgs stamps the
// wall clock (CLOCK_REALTIME) counted from 2015-01-01 as MAVLink does, so that its
// timestamps keep increasing across a restart of hexgs. hexfsw's receiver state lives
// for one run of hexfsw.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "bridge/wire/gs_packet.h"

namespace hexsim::wire::gs {

inline constexpr size_t kKeySize = 32;         ///< shared secret [bytes]
/// Timestamp unit [us].
inline constexpr int64_t kTimestampUnitUs = 10;
/// The largest timestamp a u48 holds.
inline constexpr uint64_t kMaxTimestamp = (uint64_t{1} << 48) - 1;
/// Microseconds from the Unix epoch to 2015-01-01T00:00:00Z, MAVLink's signing epoch.
inline constexpr int64_t kSigningEpochUnixUs = int64_t{1420070400} * 1000000;

/// A 32-byte shared secret.
using SigningKey = std::array<uint8_t, kKeySize>;

/// Reads a key file: exactly kKeySize bytes, a regular file whose mode grants no
/// access to group or others (0600 or 0400). Throws hexsim::InputError naming the file
/// and the problem (cannot open, mode shown in octal, wrong size).
SigningKey ReadKeyFile(const std::string& path);

/// Makes kKeySize bytes from libsodium's randombytes_buf (the system's CSPRNG).
SigningKey RandomKey();

/// A key derived from `seed` by BLAKE2b (crypto_generichash) of a fixed label and the
/// seed: deterministic, for simulated runs only, which are no security boundary but must
/// repeat byte for byte. Never for a real vehicle (use RandomKey, `hexgs keygen`).
SigningKey DeriveSimulationKey(uint64_t seed);

/// Writes `key` to a new file `path` created with mode 0600 (O_EXCL: an existing file
/// is an error unless `overwrite`, which replaces it and sets mode 0600). Throws
/// hexsim::InputError naming the file on any failure.
void WriteKeyFile(const std::string& path, const SigningKey& key, bool overwrite);

/// Signs packets of one sender. Not copyable (it holds the key); not thread-safe.
class Signer {
 public:
  /// Signs with `key` as link `link_id`.
  Signer(const SigningKey& key, uint8_t link_id);
  ~Signer();
  Signer(const Signer&) = delete;
  Signer& operator=(const Signer&) = delete;

  /// Signs the unsigned packet of `size` bytes at `packet` (an Encode result) in place:
  /// sets kFlagSigned, recomputes the CRC and appends the signature block stamped
  /// `clock_us` (the sender's clock [us]; negative clamps to 0) or one unit after the
  /// previous stamp, whichever is later. Preconditions (checked, abort): the packet is
  /// unsigned, `capacity` >= size + kSignatureSize. Returns the new size.
  size_t Sign(uint8_t* packet, size_t size, size_t capacity, int64_t clock_us);

  /// Signs the packet in `*packet` in place (grows it by kSignatureSize).
  void Sign(std::vector<uint8_t>* packet, int64_t clock_us);

  /// The timestamp of the last packet signed (0 before the first).
  uint64_t last_timestamp() const { return last_timestamp_; }
  uint8_t link_id() const { return link_id_; }

 private:
  SigningKey key_;
  uint8_t link_id_;
  uint64_t last_timestamp_ = 0;
};

/// Receiver rules of signed packets.
struct VerifierParams {
  /// A timestamp more than this behind the receiver's notion of the sender clock is
  /// stale [s]. Covers the link's queueing and the drift of two clocks over a flight;
  /// the simulator signs at delivery, so its packets arrive with no age at all.
  double stale_window_s = 2.0;
};

/// Checks signatures and the timestamp rules. Not copyable; not thread-safe.
class Verifier {
 public:
  /// Checks with `key`. Throws hexsim::InputError when stale_window_s is not finite
  /// and > 0.
  Verifier(const SigningKey& key, const VerifierParams& params = {});
  ~Verifier();
  Verifier(const Verifier&) = delete;
  Verifier& operator=(const Verifier&) = delete;

  /// Checks the complete packet of `size` bytes at `packet`, whose header and CRC are
  /// known good (CheckHeader gave this size), received at `now_s` on the receiver's
  /// clock [s]. Returns kOk (and records the timestamp) or kUnsigned, kBadMac,
  /// kReplayed, kStale. Never throws.
  DecodeStatus Check(const uint8_t* packet, size_t size, double now_s);

  /// The last accepted timestamp of `link_id`, 0 when none.
  uint64_t last_timestamp(uint8_t link_id) const { return last_[link_id]; }

 private:
  SigningKey key_;
  VerifierParams params_;
  std::array<uint64_t, 256> last_{};   // per link id; 0 = none accepted
  bool have_newest_ = false;
  uint64_t newest_ = 0;                // newest accepted timestamp, any link id
  double newest_at_s_ = 0.0;           // receiver time it was accepted
};

/// The timestamp (10 us units) of a signed packet's block; precondition: `size` bytes
/// at `packet` are a signed packet (checked, aborts).
uint64_t SignatureTimestamp(const uint8_t* packet, size_t size);

}  // namespace hexsim::wire::gs

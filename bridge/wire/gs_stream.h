// Receiving Ground Station packets: a streaming decoder for TCP byte streams (and
// single UDP datagrams) that rejects and counts every bad packet, and a PacketChannel
// that joins a PacketLink with the decoder for both ends of the link.
//
// Resynchronisation on a stream: the decoder looks for the magic bytes 'H' 'G'; a
// header that fails its checks, or a packet whose CRC fails, is counted and the
// search restarts at the byte after the magic's first byte, so a packet cut short by a dropped
// connection or garbage costs at most that packet and the stream recovers at the
// next good one. A CRC failure is counted as kTruncated when a valid header starts
// inside the failed packet (the typical cut-short packet), else as kBadCrc.
// Bytes skipped while searching for a magic are counted in `skipped_bytes`.
//
// A keyed decoder (RequireSignatures) accepts only packets signed with its key and
// newer than the last of their link id (gs_signing.h); the rest are counted by reason
// (unsigned, bad_mac, replayed, stale). Before any MAC is computed each framed packet
// takes a token of a bucket refilled at max_packets_per_s: a flood beyond the cap is
// dropped unchecked and counted as rate_limited, so it costs a header check per packet.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "bridge/wire/gs_packet.h"
#include "bridge/wire/gs_signing.h"
#include "bridge/wire/socket.h"

namespace hexsim::wire::gs {

/// Counters of a decoder since construction.
struct DecoderStats {
  uint64_t accepted = 0;       ///< packets delivered to the caller
  uint64_t skipped_bytes = 0;  ///< bytes outside any packet (garbage, resync)
  /// Rejected packets by reason, indexed by DecodeStatus (entry kOk unused).
  std::array<uint64_t, static_cast<size_t>(DecodeStatus::kCount)> rejected{};

  /// Rejects of one kind.
  uint64_t count(DecodeStatus status) const { return rejected[static_cast<size_t>(status)]; }
  /// Sum of all rejects.
  uint64_t total_rejected() const;
};

/// Field-by-field sum of two decoders' counters.
DecoderStats operator+(const DecoderStats& a, const DecoderStats& b);

/// What a keyed receiver enforces beside the signature rules.
struct LinkGuardParams {
  VerifierParams verifier;            ///< stale window
  double max_packets_per_s = 2000.0;  ///< packets checked per second and connection, sustained
  double max_packets_burst = 400.0;   ///< packets checked back to back (bucket size)
  size_t max_bytes_per_drain = 16384; ///< bytes one PacketChannel::Drain call reads at most
  ListenParams listen;                ///< peer rules of a listening end (socket.h)
};

/// Throws hexsim::InputError naming the field unless every rate is finite and > 0,
/// the burst >= 1 and max_bytes_per_drain >= kMaxSignedPacketSize.
void Validate(const LinkGuardParams& params);

/// Streaming decoder. Holds at most one partial packet (fixed buffer, no allocation
/// per byte); never throws on wire data.
class PacketDecoder {
 public:
  /// Decodes with plausibility bounds `limits`.
  explicit PacketDecoder(const PacketLimits& limits = {});
  ~PacketDecoder();
  PacketDecoder(PacketDecoder&&) noexcept;
  PacketDecoder& operator=(PacketDecoder&&) noexcept;

  /// From now on accepts only packets signed with `key`, under `guard`'s rules. Throws
  /// hexsim::InputError (see Validate) for bad parameters.
  void RequireSignatures(const SigningKey& key, const LinkGuardParams& guard = {});

  /// The same with a verifier shared with other decoders (the replay state of one
  /// receiver, whatever connection a packet came on); precondition: not null.
  void RequireSignatures(std::shared_ptr<Verifier> verifier, const LinkGuardParams& guard);

  /// True after RequireSignatures.
  bool keyed() const { return verifier_ != nullptr; }

  /// The receiver's clock [s] for the packets fed next (stale test, rate bucket);
  /// non-decreasing calls. Unused by an unkeyed decoder.
  void SetTime(double now_s);

  /// Feeds `size` stream bytes (any split) and appends every accepted packet to
  /// `*out` in stream order; returns the number appended.
  size_t Feed(const uint8_t* data, size_t size, std::vector<Packet>* out);

  /// Decodes one whole datagram (UDP). Appends the packet to `*out` and returns
  /// true if it is accepted; otherwise counts the reason and returns false. Bytes
  /// after the packet inside the datagram are counted as skipped. Independent of
  /// the stream state.
  bool FeedDatagram(const uint8_t* data, size_t size, std::vector<Packet>* out);

  /// Ends the stream (e.g. the connection closed): a partial packet held is counted
  /// as kTruncated (bytes before any magic as skipped) and discarded.
  void EndOfStream();

  /// Number of bytes held from an incomplete packet.
  size_t pending_bytes() const { return size_; }

  const DecoderStats& stats() const { return stats_; }

 private:
  void Process(std::vector<Packet>* out, size_t* appended);
  void Discard(size_t count);
  // Decodes one framed packet; for a keyed decoder the rate cap and signature first.
  DecodeStatus DecodeFramed(const uint8_t* data, size_t size, Packet* packet, size_t* consumed);

  PacketLimits limits_;
  DecoderStats stats_;
  std::array<uint8_t, 2 * kMaxSignedPacketSize> buffer_{};
  size_t size_ = 0;
  std::shared_ptr<Verifier> verifier_;  // null: unkeyed, signatures ignored
  LinkGuardParams guard_;
  double now_s_ = 0.0;
  double tokens_ = 0.0;                 // rate bucket
  double tokens_at_s_ = 0.0;
};

/// A PacketLink plus the matching decoder (stream for TCP, datagram for UDP): what
/// the flight software and the Ground Station use to exchange typed packets.
///
/// Keyed (UseKey): packets sent are signed, packets received must be signed, and the
/// link's peer rules apply (socket.h, ListenParams): the bytes of each newcomer a TCP
/// listener holds are decoded apart, with the same replay state; a newcomer whose packet
/// passes replaces the current peer, one whose packet fails is dropped. Each Drain call
/// reads at most max_bytes_per_drain bytes, so a flood costs bounded work per call and
/// stays in the kernel's (bounded) socket buffer.
class PacketChannel {
 public:
  /// Takes ownership of `link` (precondition, checked, aborts: not null).
  explicit PacketChannel(std::unique_ptr<PacketLink> link, const PacketLimits& limits = {});
  ~PacketChannel();

  /// Signs what it sends with `key` as `link_id` and accepts only packets signed with
  /// it, under `guard`. Throws hexsim::InputError (see Validate) for bad parameters.
  void UseKey(const SigningKey& key, uint8_t link_id, const LinkGuardParams& guard = {});

  /// True after UseKey.
  bool keyed() const { return signer_ != nullptr; }

  /// This end's clock [s] (non-decreasing): the receiver's time of the next Drain and
  /// the signing clock of the next Send.
  void SetTime(double now_s);

  /// Encodes (and when keyed signs) and sends `packet`; false when the link refused it
  /// (see PacketLink::Send).
  bool Send(const Packet& packet);

  /// Sends already encoded bytes (one packet, sent as they are); false when the link
  /// refused them.
  bool SendBytes(const uint8_t* data, size_t size);

  /// Receives what is available without blocking (at most max_bytes_per_drain bytes
  /// when keyed) and appends the accepted packets to `*out` in arrival order; returns
  /// the number appended. A connection that closed ends the stream for the decoder (its
  /// partial packet is counted).
  size_t Drain(std::vector<Packet>* out);

  /// Passes `now_s` to the link's Service (accept, connect, reconnect, newcomer timeouts).
  void Service(double now_s) { link_->Service(now_s); }

  PacketLink& link() { return *link_; }
  const PacketLink& link() const { return *link_; }
  /// Counters of the current peer's decoder plus those of every newcomer's.
  const DecoderStats& decoder_stats() const { return stats_; }

 private:
  void DrainCandidates(std::vector<Packet>* out, size_t* budget, size_t* appended);
  void UpdateStats();

  std::unique_ptr<PacketLink> link_;
  PacketLimits limits_;
  PacketDecoder decoder_;
  uint64_t disconnects_seen_ = 0;
  std::vector<uint8_t> scratch_;
  std::unique_ptr<Signer> signer_;
  std::shared_ptr<Verifier> verifier_;
  LinkGuardParams guard_;
  double now_s_ = 0.0;
  std::vector<std::pair<uint64_t, PacketDecoder>> candidates_;  // newcomer id, its decoder
  DecoderStats retired_;  // counters of decoders no longer in use
  DecoderStats stats_;
};

}  // namespace hexsim::wire::gs

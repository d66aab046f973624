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
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "bridge/wire/gs_packet.h"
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

/// Streaming decoder. Holds at most one partial packet (fixed buffer, no allocation
/// per byte); never throws on wire data.
class PacketDecoder {
 public:
  /// Decodes with plausibility bounds `limits`.
  explicit PacketDecoder(const PacketLimits& limits = {});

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

  PacketLimits limits_;
  DecoderStats stats_;
  std::array<uint8_t, 2 * kMaxPacketSize> buffer_{};
  size_t size_ = 0;
};

/// A PacketLink plus the matching decoder (stream for TCP, datagram for UDP): what
/// the flight software and the Ground Station use to exchange typed packets.
class PacketChannel {
 public:
  /// Takes ownership of `link` (precondition, checked, aborts: not null).
  explicit PacketChannel(std::unique_ptr<PacketLink> link, const PacketLimits& limits = {});

  /// Encodes and sends `packet`; false when the link refused it (see PacketLink::Send).
  bool Send(const Packet& packet);

  /// Sends already encoded bytes (one packet); false when the link refused them.
  bool SendBytes(const uint8_t* data, size_t size);

  /// Receives everything available without blocking and appends the accepted
  /// packets to `*out` in arrival order; returns the number appended. A connection
  /// that closed ends the stream for the decoder (its partial packet is counted).
  size_t Drain(std::vector<Packet>* out);

  /// Passes `now_s` to the link's Service (accept, connect, reconnect).
  void Service(double now_s) { link_->Service(now_s); }

  PacketLink& link() { return *link_; }
  const PacketLink& link() const { return *link_; }
  const DecoderStats& decoder_stats() const { return decoder_.stats(); }

 private:
  std::unique_ptr<PacketLink> link_;
  PacketDecoder decoder_;
  uint64_t disconnects_seen_ = 0;
  std::vector<uint8_t> scratch_;
};

}  // namespace hexsim::wire::gs

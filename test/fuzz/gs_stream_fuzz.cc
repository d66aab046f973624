// libFuzzer target for the Ground Station stream decoder (TCP byte stream) and its
// datagram path.
//
// The first input byte picks how the rest is cut into chunks (its upper seven bits),
// so split points are explored as well as contents, and whether the target first
// writes the right CRC-32 into every packet it finds (its lowest bit), so mutated
// packets reach the payload checks. Invariants: the packets and every counter are the
// same whether the stream comes in one piece or in chunks (decoding does not depend
// on how the bytes arrived); each packet delivered decodes on its own; the counters
// add up (accepted equals packets delivered); after EndOfStream nothing is pending;
// FeedDatagram of the whole input agrees with Decode.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "bridge/wire/gs_packet.h"
#include "bridge/wire/gs_stream.h"
#include "test/fuzz/fuzz_check.h"

namespace {

namespace gs = hexsim::wire::gs;

void Check(bool ok, const char* what) { hexsim::fuzz::Check(ok, "gs_stream_fuzz", what); }

bool SameStats(const gs::DecoderStats& a, const gs::DecoderStats& b) {
  return a.accepted == b.accepted && a.skipped_bytes == b.skipped_bytes && a.rejected == b.rejected;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* input, size_t input_size) {
  if (input_size == 0) return 0;
  const size_t chunk = 1 + (input[0] >> 1);
  std::vector<uint8_t> bytes(input + 1, input + input_size);
  if (input[0] & 1) hexsim::fuzz::FixCrcs(&bytes);
  const uint8_t* data = bytes.data();
  const size_t size = bytes.size();

  gs::PacketDecoder whole;
  std::vector<gs::Packet> whole_packets;
  const size_t appended = whole.Feed(data, size, &whole_packets);
  Check(appended == whole_packets.size(), "Feed returns the number appended");

  gs::PacketDecoder chunked;
  std::vector<gs::Packet> chunked_packets;
  for (size_t at = 0; at < size; at += chunk) {
    const size_t n = size - at < chunk ? size - at : chunk;
    chunked.Feed(data + at, n, &chunked_packets);
    Check(chunked.pending_bytes() <= 2 * gs::kMaxSignedPacketSize, "pending bytes bounded");
  }
  Check(whole_packets.size() == chunked_packets.size(), "same packets in one piece and in chunks");
  for (size_t i = 0; i < whole_packets.size(); ++i) {
    Check(gs::Encode(whole_packets[i]) == gs::Encode(chunked_packets[i]), "same packet in one piece and in chunks");
  }
  Check(SameStats(whole.stats(), chunked.stats()), "same counters in one piece and in chunks");
  Check(whole.stats().accepted == whole_packets.size(), "accepted counts delivered packets");

  for (const gs::Packet& packet : whole_packets) {
    const std::vector<uint8_t> bytes = gs::Encode(packet);
    gs::Packet again;
    size_t consumed = 0;
    Check(gs::Decode(bytes.data(), bytes.size(), gs::PacketLimits{}, &again, &consumed) == gs::DecodeStatus::kOk,
          "delivered packet decodes on its own");
  }
  whole.EndOfStream();
  Check(whole.pending_bytes() == 0, "nothing pending after end of stream");

  // The datagram path: the whole input as one datagram.
  gs::PacketDecoder datagrams;
  std::vector<gs::Packet> one;
  const bool accepted = datagrams.FeedDatagram(data, size, &one);
  gs::Packet direct;
  size_t consumed = 0;
  const bool decodes = gs::Decode(data, size, gs::PacketLimits{}, &direct, &consumed) == gs::DecodeStatus::kOk;
  Check(accepted == decodes, "FeedDatagram agrees with Decode");
  Check(one.size() == (accepted ? 1u : 0u), "FeedDatagram appends the accepted packet");
  Check(datagrams.stats().accepted + datagrams.stats().total_rejected() == 1, "a datagram is counted once");
  return 0;
}
